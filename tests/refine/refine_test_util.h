// Helpers of the refinement tests: scenes from core/sim/synthetic_scene.h with
// the pixel noise added here (so one noise-free scene serves many trials),
// perturbed starts and outliers, all from the seeded test PRNG.
#ifndef HANDEYE_TESTS_REFINE_REFINE_TEST_UTIL_H_
#define HANDEYE_TESTS_REFINE_REFINE_TEST_UTIL_H_

#include <string>

#include <gtest/gtest.h>

#include "core/dataset.h"
#include "core/pose_error.h"
#include "core/rotation.h"
#include "core/sim/synthetic_scene.h"
#include "refine/refinement.h"
#include "tests/test_util.h"

namespace handeye {
namespace testing {

// True in an AddressSanitizer build (HANDEYE_SANITIZE=ON), which runs the
// Monte-Carlo tests about six times slower: they scale their trials down.
inline bool UnderSanitizer() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}

// A noise-free scene of `views` views (pose-only robot reports unless
// `use_joints`).
inline void MakeScene(Setup setup, int views, bool use_joints,
                      Dataset* dataset, SceneTruth* truth,
                      uint64_t seed = 7) {
  SceneOptions options;
  options.setup = setup;
  options.views = views;
  options.pixel_noise = 0.0;
  options.use_joints = use_joints;
  options.seed = seed;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(options, dataset, truth, &error)) << error;
}

inline void AddPixelNoise(double sigma, Dataset* dataset) {
  for (Sample& s : dataset->samples) {
    for (CornerObservation& c : s.corners) {
      c.uv += Eigen::Vector2d(Gaussian(sigma), Gaussian(sigma));
    }
  }
}

// pose * Exp(w), t + dt with |w| = angle_rad and |dt| = distance_m in random
// directions.
inline Rigid3d Perturb(const Rigid3d& pose, double angle_rad,
                       double distance_m) {
  const Eigen::Vector3d w = angle_rad * GaussianVector(1.0).normalized();
  const Eigen::Vector3d dt = distance_m * GaussianVector(1.0).normalized();
  return Rigid3d::FromRotationTranslation(pose.RotationMatrix() * ExpSO3(w),
                                          pose.translation + dt);
}

inline RefineInput PerturbedStart(const SceneTruth& truth, double angle_rad,
                                  double distance_m) {
  RefineInput input;
  input.robot_side = Perturb(truth.robot_side, angle_rad, distance_m);
  input.world_side = Perturb(truth.world_side, angle_rad, distance_m);
  return input;
}

// The 12-vector [robot_side tangent error; world_side tangent error] in the
// covariance's order.
inline Eigen::Matrix<double, 12, 1> PoseError(const RefineResult& result,
                                              const SceneTruth& truth) {
  Eigen::Matrix<double, 12, 1> e;
  e << PoseTangentError(result.robot_side, truth.robot_side),
      PoseTangentError(result.world_side, truth.world_side);
  return e;
}

}  // namespace testing
}  // namespace handeye

#endif  // HANDEYE_TESTS_REFINE_REFINE_TEST_UTIL_H_
