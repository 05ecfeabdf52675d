// ROS-Industrial's modified circle grid (circles, origin_marker large_dot):
// the large dot fixes the labelling at any roll, its centre is measured as
// well as the others', and the frame is ROS-I's (origin at the large dot,
// z out of the print).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/target_symmetry.h"
#include "io/formats/dataset_io.h"
#include "io/vision/detect.h"
#include "io/vision/pnp.h"
#include "io/vision/render.h"
#include "tests/io/io_test_util.h"
#include "tests/io/vision/board_views.h"

namespace handeye {
namespace {

using testing::IdentityIds;
using testing::Realistic;
using testing::RenderAndDetect;
using testing::RmsError;
using testing::TestCamera;
using testing::TrueCorners;
using testing::ViewPose;

TargetSpec ModifiedGrid(int cols = 10, int rows = 10) {
  TargetSpec target;
  target.type = TargetType::kCircles;
  target.cols = cols;
  target.rows = rows;
  target.square = 0.02;
  target.origin_marker = OriginMarker::kLargeDot;
  return target;
}

// The grid seen from its printed side: its z axis (out of the print)
// towards the camera.
Rigid3d FrontPose(const TargetSpec& target, double tilt, double roll,
                  double distance = 0.45) {
  const Rigid3d pose = ViewPose(target, tilt, roll, distance);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : CornersInTarget(target)) {
    centre += p / NumCorners(target);
  }
  Rigid3d front;
  front.rotation =
      pose.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(
                          M_PI, Eigen::Vector3d::UnitX()));
  front.translation = pose * centre - front.rotation * centre;
  return front;
}

TEST(ModifiedCircleGrid, LayoutHasItsOriginAtTheLargeDot) {
  const TargetSpec target = ModifiedGrid(4, 3);
  const std::vector<Eigen::Vector3d> p = CornersInTarget(target);
  EXPECT_TRUE(p[0].isApprox(Eigen::Vector3d(0, 0.04, 0)));  // top-left
  EXPECT_TRUE(p[(3 - 1) * 4].norm() < 1e-12);                // the large dot
  EXPECT_TRUE(p[11].isApprox(Eigen::Vector3d(0.06, 0, 0)));
  EXPECT_EQ(TargetSymmetries(target).size(), 1u) << "nothing to relabel";
}

TEST(ModifiedCircleGrid, CleanViewsWithinFiveHundredthsOfAPixel) {
  const TargetSpec target = ModifiedGrid();
  for (const double tilt : {0.1, 0.5, 0.8}) {
    const Rigid3d pose = FrontPose(target, tilt, 0.2);
    std::vector<CornerObservation> corners;
    ASSERT_TRUE(RenderAndDetect(TestCamera(), target, pose, RenderOptions(),
                                DetectOptions(), &corners))
        << "tilt " << tilt;
    EXPECT_LE(RmsError(corners, TrueCorners(TestCamera(), target, pose),
                       IdentityIds(target)),
              0.05)
        << "tilt " << tilt;
  }
}

// Every roll of the camera gives the physical labelling, within 0.2 px at
// realistic noise; a non-square grid too.
TEST(ModifiedCircleGrid, LargeDotOriginRecoveredUnderRotation) {
  std::uint64_t seed = 40;
  for (const TargetSpec& target : {ModifiedGrid(), ModifiedGrid(9, 7)}) {
    for (const double roll : {0.0, 0.9, 1.7, 2.5, 3.1, -0.8, -1.6, -2.4}) {
      const Rigid3d pose = FrontPose(target, 0.45, roll);
      std::vector<CornerObservation> corners;
      ASSERT_TRUE(RenderAndDetect(TestCamera(), target, pose,
                                  Realistic(seed++), DetectOptions(), &corners))
          << "roll " << roll;
      EXPECT_LE(RmsError(corners, TrueCorners(TestCamera(), target, pose),
                         IdentityIds(target)),
                0.2)
          << target.cols << "x" << target.rows << " roll " << roll;
    }
  }
}

// PnP on the detections gives the rendered pose: the frame is ROS-I's, its
// z axis towards the camera.
TEST(ModifiedCircleGrid, PoseIsRosIndustrialsFrame) {
  const TargetSpec target = ModifiedGrid();
  const Rigid3d pose = FrontPose(target, 0.5, 2.0);
  std::vector<CornerObservation> corners;
  ASSERT_TRUE(RenderAndDetect(TestCamera(), target, pose, Realistic(77),
                              DetectOptions(), &corners));
  Rigid3d estimate;
  std::string error;
  double rms = 0.0;
  ASSERT_TRUE(EstimateCameraFromTarget(TestCamera(), target, corners,
                                       &estimate, &rms, &error))
      << error;
  EXPECT_LT(rms, 0.3);
  EXPECT_LT((estimate.translation - pose.translation).norm(), 2e-3);
  EXPECT_LT(Eigen::AngleAxisd(estimate.rotation.inverse() * pose.rotation)
                .angle(),
            0.01);
  EXPECT_LT(estimate.RotationMatrix()(2, 2), 0.0) << "z towards the camera";
}

TEST(ModifiedCircleGrid, WithoutALargeDotItIsRefused) {
  TargetSpec plain = ModifiedGrid();
  plain.origin_marker = OriginMarker::kNone;
  const Rigid3d pose = FrontPose(plain, 0.3, 0.1);
  cv::Mat image;
  std::string error;
  ASSERT_TRUE(RenderTarget(TestCamera(), plain, ViewPose(plain, 0.3, 0.1),
                           RenderOptions(), &image, &error));
  std::vector<CornerObservation> corners;
  EXPECT_FALSE(
      DetectTarget(image, ModifiedGrid(), DetectOptions(), &corners, &error));
  EXPECT_NE(error.find("no corner dot of the modified circle grid is larger"),
            std::string::npos)
      << error;
  (void)pose;
}

TEST(ModifiedCircleGrid, DatasetKey) {
  testing::TempDir dir;
  const std::string text = R"(format: handeye-dataset/1
setup: eye_in_hand
camera: {width: 640, height: 480, model: pinhole, intrinsics: [600, 600, 320, 240]}
target: {type: circles, cols: 10, rows: 10, square: 0.0254, origin_marker: large_dot}
samples:
  - id: "1"
    base_from_flange: {t: [0, 0, 0], q_wxyz: [1, 0, 0, 0]}
    camera_from_target: {t: [0, 0, 1], q_wxyz: [1, 0, 0, 0]}
)";
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(ParseDataset(text, dir.File("d.yaml"), &dataset, nullptr, &error))
      << error;
  EXPECT_TRUE(HasLargeDotOrigin(*dataset.target));
  EXPECT_NE(DatasetToYaml(dataset).find("origin_marker: large_dot"),
            std::string::npos);
  std::string bad = text;
  bad.replace(bad.find("large_dot"), 9, "big_dot");
  EXPECT_FALSE(ParseDataset(bad, dir.File("d.yaml"), &dataset, nullptr, &error));
  EXPECT_NE(error.find("key 'target.origin_marker': unknown origin marker "
                       "'big_dot'"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace handeye
