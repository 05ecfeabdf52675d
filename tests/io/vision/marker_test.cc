// A single ArUco / AprilTag marker target: rendering, detection of its four
// corners against the true projection, the corner order, and the dataset
// keys that describe it.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/formats/dataset_io.h"
#include "io/vision/detect.h"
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

TargetSpec Marker(const std::string& dictionary, int id) {
  TargetSpec target;
  target.type = TargetType::kMarker;
  target.marker = 0.08;
  target.dictionary = dictionary;
  target.marker_id = id;
  return target;
}

double Error(const TargetSpec& target, const Rigid3d& pose,
             const RenderOptions& render, const DetectOptions& detect) {
  const CameraModel camera = TestCamera();
  std::vector<CornerObservation> corners;
  if (!RenderAndDetect(camera, target, pose, render, detect, &corners)) {
    return 1e9;
  }
  EXPECT_EQ(corners.size(), 4u);
  return RmsError(corners, TrueCorners(camera, target, pose),
                  IdentityIds(target));
}

class MarkerTest : public ::testing::TestWithParam<const char*> {};

TEST_P(MarkerTest, CleanViewsWithinFiveHundredthsOfAPixel) {
  const TargetSpec target = Marker(GetParam(), 7);
  for (const double tilt : {0.1, 0.5, 0.8}) {
    EXPECT_LE(Error(target, ViewPose(target, tilt, 0.3), RenderOptions(),
                    DetectOptions()),
              0.05)
        << "tilt " << tilt;
  }
}

TEST_P(MarkerTest, RealisticNoiseWithinTwoTenthsOfAPixel) {
  const TargetSpec target = Marker(GetParam(), 7);
  std::uint64_t seed = 3;
  for (const double tilt : {0.3, 0.7}) {
    EXPECT_LE(Error(target, ViewPose(target, tilt, -0.4), Realistic(seed++),
                    DetectOptions()),
              0.2)
        << "tilt " << tilt;
  }
}

// Rolled by ~150 degrees, corner 0 is still the printed top-left corner.
TEST_P(MarkerTest, RolledViewKeepsTheCornerOrder) {
  const TargetSpec target = Marker(GetParam(), 7);
  EXPECT_LE(Error(target, ViewPose(target, 0.4, 2.6), Realistic(9),
                  DetectOptions()),
            0.2);
}

INSTANTIATE_TEST_SUITE_P(Dictionaries, MarkerTest,
                         ::testing::Values("DICT_4X4_50", "DICT_6X6_250",
                                           "DICT_APRILTAG_36h11"));

// The edge fit beats OpenCV's own sub-pixel corners on a blurred view.
TEST(Marker, EdgeFitIsMoreAccurateThanCornerSubPix) {
  const TargetSpec target = Marker("DICT_APRILTAG_36h11", 3);
  RenderOptions blurred;
  blurred.blur_sigma_px = 1.5;
  DetectOptions opencv;
  opencv.aruco.refine_marker_edges = false;
  const Rigid3d pose = ViewPose(target, 0.6, 0.2);
  const double ours = Error(target, pose, blurred, DetectOptions());
  const double theirs = Error(target, pose, blurred, opencv);
  EXPECT_LT(ours, 0.05);
  EXPECT_LT(ours, theirs);
}

TEST(Marker, AnotherMarkerIsNotTheTarget) {
  const TargetSpec drawn = Marker("DICT_6X6_250", 12);
  cv::Mat image;
  std::string error;
  ASSERT_TRUE(RenderTarget(TestCamera(), drawn, ViewPose(drawn, 0.2, 0.0),
                           RenderOptions(), &image, &error));
  const TargetSpec wanted = Marker("DICT_6X6_250", 13);
  std::vector<CornerObservation> corners;
  EXPECT_FALSE(DetectTarget(image, wanted, DetectOptions(), &corners, &error));
  EXPECT_NE(error.find("marker 13 of DICT_6X6_250 not found (markers seen: 12)"),
            std::string::npos)
      << error;
  TargetSpec outside = Marker("DICT_4X4_50", 50);
  EXPECT_FALSE(
      RenderTarget(TestCamera(), outside, ViewPose(drawn, 0.2, 0.0),
                   RenderOptions(), &image, &error));
  EXPECT_NE(error.find("marker id 50 is not in DICT_4X4_50"), std::string::npos)
      << error;
}

TEST(Marker, TargetPointsAreTheCornersAroundTheCentre) {
  const TargetSpec target = Marker("DICT_4X4_50", 0);
  ASSERT_EQ(NumCorners(target), 4);
  const std::vector<Eigen::Vector3d> p = CornersInTarget(target);
  EXPECT_TRUE(p[0].isApprox(Eigen::Vector3d(-0.04, -0.04, 0)));
  EXPECT_TRUE(p[1].isApprox(Eigen::Vector3d(0.04, -0.04, 0)));
  EXPECT_TRUE(p[2].isApprox(Eigen::Vector3d(0.04, 0.04, 0)));
  EXPECT_TRUE(p[3].isApprox(Eigen::Vector3d(-0.04, 0.04, 0)));
}

constexpr char kDataset[] = R"(format: handeye-dataset/1
setup: eye_in_hand
units: {length: mm, angle: rad}
camera: {width: 640, height: 480, model: pinhole, intrinsics: [600, 600, 320, 240]}
target:
  type: marker
  marker: 80
  dictionary: DICT_APRILTAG_36h11
  marker_id: 5
samples:
  - id: "1"
    base_from_flange: {t: [0, 0, 0], q_wxyz: [1, 0, 0, 0]}
    corners: [[0, 10, 10], [1, 20, 10], [2, 20, 20], [3, 10, 20]]
)";

TEST(Marker, DatasetKeysRoundTrip) {
  testing::TempDir dir;
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(ParseDataset(kDataset, dir.File("d.yaml"), &dataset, nullptr,
                           &error))
      << error;
  ASSERT_TRUE(dataset.target.has_value());
  EXPECT_EQ(dataset.target->type, TargetType::kMarker);
  EXPECT_DOUBLE_EQ(dataset.target->marker, 0.08);
  EXPECT_EQ(dataset.target->dictionary, "DICT_APRILTAG_36h11");
  EXPECT_EQ(dataset.target->marker_id, 5);
  Dataset again;
  ASSERT_TRUE(ParseDataset(DatasetToYaml(dataset), dir.File("e.yaml"), &again,
                           nullptr, &error))
      << error;
  EXPECT_EQ(again.target->marker_id, 5);
  EXPECT_DOUBLE_EQ(again.target->marker, 0.08);

  std::string bad = kDataset;
  bad.replace(bad.find("marker_id: 5"), 12, "marker_id: 600");
  EXPECT_FALSE(ParseDataset(bad, dir.File("d.yaml"), &dataset, nullptr, &error));
  EXPECT_NE(error.find("key 'target.marker_id': marker id 600 is not in "
                       "DICT_APRILTAG_36h11 (ids 0..586)"),
            std::string::npos)
      << error;
  bad = kDataset;
  bad.replace(bad.find("DICT_APRILTAG_36h11"), 19, "APRILTAG_36h11");
  EXPECT_FALSE(ParseDataset(bad, dir.File("d.yaml"), &dataset, nullptr, &error));
  EXPECT_NE(error.find("key 'target.dictionary'"), std::string::npos) << error;
}

}  // namespace
}  // namespace handeye
