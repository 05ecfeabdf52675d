// The hand-eye refinement through the wide-angle camera models at 190 deg
// of field of view, 20 views, 0.3 px: the mean NEES of X and Y (with the
// reported covariance) in its two-sided chi-square window, and the error
// at the Cramer-Rao bound of refine/crlb (RMSE / sqrt(bound) per
// component in its window, and <= 1.1 over the 12 components in the bound's
// metric in the long run). Also the valid region: a corner the starting
// pose puts outside the model is refused by id, never projected.
#include <cmath>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/sim/scene_camera.h"
#include "refine/crlb.h"
#include "refine/refinement.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"

namespace handeye {
namespace {

using testing::AddPixelNoise;
using testing::PerturbedStart;
using testing::PoseError;

constexpr double kDeg = M_PI / 180.0;
constexpr double kPixelNoise = 0.3;
constexpr double kFovDeg = 190.0;

void MakeWideScene(CameraModelType model, uint64_t seed, Dataset* dataset,
                   SceneTruth* truth) {
  SceneOptions options;
  options.setup = Setup::kEyeInHand;
  options.views = 20;
  options.pixel_noise = 0.0;
  options.use_joints = false;
  options.seed = seed;
  std::string error;
  ASSERT_TRUE(SceneCameraForFov(model, kFovDeg, 1280, 1024, &options.camera,
                                &error))
      << error;
  // The board closer than for the default 1400 px lens, so that it still
  // covers a good part of the wide image.
  options.min_distance = 0.25;
  options.max_distance = 0.6;
  // Boards up to 70 deg off the axis: the views reach into the periphery,
  // where the models differ.
  options.max_off_axis = 70.0 * kDeg;
  ASSERT_TRUE(SynthesizeScene(options, dataset, truth, &error)) << error;
}

class WideAngleRefineTest : public ::testing::TestWithParam<CameraModelType> {
};

TEST_P(WideAngleRefineTest, NeesInWindowAndErrorAtTheBound) {
  const int trials = testing::LongTests() ? 200 : 30;
  Dataset truth_dataset;
  SceneTruth truth;
  MakeWideScene(GetParam(), 21, &truth_dataset, &truth);
  CrlbOptions crlb_options;
  crlb_options.pixel_sigma = kPixelNoise;
  Eigen::Matrix<double, 12, 12> bound;
  std::string error;
  ASSERT_TRUE(CramerRaoBound(truth_dataset, truth, crlb_options, &bound,
                             &error))
      << error;
  const Eigen::Matrix<double, 12, 12> information = bound.inverse();

  RefineOptions plain;
  plain.loss = LossType::kNone;
  plain.outlier_k = 0.0;
  plain.robot_noise = RobotNoise::kNone;
  double nees = 0.0, bound_metric = 0.0;
  Eigen::Matrix<double, 12, 1> sq = Eigen::Matrix<double, 12, 1>::Zero();
  for (int t = 0; t < trials; ++t) {
    Dataset dataset = truth_dataset;
    AddPixelNoise(kPixelNoise, &dataset);
    const RefineInput start = PerturbedStart(truth, 1.0 * kDeg, 0.01);
    RefineResult result;
    RefineSummary summary;
    ASSERT_TRUE(Refine(dataset, start, plain, &result, &summary))
        << summary.message;
    ASSERT_TRUE(result.covariance.ok()) << result.covariance.message;
    ASSERT_EQ(result.covariance.covariance.rows(), 12);
    const Eigen::Matrix<double, 12, 1> e = PoseError(result, truth);
    nees += e.dot(result.covariance.covariance.ldlt().solve(e)) / trials;
    bound_metric += e.dot(information * e) / trials;
    sq += e.cwiseAbs2();
  }
  const testing::Window nees_window = testing::MeanChiSquareWindow(12, trials);
  EXPECT_TRUE(nees_window.Contains(nees)) << nees << " outside " << nees_window;
  const testing::Window ratio_window =
      testing::RmseRatioWindow(trials, testing::kFalseAlarmRate / 12.0);
  double worst = 0.0;
  for (int i = 0; i < 12; ++i) {
    const double ratio = std::sqrt(sq[i] / trials / bound(i, i));
    worst = std::max(worst, ratio);
    EXPECT_TRUE(ratio_window.Contains(ratio))
        << "component " << i << ": " << ratio << " outside " << ratio_window;
  }
  const double rmse_over_bound = std::sqrt(bound_metric / 12.0);
  if (testing::LongTests()) EXPECT_LE(rmse_over_bound, 1.1);
  RecordProperty("trials", std::to_string(trials));
  RecordProperty("mean_nees", std::to_string(nees));
  RecordProperty("nees_window_lo", std::to_string(nees_window.lo));
  RecordProperty("nees_window_hi", std::to_string(nees_window.hi));
  RecordProperty("rmse_over_sqrt_crlb", std::to_string(rmse_over_bound));
  RecordProperty("worst_component_ratio", std::to_string(worst));
}

// A start that turns the camera by 150 deg puts corners outside every
// model's valid region (tests/core/camera_models_test.cc): those views are
// set aside with the corner id named, never projected.
TEST_P(WideAngleRefineTest, ViewsOutsideTheValidRegionAreRefusedByCornerId) {
  Dataset dataset;
  SceneTruth truth;
  MakeWideScene(GetParam(), 22, &dataset, &truth);
  RefineInput start;
  start.robot_side = truth.robot_side;
  start.world_side = truth.world_side;
  RefineOptions options;
  options.robot_noise = RobotNoise::kNone;
  options.compute_covariance = false;
  // robot = flange_from_camera: turning it turns the camera in every view;
  // 150 deg about x puts the board far outside the valid region.
  start.robot_side.rotation =
      truth.robot_side.rotation *
      Eigen::Quaterniond(Eigen::AngleAxisd(150.0 * kDeg,
                                           Eigen::Vector3d::UnitX()));
  RefineResult result;
  RefineSummary summary;
  // With boards up to 70 deg off the axis some views stay inside the valid
  // region, so the refinement may still run on those; the others are set
  // aside.
  Refine(dataset, start, options, &result, &summary);
  ASSERT_FALSE(summary.rejected_views.empty()) << summary.message;
  const std::string& reason = summary.rejected_views.front().reason;
  EXPECT_NE(reason.find("corner "), std::string::npos) << reason;
  EXPECT_NE(reason.find(std::string("valid region of the ") +
                        CameraModelName(GetParam())),
            std::string::npos)
      << reason;
}

INSTANTIATE_TEST_SUITE_P(Models, WideAngleRefineTest,
                         ::testing::Values(CameraModelType::kKannalaBrandt,
                                           CameraModelType::kDoubleSphere,
                                           CameraModelType::kEucm,
                                           CameraModelType::kMei));

}  // namespace
}  // namespace handeye
