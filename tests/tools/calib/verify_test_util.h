// Helpers of the verify, prior and working-point tests: simulated
// eye-in-hand scenes with one truth, a camera moved on the flange with the
// target left where it is (the corners drawn again here, through the
// scene's true robot poses), and a calibration through Calibrate().
#ifndef HANDEYE_TESTS_TOOLS_CALIB_VERIFY_TEST_UTIL_H_
#define HANDEYE_TESTS_TOOLS_CALIB_VERIFY_TEST_UTIL_H_

#include <string>

#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/sim/synthetic_scene.h"
#include "core/target.h"
#include "tools/calib/calibrate.h"

namespace handeye {
namespace testing {

struct VerifyScene {
  Dataset dataset;
  SceneTruth truth;
};

// `views` views of the default eye-in-hand scene (0.3 px), seed `seed`;
// every seed has the same truth (flange_from_camera, base_from_target).
inline VerifyScene MakeVerifyScene(int views, uint64_t seed) {
  SceneOptions options;
  options.views = views;
  options.seed = seed;
  VerifyScene scene;
  std::string error;
  EXPECT_TRUE(SynthesizeScene(options, &scene.dataset, &scene.truth, &error))
      << error;
  return scene;
}

// The scene seen by a camera at `flange_from_camera` instead of the truth
// (base_from_target and the robot poses unchanged): every corner projected
// again with N(0, pixel_noise^2) per axis from `seed`; the truth updated.
inline void MoveCamera(const Rigid3d& flange_from_camera, double pixel_noise,
                       uint64_t seed, VerifyScene* scene) {
  SceneRandom random(seed);
  const std::vector<Eigen::Vector3d> points =
      CornersInTarget(*scene->dataset.target);
  for (size_t v = 0; v < scene->dataset.samples.size(); ++v) {
    const Rigid3d& b = scene->truth.views[v].base_from_flange;
    const Rigid3d camera_from_target =
        (b * flange_from_camera).Inverse() * scene->truth.world_side;
    for (CornerObservation& c : scene->dataset.samples[v].corners) {
      Eigen::Vector2d uv;
      EXPECT_TRUE(Project(*scene->dataset.camera,
                          camera_from_target * points[c.id], &uv));
      c.uv = uv + Eigen::Vector2d(random.Gaussian(pixel_noise),
                                  random.Gaussian(pixel_noise));
    }
  }
  scene->truth.robot_side = flange_from_camera;
  if (scene->dataset.ground_truth.has_value()) {
    scene->dataset.ground_truth->robot_side = flange_from_camera;
  }
}

// Calibrate() without leave-one-out, the robot taken as exact (the scenes
// have no robot noise), with `prior` when not null.
inline CalibrationResult CalibrateScene(const Dataset& dataset,
                                        const RefineOptions* refine = nullptr) {
  CalibrateOptions options;
  options.leave_one_out = false;
  if (refine != nullptr) options.refine_options = *refine;
  if (!options.refine_options.prior.has_value()) {
    options.refine_options.robot_noise = RobotNoise::kNone;
  }
  CalibrateOutput out;
  std::string error;
  EXPECT_TRUE(Calibrate(options, dataset, &out, &error)) << error;
  return out.result;
}

}  // namespace testing
}  // namespace handeye

#endif  // HANDEYE_TESTS_TOOLS_CALIB_VERIFY_TEST_UTIL_H_
