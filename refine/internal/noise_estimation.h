// Internal to the refinement: the variance components of the noise model
// (refine/noise_model.h), one code for a single camera and a rig: the
// groups, their statistics at a solution, the iterated estimation, the
// pixel-only (null) model's likelihood and the components as reported.
#ifndef HANDEYE_REFINE_INTERNAL_NOISE_ESTIMATION_H_
#define HANDEYE_REFINE_INTERNAL_NOISE_ESTIMATION_H_

#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include <ceres/problem.h>

#include "refine/noise_model.h"
#include "refine/refinement.h"

namespace handeye {
namespace internal {

// The variance-component groups (refine/noise_model.h), the index of every
// per-group array (the whitening sigmas, the statistics).
enum Group {
  kPixelGroup,             // corner coordinate, px
  kRobotJointGroup,        // joint correction prior, rad
  kRobotRotationGroup,     // base_from_flange correction prior, rad
  kRobotTranslationGroup,  // base_from_flange correction prior, m
  kPoseRotationGroup,      // camera_from_target observation, rad
  kPoseTranslationGroup,   // camera_from_target observation, m
  kNumGroups
};

// What a residual block whitens: kCornerBlock (2 rows per corner, pixel),
// kJointPriorBlock (one row per joint), kPosePriorBlock and
// kPoseObservationBlock (3 rotation rows, then 3 translation rows).
enum BlockKind {
  kCornerBlock,
  kJointPriorBlock,
  kPosePriorBlock,
  kPoseObservationBlock
};
using TaggedBlock = std::pair<ceres::ResidualBlockId, BlockKind>;

// Per group at the current solution of a problem: whitened sum of squares,
// rows and redundancy number r_k = n_k - tr(N^-1 N_k); and log det of the
// per-view nuisance blocks of N.
struct GroupStatistics {
  double ss[kNumGroups] = {};
  double redundancy[kNumGroups] = {};
  int rows[kNumGroups] = {};
  double log_det_nuisance = 0.0;
  // -2 log L at the whitening sigmas `sigma` (see noise_model.h).
  double MinusTwoLogLikelihood(const double sigma[kNumGroups]) const;
};

// The statistics of the residual blocks `blocks` of `problem` (solved),
// with `nuisance` its per-view blocks (a residual touches at most one; the
// free ones are eliminated view by view).
bool ComputeGroupStatistics(ceres::Problem* problem,
                            const std::vector<TaggedBlock>& blocks,
                            const std::vector<double*>& nuisance,
                            GroupStatistics* statistics);

// Which groups are estimated in a run.
struct NoiseConfig {
  bool estimate[kNumGroups] = {};
  bool any() const {
    for (bool e : estimate) {
      if (e) return true;
    }
    return false;
  }
};

// The problem side of the variance-component loop: the statistics at the
// current solution, and a solve with every group whitened by `sigma` (the
// problem rebuilt; false on a solver failure).
struct VarianceSteps {
  std::function<bool(GroupStatistics*)> statistics;
  std::function<bool(const double* sigma)> resolve;
};

// The iterated variance-component estimation on the kept observations:
// re-whitens the estimated groups of `config` by sigma_k sqrt(ss_k / r_k)
// (floored: options.min_pixel_sigma for the corners, 1e-7 for the others)
// and solves again until every sigma moves by less than 1%, at most
// options.max_variance_iterations solves (*iterations). `sigma` holds the
// whitening sigmas, updated; the problem is left solved at them with
// *statistics evaluated there. False when a step fails.
bool EstimateVarianceComponents(const RefineOptions& options,
                                const NoiseConfig& config,
                                const VarianceSteps& steps,
                                double sigma[kNumGroups],
                                GroupStatistics* statistics, int* iterations);

// -2 log L of the null (pixel-only) model, solved with the whitening
// `sigma`: every estimated group of `noise` at its maximum-likelihood sigma
// (whitened sum of squares = rows), X and Y profiled out. A robot model's
// value is GroupStatistics::MinusTwoLogLikelihood at its estimated sigmas,
// which are not exactly its maximiser: the statistic can only come out
// smaller (conservative).
double NullLikelihood(const double sigma[kNumGroups], const NoiseConfig& noise,
                      const GroupStatistics& statistics);

// The components of the groups with rows, in their own units (px, deg,
// mm), at the whitening `sigma`.
std::vector<NoiseComponent> Components(const double sigma[kNumGroups],
                                       const NoiseConfig& config,
                                       const GroupStatistics& statistics);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_NOISE_ESTIMATION_H_
