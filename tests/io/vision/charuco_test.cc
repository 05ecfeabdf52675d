// ChArUco boards: the rendered board against OpenCV 4.6's own drawing, and
// detection of rendered views (whole, partial, rolled) against the true
// projection of core/target.h's corners.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgproc.hpp>

#include "io/vision/detect.h"
#include "io/vision/render.h"
#include "tests/io/vision/board_views.h"

namespace handeye {
namespace {

using testing::IdentityIds;
using testing::Realistic;
using testing::RenderAndDetect;
using testing::RmsError;
using testing::LargeTestCamera;
using testing::TestCamera;
using testing::TrueCorners;
using testing::ViewPose;

TargetSpec Charuco() {
  TargetSpec target;
  target.type = TargetType::kCharuco;
  target.cols = 5;
  target.rows = 7;
  target.square = 0.03;
  target.marker = 0.022;
  target.dictionary = "DICT_6X6_250";
  return target;
}

// Detection error of every corner found, against the truth of its id; the
// number found in *count.
double Error(const TargetSpec& target, const Rigid3d& pose,
             const RenderOptions& render, int* count,
             const CameraModel& camera = TestCamera()) {
  std::vector<CornerObservation> corners;
  if (!RenderAndDetect(camera, target, pose, render, DetectOptions(),
                       &corners)) {
    return 1e9;
  }
  for (size_t i = 1; i < corners.size(); ++i) {
    EXPECT_LT(corners[i - 1].id, corners[i].id) << "sorted by id";
  }
  *count = static_cast<int>(corners.size());
  return RmsError(corners, TrueCorners(camera, target, pose),
                  IdentityIds(target));
}

// Fronto-parallel, one square = 40 pixels, the board's origin on the
// top-left pixel's outer corner: our rendering must be OpenCV's drawing.
TEST(Charuco, RenderingIsOpenCvsBoard) {
  TargetSpec target = Charuco();
  target.square = 0.040;
  target.marker = 0.032;  // 8 bits of 4 px: whole pixels
  CameraModel camera;
  camera.width = 200;
  camera.height = 280;
  camera.fx = camera.fy = 1000.0;
  camera.cx = camera.cy = -0.5;
  Rigid3d pose;
  pose.translation = Eigen::Vector3d(0.0, 0.0, 1.0);
  RenderOptions options;
  options.margin = 0.0;
  cv::Mat ours;
  std::string error;
  ASSERT_TRUE(RenderTarget(camera, target, pose, options, &ours, &error))
      << error;
  const cv::Ptr<cv::aruco::CharucoBoard> board =
      cv::aruco::CharucoBoard::create(
          5, 7, 0.04f, 0.032f,
          cv::aruco::getPredefinedDictionary(cv::aruco::DICT_6X6_250));
  cv::Mat theirs;
  board->draw(cv::Size(200, 280), theirs, 0, 1);
  ASSERT_EQ(theirs.size(), ours.size());
  cv::Mat a, b;
  cv::threshold(ours, a, 128, 255, cv::THRESH_BINARY);
  cv::threshold(theirs, b, 128, 255, cv::THRESH_BINARY);
  // OpenCV rounds the marker placement to whole pixels its own way: compare
  // the pixels at least one pixel away from every edge of ours.
  cv::Mat low, high;
  cv::erode(a, low, cv::Mat::ones(3, 3, CV_8U));
  cv::dilate(a, high, cv::Mat::ones(3, 3, CV_8U));
  const cv::Mat interior = low == high;
  ASSERT_GT(cv::countNonZero(interior), 0.5 * a.total());
  cv::Mat differ = (a != b) & interior;
  EXPECT_EQ(cv::countNonZero(differ), 0);
  // A board drawn upside down (the pre-4.6 convention; the squares match,
  // the markers do not) would differ.
  cv::Mat flipped;
  cv::flip(b, flipped, 0);
  differ = (a != flipped) & interior;
  EXPECT_GT(cv::countNonZero(differ), 0.02 * a.total());
}

TEST(Charuco, CleanViewsWithinFiveHundredthsOfAPixel) {
  const TargetSpec target = Charuco();
  for (const double tilt : {0.1, 0.5, 0.8}) {
    int count = 0;
    const double rms =
        Error(target, ViewPose(target, tilt, 0.2), RenderOptions(), &count);
    EXPECT_LE(rms, 0.05) << "tilt " << tilt;
    EXPECT_EQ(count, NumCorners(target)) << "tilt " << tilt;
  }
}

TEST(Charuco, RealisticNoiseWithinTwoTenthsOfAPixel) {
  const TargetSpec target = Charuco();
  std::uint64_t seed = 11;
  for (const double tilt : {0.3, 0.7}) {
    int count = 0;
    const double rms =
        Error(target, ViewPose(target, tilt, -0.3), Realistic(seed++), &count);
    EXPECT_LE(rms, 0.2) << "tilt " << tilt;
    EXPECT_GE(count, NumCorners(target) - 2) << "tilt " << tilt;
  }
}

// A 1600 x 1200 image (the size of the ROS-I ChArUco set) is as close to
// the rendered truth as the 640 x 480 views above (measured: 0.011-0.017 px
// clean, 0.027-0.034 px realistic). The markers are searched in the full
// image: a search at half size, its corners refined in the full image, is
// 25-40 % less accurate on these views.
TEST(Charuco, LargeImageWithinTheAccuracyOfSmallOnes) {
  const CameraModel camera = LargeTestCamera();
  const TargetSpec target = Charuco();
  std::uint64_t seed = 31;
  for (const double tilt : {0.1, 0.5, 0.8}) {
    int count = 0;
    const double clean = Error(target, ViewPose(target, tilt, 0.2, 0.6),
                               RenderOptions(), &count, camera);
    EXPECT_LE(clean, 0.05) << "tilt " << tilt;
    EXPECT_EQ(count, NumCorners(target)) << "tilt " << tilt;
    const double noisy = Error(target, ViewPose(target, tilt, -0.3, 0.9),
                               Realistic(seed++), &count, camera);
    EXPECT_LE(noisy, 0.2) << "tilt " << tilt;
    EXPECT_GE(count, NumCorners(target) - 2) << "tilt " << tilt;
  }
}

// Rolled by ~150 degrees: the markers give every corner its physical id
// (no half-turn relabelling as for a plain chessboard).
TEST(Charuco, RolledViewKeepsPhysicalIds) {
  const TargetSpec target = Charuco();
  int count = 0;
  const double rms =
      Error(target, ViewPose(target, 0.4, 2.6), Realistic(21), &count);
  EXPECT_LE(rms, 0.2);
  EXPECT_EQ(count, NumCorners(target));
}

// The board half out of the image: the corners seen, each with its id.
TEST(Charuco, PartialViewHasCorrectIds) {
  const TargetSpec target = Charuco();
  const CameraModel camera = TestCamera();
  const Rigid3d pose =
      ViewPose(target, 0.3, 0.1, 0.4, Eigen::Vector2d(0.19, 0.0));
  const std::vector<Eigen::Vector2d> truth = TrueCorners(camera, target, pose);
  int inside = 0;
  for (const Eigen::Vector2d& uv : truth) {
    inside += uv.x() >= 0 && uv.x() < camera.width && uv.y() >= 0 &&
              uv.y() < camera.height;
  }
  ASSERT_LT(inside, NumCorners(target)) << "the view must cut the board";
  std::vector<CornerObservation> corners;
  ASSERT_TRUE(RenderAndDetect(camera, target, pose, Realistic(31),
                              DetectOptions(), &corners));
  EXPECT_GE(static_cast<int>(corners.size()), 6);
  EXPECT_LE(static_cast<int>(corners.size()), inside);
  for (const CornerObservation& c : corners) {
    EXPECT_LT((c.uv - truth[c.id]).norm(), 0.5) << "corner " << c.id;
  }
}

// Squares of ~25 px with markers of 3/4 of the square (`handeye simulate`'s
// board): the white margin around the markers is ~3 px, and a refinement
// window kept inside it was off by up to 1.7 px; the masked one is not.
TEST(Charuco, SmallSquaresWithLargeMarkers) {
  TargetSpec target = Charuco();
  target.marker = 0.0225;
  CameraModel camera;
  camera.width = 800;
  camera.height = 600;
  camera.fx = camera.fy = 700.0;
  camera.cx = 399.5;
  camera.cy = 299.5;
  std::uint64_t seed = 51;
  for (const double tilt : {0.2, 0.6}) {
    const Rigid3d pose = ViewPose(target, tilt, 0.3, 0.8);
    std::vector<CornerObservation> corners;
    ASSERT_TRUE(RenderAndDetect(camera, target, pose, Realistic(seed++),
                                DetectOptions(), &corners));
    EXPECT_EQ(corners.size(), 24u);
    const std::vector<Eigen::Vector2d> truth =
        TrueCorners(camera, target, pose);
    double sum2 = 0.0, worst = 0.0;
    for (const CornerObservation& c : corners) {
      const double e = (c.uv - truth[c.id]).norm();
      sum2 += e * e;
      worst = std::max(worst, e);
    }
    EXPECT_LE(std::sqrt(sum2 / corners.size()), 0.1) << "tilt " << tilt;
    EXPECT_LE(worst, 0.25) << "tilt " << tilt;
  }
}

TEST(Charuco, NoBoardAndBadBoardsFailWithAMessage) {
  TargetSpec target = Charuco();
  cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(128));
  std::vector<CornerObservation> corners;
  std::string error;
  EXPECT_FALSE(DetectTarget(blank, target, DetectOptions(), &corners, &error));
  EXPECT_NE(error.find("charuco 5x7"), std::string::npos) << error;
  EXPECT_NE(error.find("no ArUco markers"), std::string::npos) << error;

  target.dictionary = "DICT_4X4_50";
  target.cols = 11;
  target.rows = 11;  // 60 markers
  EXPECT_FALSE(DetectTarget(blank, target, DetectOptions(), &corners, &error));
  EXPECT_NE(error.find("has 50"), std::string::npos) << error;

  target = Charuco();
  target.dictionary = "DICT_9X9_1";
  cv::Mat image;
  EXPECT_FALSE(RenderTarget(TestCamera(), target, ViewPose(target, 0.1, 0.0),
                            RenderOptions(), &image, &error));
  EXPECT_NE(error.find("DICT_9X9_1"), std::string::npos) << error;
}

}  // namespace
}  // namespace handeye

namespace handeye {
namespace {

// core/target's dictionary sizes (used by the dataset reader, which links no
// OpenCV) are OpenCV's own, for every predefined dictionary.
TEST(Charuco, CoreDictionarySizesAreOpenCvs) {
  for (int index = 0;; ++index) {
    const std::string name = ArucoDictionaryName(index);
    if (name.empty()) {
      EXPECT_EQ(index, 21);
      break;
    }
    const cv::Ptr<cv::aruco::Dictionary> dict =
        cv::aruco::getPredefinedDictionary(index);
    EXPECT_EQ(ArucoDictionarySize(name), dict->bytesList.rows) << name;
  }
  EXPECT_EQ(ArucoDictionarySize("DICT_9X9_1"), 0);
}

}  // namespace
}  // namespace handeye
