// Internal to the refinement: the variance components of the noise model
// (refine/noise_model.h) and the rejection of outlier pose pairs.
#ifndef HANDEYE_REFINE_INTERNAL_NOISE_ESTIMATION_H_
#define HANDEYE_REFINE_INTERNAL_NOISE_ESTIMATION_H_

#include <functional>
#include <vector>

#include <ceres/problem.h>

#include "refine/internal/refinement_problem.h"
#include "refine/noise_model.h"
#include "refine/refinement.h"

namespace handeye {
namespace internal {

// Per group at the current solution of `problem` (built by rp.Build):
// whitened sum of squares, rows and redundancy number r_k = n_k -
// tr(N^-1 N_k); and log det of the per-view nuisance blocks of N.
struct GroupStatistics {
  double ss[kNumGroups] = {};
  double redundancy[kNumGroups] = {};
  int rows[kNumGroups] = {};
  double log_det_nuisance = 0.0;
  // -2 log L at the whitening sigmas `sigma` (see noise_model.h).
  double MinusTwoLogLikelihood(const double sigma[kNumGroups]) const;
};
bool ComputeGroupStatistics(RefinementProblem* rp,
                            ceres::Problem* problem,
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

// Rebuilds and solves `problem` from rp; false on a solver failure.
using SolveFunction = std::function<bool(ceres::Problem* problem)>;

// The iterated variance-component estimation on the kept observations:
// re-whitens the estimated groups of `config` by sigma_k sqrt(ss_k / r_k)
// and solves again until every sigma moves by less than 1%, at most
// options.max_variance_iterations solves. Leaves *problem built and solved
// at the final sigmas and *statistics evaluated there.
bool EstimateVarianceComponents(const RefineOptions& options,
                                const NoiseConfig& config,
                                const SolveFunction& solve,
                                RefinementProblem* rp,
                                std::unique_ptr<ceres::Problem>* problem,
                                GroupStatistics* statistics,
                                int* iterations);

// The components of rp's model in their own units (px, deg, mm).
std::vector<NoiseComponent> Components(const RefinementProblem& rp,
                                       const NoiseConfig& config,
                                       const GroupStatistics& statistics);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_NOISE_ESTIMATION_H_
