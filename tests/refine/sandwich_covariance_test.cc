// robot_noise auto on a robot whose error is systematic (its DH parameters
// differ from the nominal model the dataset gives, fresh per trial; the
// joints are read exactly): the robot component is detected, and the
// held-out comparison (refine/internal/sandwich_covariance.h) must pick
// the pixel-only answer (with the sandwich covariance) in most trials, as
// it does on real robots. The DH errors (2 mm, 0.2 deg per parameter) are
// those of an uncalibrated arm; at a quarter of that the paired evidence
// (kPixelAnswerMinZ) is not significant in most trials and the robot
// model's answer stays. With independent robot noise
// (tests/refine/noise_model_test.cc) it keeps the robot model's answer.
// 12 trials (HANDEYE_LONG_TESTS: 40). The mean NEES against the truth is
// recorded, not checked: the part of a DH error that X and Y absorb
// (e.g. the last joint's offsets) is a bias no per-view model of the
// robot's error sees (measured: ~120 for 12).
#include <cmath>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/sim/synthetic_scene.h"
#include "refine/refinement.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"

namespace handeye {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(SandwichCovarianceTest, SystematicRobotErrorKeepsThePixelOnlyAnswer) {
  const int trials = testing::LongTests() ? 40 : 12;
  double nees = 0.0;
  int pixel_answers = 0, used = 0;
  for (int t = 0; t < trials; ++t) {
    SceneOptions scene;
    scene.views = 20;
    scene.pixel_noise = 0.3;
    scene.use_joints = true;
    scene.dh_noise_length = 2e-3;
    scene.dh_noise_angle = 0.2 * kDeg;
    scene.seed = 301 + t;
    Dataset dataset;
    SceneTruth truth;
    std::string error;
    ASSERT_TRUE(SynthesizeScene(scene, &dataset, &truth, &error)) << error;
    RefineResult result;
    RefineSummary summary;
    ASSERT_TRUE(Refine(dataset,
                       testing::PerturbedStart(truth, 0.5 * kDeg, 0.005),
                       RefineOptions(), &result, &summary))
        << summary.message;
    ASSERT_TRUE(result.covariance.ok()) << result.covariance.message;
    if (summary.noise_model == RobotNoise::kNone) continue;
    ++used;
    pixel_answers +=
        summary.noise_reason.find("sandwich") != std::string::npos ? 1 : 0;
    const Eigen::Matrix<double, 12, 1> e = testing::PoseError(result, truth);
    const Eigen::MatrixXd c =
        result.covariance.covariance.topLeftCorner(12, 12);
    nees += e.dot(c.ldlt().solve(e));
  }
  RecordProperty("robot_detected", used);
  RecordProperty("pixel_answers", pixel_answers);
  ASSERT_GE(used, trials / 2) << "the systematic error is too small to see";
  RecordProperty("nees", std::to_string(nees / used));
  // Half of the trials at least (a fair coin would fail 1 in 5 of 12).
  EXPECT_GE(2 * pixel_answers, used)
      << pixel_answers << " of " << used << " pixel-only answers";
}

}  // namespace
}  // namespace handeye
