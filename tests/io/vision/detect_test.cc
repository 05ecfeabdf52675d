#include "io/vision/detect.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "io/vision/image_file.h"
#include "io/vision/render.h"
#include "tests/io/vision/board_views.h"

namespace handeye {
namespace {

using testing::HalfTurnIds;
using testing::IdentityIds;
using testing::Realistic;
using testing::RenderAndDetect;
using testing::RmsError;
using testing::LargeTestCamera;
using testing::TestCamera;
using testing::TestTarget;
using testing::TrueCorners;
using testing::ViewPose;

struct View {
  double tilt, roll;
};

// Renders `target` at `pose`, detects it and returns the RMS pixel error
// against the truth in the orientation that matches best (identity or half
// turn); *half_turn tells which.
double DetectionError(const TargetSpec& target,
                      const Rigid3d& pose,
                      const RenderOptions& render,
                      std::vector<CornerObservation>* corners,
                      bool* half_turn) {
  const CameraModel camera = TestCamera();
  if (!RenderAndDetect(camera, target, pose, render, DetectOptions(),
                       corners)) {
    return 1e9;
  }
  EXPECT_EQ(corners->size(), static_cast<size_t>(NumCorners(target)));
  for (size_t i = 0; i < corners->size(); ++i) {
    EXPECT_EQ((*corners)[i].id, static_cast<int>(i)) << "sorted by id";
  }
  const std::vector<Eigen::Vector2d> truth = TrueCorners(camera, target, pose);
  const double identity = RmsError(*corners, truth, IdentityIds(target));
  const double turned = RmsError(*corners, truth, HalfTurnIds(target));
  *half_turn = turned < identity;
  return std::min(identity, turned);
}

class DetectTargetTest : public ::testing::TestWithParam<TargetType> {};

TEST_P(DetectTargetTest, CleanRendersWithinFiveHundredthsOfAPixel) {
  const TargetSpec target = TestTarget(GetParam());
  for (const View& view : {View{0.1, 0.05}, View{0.55, -0.3}, View{0.9, 0.4}}) {
    std::vector<CornerObservation> corners;
    bool half_turn = false;
    const double rms = DetectionError(target,
                                      ViewPose(target, view.tilt, view.roll),
                                      RenderOptions(),
                                      &corners,
                                      &half_turn);
    EXPECT_LE(rms, 0.05) << TargetTypeName(target.type) << " tilt "
                         << view.tilt;
    // Rolled by less than 90 degrees: id 0 is the target's (0, 0).
    EXPECT_FALSE(half_turn) << TargetTypeName(target.type);
  }
}

TEST_P(DetectTargetTest, RealisticNoiseWithinTwoTenthsOfAPixel) {
  const TargetSpec target = TestTarget(GetParam());
  std::uint64_t seed = 1;
  for (const View& view : {View{0.3, -0.1}, View{0.8, 0.25}}) {
    std::vector<CornerObservation> corners;
    bool half_turn = false;
    const double rms = DetectionError(target,
                                      ViewPose(target, view.tilt, view.roll),
                                      Realistic(seed++),
                                      &corners,
                                      &half_turn);
    EXPECT_LE(rms, 0.2) << TargetTypeName(target.type) << " tilt " << view.tilt;
    EXPECT_FALSE(half_turn);
  }
}

// A camera rolled by ~150 degrees: a symmetric grid comes back relabelled by
// its half turn (the rule of detect.h), still in io/formats/FORMATS.md's layout; the
// 4 x 11 asymmetric grid has no symmetry that keeps its front side, so its
// ids stay the physical ones.
TEST_P(DetectTargetTest, RolledViewKeepsTheLayout) {
  const TargetSpec target = TestTarget(GetParam());
  std::vector<CornerObservation> corners;
  bool half_turn = false;
  const double rms = DetectionError(
      target, ViewPose(target, 0.4, 2.6), Realistic(9), &corners, &half_turn);
  EXPECT_LE(rms, 0.2);
  EXPECT_EQ(half_turn, target.type != TargetType::kAsymmetricCircles);
}

TEST_P(DetectTargetTest, NoBoardFailsWithAMessage) {
  const TargetSpec target = TestTarget(GetParam());
  // The board far off to the side: the image shows only the background.
  Rigid3d pose = ViewPose(target, 0.2, 0.0);
  pose.translation.x() += 2.0;
  cv::Mat image;
  std::string error;
  ASSERT_TRUE(
      RenderTarget(TestCamera(), target, pose, Realistic(3), &image, &error));
  std::vector<CornerObservation> corners;
  EXPECT_FALSE(DetectTarget(image, target, DetectOptions(), &corners, &error));
  EXPECT_NE(error.find(target.type == TargetType::kChessboard ? "chessboard"
                                                              : "circle grid"),
            std::string::npos)
      << error;
}

INSTANTIATE_TEST_SUITE_P(AllTypes,
                         DetectTargetTest,
                         ::testing::Values(TargetType::kChessboard,
                                           TargetType::kCircles,
                                           TargetType::kAsymmetricCircles),
                         [](const ::testing::TestParamInfo<TargetType>& info) {
                           return std::string(TargetTypeName(info.param));
                         });

TEST(DetectTarget, PerspectiveCorrectionMattersForCircles) {
  const TargetSpec target = TestTarget(TargetType::kCircles);
  const CameraModel camera = TestCamera();
  const Rigid3d pose = ViewPose(target, 0.9, 0.2, 0.35);
  cv::Mat image;
  std::string error;
  ASSERT_TRUE(
      RenderTarget(camera, target, pose, RenderOptions(), &image, &error));
  const std::vector<Eigen::Vector2d> truth = TrueCorners(camera, target, pose);
  double rms[2];
  for (int correct = 0; correct < 2; ++correct) {
    DetectOptions options;
    options.circles.correct_perspective = correct == 1;
    std::vector<CornerObservation> corners;
    ASSERT_TRUE(DetectTarget(image, target, options, &corners, &error))
        << error;
    rms[correct] = RmsError(corners, truth, IdentityIds(target));
  }
  EXPECT_GT(rms[0], 0.05);
  EXPECT_LT(rms[1], 0.03);
}

TEST(DetectTarget, AcceptsColourImages) {
  const TargetSpec target = TestTarget(TargetType::kChessboard);
  cv::Mat grey, colour;
  std::string error;
  ASSERT_TRUE(RenderTarget(TestCamera(),
                           target,
                           ViewPose(target, 0.3, 0.1),
                           Realistic(5),
                           &grey,
                           &error));
  cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
  std::vector<CornerObservation> corners;
  EXPECT_TRUE(DetectTarget(colour, target, DetectOptions(), &corners, &error))
      << error;
  EXPECT_EQ(corners.size(), 54u);
}

TEST(DetectTarget, RefusesWhatItCannotDetect) {
  TargetSpec charuco = TestTarget(TargetType::kChessboard);
  charuco.type = TargetType::kCharuco;
  cv::Mat image(480, 640, CV_8UC1, cv::Scalar(128));
  std::vector<CornerObservation> corners;
  std::string error;
  EXPECT_FALSE(DetectTarget(image, charuco, DetectOptions(), &corners, &error));
  EXPECT_NE(error.find("charuco"), std::string::npos) << error;

  const TargetSpec board = TestTarget(TargetType::kChessboard);
  EXPECT_FALSE(
      DetectTarget(cv::Mat(), board, DetectOptions(), &corners, &error));
  EXPECT_FALSE(DetectTarget(cv::Mat(480, 640, CV_32F, cv::Scalar(0)),
                            board,
                            DetectOptions(),
                            &corners,
                            &error));
  DetectOptions bad;
  bad.subpix_pre_blur_sigma = -1.0;
  EXPECT_FALSE(DetectTarget(image, board, bad, &corners, &error));
  EXPECT_NE(error.find("subpix_pre_blur_sigma"), std::string::npos);
}

// A 1600 x 1200 image is searched at 800 x 600 (DetectOptions'
// detect_max_side) and its corners refined in the full image: the corners
// DetectTarget returns are those of the shrunk search, and they are as
// close to the rendered truth as the full-size detection of the 640 x 480
// views above (0.05 px clean, 0.2 px realistic; the full-size search gets
// 0.017-0.029 px on such views, the shrunk one the same to 1e-4 px).
TEST(DetectTarget, LargeImageSearchedShrunkWithFullSizeAccuracy) {
  const CameraModel camera = LargeTestCamera();
  const TargetSpec target = TestTarget(TargetType::kChessboard);
  struct LargeView {
    double tilt, roll, distance;
    bool realistic;
  };
  for (const LargeView& view : {LargeView{0.15, 0.1, 0.8, false},
                                LargeView{0.65, -0.3, 1.8, true}}) {
    const Rigid3d pose = ViewPose(target, view.tilt, view.roll, view.distance);
    cv::Mat image;
    std::string error;
    ASSERT_TRUE(RenderTarget(camera, target, pose,
                             view.realistic ? Realistic(11) : RenderOptions(),
                             &image, &error));
    std::vector<Eigen::Vector2d> shrunk;
    ASSERT_TRUE(internal::DetectChessboardAtScale(
        image, target, DetectOptions(), 2, &shrunk, &error))
        << error;
    std::vector<CornerObservation> corners;
    ASSERT_TRUE(
        DetectTarget(image, target, DetectOptions(), &corners, &error))
        << error;
    ASSERT_EQ(corners.size(), shrunk.size());
    for (const CornerObservation& c : corners) {
      double nearest = 1e9;
      for (const Eigen::Vector2d& p : shrunk) {
        nearest = std::min(nearest, (p - c.uv).norm());
      }
      EXPECT_LT(nearest, 1e-9) << "corner " << c.id;
    }
    const std::vector<Eigen::Vector2d> truth =
        TrueCorners(camera, target, pose);
    const double rms = std::min(RmsError(corners, truth, IdentityIds(target)),
                                RmsError(corners, truth, HalfTurnIds(target)));
    EXPECT_LE(rms, view.realistic ? 0.2 : 0.05) << "tilt " << view.tilt;
  }
}

// OrderIds on the true corners of views rolled all the way round: the
// labelling is the identity up to +-90 degrees of roll, the half turn past
// that, and a mirrored detector order is refused.
TEST(OrderIds, FollowsTheImageAxes) {
  const CameraModel camera = TestCamera();
  const TargetSpec target = TestTarget(TargetType::kChessboard);
  for (double roll = -3.0; roll <= 3.0; roll += 0.5) {
    const std::vector<Eigen::Vector2d> truth =
        TrueCorners(camera, target, ViewPose(target, 0.3, roll, 0.8));
    std::vector<int> ids;
    std::string error;
    ASSERT_TRUE(internal::OrderIds(target, truth, &ids, &error)) << error;
    EXPECT_EQ(
        ids,
        std::abs(roll) < M_PI / 2 ? IdentityIds(target) : HalfTurnIds(target))
        << "roll " << roll;
  }
  std::vector<Eigen::Vector2d> mirrored =
      TrueCorners(camera, target, ViewPose(target, 0.3, 0.0, 0.8));
  for (int r = 0; r < target.rows; ++r) {
    std::reverse(mirrored.begin() + r * target.cols,
                 mirrored.begin() + (r + 1) * target.cols);
  }
  // A mirrored chessboard is its own mirror symmetry: relabelled, not
  // refused. A shuffled order is refused.
  std::vector<int> ids;
  std::string error;
  EXPECT_TRUE(internal::OrderIds(target, mirrored, &ids, &error));
  EXPECT_EQ(ids[0], target.cols - 1);
  std::vector<Eigen::Vector2d> shuffled = mirrored;
  std::swap(shuffled[0], shuffled[30]);
  std::swap(shuffled[5], shuffled[17]);
  EXPECT_FALSE(internal::OrderIds(target, shuffled, &ids, &error));
  EXPECT_NE(error.find("layout"), std::string::npos) << error;
}

class LoadImageGrayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("handeye_detect_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(LoadImageGrayTest, ReadsAValidImage) {
  cv::Mat image(48, 64, CV_8UC1);
  cv::randu(image, 0, 255);
  const std::string path = (dir_ / "ok.png").string();
  std::string error;
  ASSERT_TRUE(WritePngFile(path, image, &error)) << error;
  cv::Mat loaded;
  ASSERT_TRUE(LoadImageGray(path, &loaded, &error)) << error;
  EXPECT_EQ(cv::norm(loaded, image, cv::NORM_INF), 0.0);
}

TEST_F(LoadImageGrayTest, RefusesACorruptFileWithItsPath) {
  const std::string path = (dir_ / "corrupt.png").string();
  {
    std::ofstream out(path, std::ios::binary);
    const char junk[] = "\x89PNG\r\n\x1a\n this is not an image \x01\x02\x03";
    out.write(junk, sizeof(junk));
  }
  cv::Mat loaded;
  std::string error;
  EXPECT_FALSE(LoadImageGray(path, &loaded, &error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
}

TEST_F(LoadImageGrayTest, RefusesAMissingFileAndADirectory) {
  cv::Mat loaded;
  std::string error;
  const std::string missing = (dir_ / "missing.png").string();
  EXPECT_FALSE(LoadImageGray(missing, &loaded, &error));
  EXPECT_NE(error.find(missing), std::string::npos) << error;
  EXPECT_FALSE(LoadImageGray(dir_.string(), &loaded, &error));
  EXPECT_NE(error.find("not a regular file"), std::string::npos) << error;
}

}  // namespace
}  // namespace handeye
