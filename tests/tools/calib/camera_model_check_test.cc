// The camera-model check (tools/calib/calibrate_noise.h
// CheckCameraDistortion) on simulated pose datasets whose dataset camera
// has no distortion: when the true lens has one, the default refinement
// takes its systematic error for robot noise and the refit with a lens
// distortion removes it (suspect); when the robot poses really carry noise
// and the lens has none, the refit leaves the robot error where it is.
#include "tools/calib/calibrate_noise.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/sim/synthetic_scene.h"
#include "refine/refinement.h"

namespace handeye {
namespace {

constexpr double kDeg = M_PI / 180.0;

// An 8-view pose dataset (0.3 px) through `scene`'s camera, written with
// the camera's distortion dropped; the refinement from the true unknowns.
void RefineAndCheck(SceneOptions scene, DistortionCheck* check,
                    RefineSummary* summary) {
  scene.views = 8;
  scene.pixel_noise = 0.3;
  scene.use_joints = false;
  scene.seed = 41;
  Dataset dataset;
  SceneTruth truth;
  std::string error;
  ASSERT_TRUE(SynthesizeScene(scene, &dataset, &truth, &error)) << error;
  dataset.camera->model = CameraModelType::kPinhole;
  dataset.camera->distortion.clear();
  const RefineOptions options;  // the default: robot_noise auto
  RefineResult refined;
  ASSERT_TRUE(Refine(dataset, RefineInput{truth.robot_side, truth.world_side},
                     options, &refined, summary))
      << summary->message;
  *check = CheckCameraDistortion(dataset, options, refined, *summary);
}

TEST(CameraModelCheck, UnmodelledDistortionIsNamedNotTheRobot) {
  SceneOptions scene;
  scene.distortion = true;  // k1 = -0.12: several pixels at the corners
  DistortionCheck check;
  RefineSummary summary;
  ASSERT_NO_FATAL_FAILURE(RefineAndCheck(scene, &check, &summary));
  // The exact robot poses look noisy through the wrong camera model...
  ASSERT_EQ(summary.noise_model, RobotNoise::kPose) << summary.noise_reason;
  // ...and the refit with a lens distortion takes that away.
  EXPECT_TRUE(check.performed);
  EXPECT_TRUE(check.suspect) << check.text;
  EXPECT_NE(check.text.find("robot error is"), std::string::npos);
}

TEST(CameraModelCheck, RealRobotNoiseStaysTheRobots) {
  SceneOptions scene;  // a pinhole lens
  scene.pose_noise_rotation = 0.1 * kDeg;
  scene.pose_noise_translation = 1e-3;
  DistortionCheck check;
  RefineSummary summary;
  ASSERT_NO_FATAL_FAILURE(RefineAndCheck(scene, &check, &summary));
  ASSERT_EQ(summary.noise_model, RobotNoise::kPose) << summary.noise_reason;
  EXPECT_TRUE(check.performed);
  EXPECT_FALSE(check.suspect) << check.text;
}

TEST(CameraModelCheck, DoesNotRunWithoutRobotNoise) {
  SceneOptions scene;
  DistortionCheck check;
  RefineSummary summary;
  ASSERT_NO_FATAL_FAILURE(RefineAndCheck(scene, &check, &summary));
  ASSERT_EQ(summary.noise_model, RobotNoise::kNone);
  EXPECT_FALSE(check.performed);
  EXPECT_TRUE(check.text.empty());
}

}  // namespace
}  // namespace handeye
