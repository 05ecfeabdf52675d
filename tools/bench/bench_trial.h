// One Monte-Carlo trial of `handeye bench --accuracy` (tools/bench/bench_accuracy.h):
// noise drawn onto a noise-free scene, then every estimator on the result.
// Internal to the bench; tools/bench/bench_real.cc shares the estimator order.
#ifndef HANDEYE_TOOLS_BENCH_BENCH_TRIAL_H_
#define HANDEYE_TOOLS_BENCH_BENCH_TRIAL_H_

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/dataset.h"
#include "core/rigid3.h"
#include "core/sim/synthetic_scene.h"
#include "tools/bench/bench_accuracy.h"

namespace handeye {

// The estimators, in output order: the five closed forms, OpenCV's seven,
// the refinement, the refinement with per-view joint corrections (robot
// error only), the refinement with DH offsets (robot error only; with joint
// corrections unless AccuracyOptions::dh_joint_prior is off).
constexpr int kBenchNumClosedForms = 5;
constexpr int kBenchNumOpenCv = 7;
constexpr int kBenchRefined = kBenchNumClosedForms + kBenchNumOpenCv;
constexpr int kBenchRefinedJoints = kBenchRefined + 1;
constexpr int kBenchRefinedDh = kBenchRefinedJoints + 1;
constexpr int kBenchNumEstimators = kBenchRefinedDh + 1;

// closed_form/<method>, opencv/<method>, refined, refined_joints,
// refined_dh.
std::string BenchEstimatorName(int index);

using Vector12d = Eigen::Matrix<double, 12, 1>;

// What one estimator gave in one trial.
struct BenchOutcome {
  bool ran = false;  // the estimator was attempted in this configuration
  bool ok = false;
  Vector12d error = Vector12d::Zero();  // [robot side; world side] tangent
  // refined_dh: the error against the identifiable equivalent of the truth.
  Vector12d error_identifiable = Vector12d::Zero();
  double nees = std::numeric_limits<double>::quiet_NaN();
  // refined_dh: the NEES of error_identifiable.
  double nees_identifiable = std::numeric_limits<double>::quiet_NaN();
  double residual_rot = 0.0;    // rad, the paper's mean AX-YB residual
  double residual_trans = 0.0;  // m
};

// A noise-free scene of one (setup, views, robot error) configuration.
struct BenchScene {
  Dataset dataset;  // noise-free corners, true joints, the nominal robot
  SceneTruth truth;
  // The bound against the truth (refine/crlb.h) per pixel noise level:
  // pixel noise only without robot error; with robot error the encoder
  // noise too, for the true arm known.
  std::vector<double> crlb_noise;
  std::vector<Eigen::Matrix<double, 12, 12>> crlb;
  // Robot error: X and Y of the DH refinement on the noise-free data (true
  // joints) from the truth. The DH offsets the data cannot separate from X
  // and Y stay at the nominal, so the true arm's deviations in them move
  // into X and Y; this is the best refined_dh can reach.
  bool has_identifiable = false;
  Rigid3d identifiable_robot_side;
  Rigid3d identifiable_world_side;
};

// Fills `out` with the error of (robot_side, world_side) against the truth
// and the paper's AX-YB residuals on the measured a, b.
void FillBenchOutcome(Setup setup, const SceneTruth& truth,
                      const std::vector<Rigid3d>& a,
                      const std::vector<Rigid3d>& b, const Rigid3d& robot_side,
                      const Rigid3d& world_side, BenchOutcome* out);

// One trial: pixel noise (and with robot_error the joint noise of
// `options`) from SceneRandom(seed) onto scene.dataset, then every
// estimator.
void RunBenchTrial(const BenchScene& scene, double pixel_noise,
                   bool robot_error, const AccuracyOptions& options,
                   uint64_t seed,
                   std::array<BenchOutcome, kBenchNumEstimators>* outcomes);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_BENCH_BENCH_TRIAL_H_
