// io/formats/dataset_io.h: the samples: ids, joints, observations, images
// and corners.
#include "io/formats/dataset_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/io/formats/dataset_io_test_util.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::StartsWith;
using namespace dataset_test;  // NOLINT: the fixture


TEST_F(DatasetIoTest, DuplicateSampleId) {
  const std::string text = std::string(kHeader) + kGoodSample +
                           Replace(kGoodSample, "joints: [0.1", "joints: [0.7");
  EXPECT_FALSE(Read(text));
  const int first = LineOf(text, "id: \"001\"");
  const int second = LineOf(text, "joints: [0.7") - 1;
  EXPECT_EQ(error_,
            path_ + ":" + std::to_string(second) +
                ": sample \"001\": key 'id': duplicate id (first used "
                "at line " +
                std::to_string(first) + ")");
}

TEST_F(DatasetIoTest, MissingSampleId) {
  ExpectError(std::string(kHeader) + kGoodSample +
                  "  - joints: [0, 0, 0, 0, 0, 0]\n    corners: [[1, 2, 3]]\n",
              "- joints: [0, 0",
              "sample #2: key 'id': missing (every sample needs a unique id, "
              "e.g. id: \"001\")");
}

TEST_F(DatasetIoTest, JointsOfTheWrongLength) {
  ExpectError(std::string(kHeader) + kGoodSample +
                  "  - id: \"003\"\n    joints: [0.1, 0.2, 0.3, 0.4, 0.5]\n"
                  "    corners: [[1, 2, 3]]\n",
              "joints: [0.1, 0.2, 0.3, 0.4, 0.5]\n",
              "sample \"003\": key 'joints': expected 6 values (robot has 6 "
              "joints), got 5");
}

TEST_F(DatasetIoTest, JointsWithoutARobot) {
  ExpectError(Replace(std::string(kHeader) + kGoodSample, "robot: paper\n", ""),
              "joints:",
              "sample \"001\": key 'joints': joint readings need a 'robot' "
              "(the kinematic model) at the top level of the file; or give "
              "'base_from_flange'");
}

TEST_F(DatasetIoTest, SampleWithoutRobotPose) {
  ExpectError(std::string(kHeader) + kGoodSample +
                  "  - id: \"003\"\n    corners: [[1, 2, 3]]\n",
              "id: \"003\"",
              "sample \"003\": no robot pose: give 'base_from_flange' (a pose) "
              "or 'joints' (with a 'robot')");
}

TEST_F(DatasetIoTest, SampleWithoutObservation) {
  ExpectError(std::string(kHeader) + kGoodSample +
                  "  - id: \"003\"\n    joints: [0, 0, 0, 0, 0, 0]\n",
              "id: \"003\"",
              "sample \"003\": no observation of the target: give 'image', "
              "'corners' or 'camera_from_target'");
}

TEST_F(DatasetIoTest, MissingImage) {
  const std::string sample =
      "  - id: \"003\"\n    image: images/003.png\n    joints: [0, 0, 0, 0, 0, "
      "0]\n";
  const std::string what =
      "sample \"003\": key 'image': file 'images/003.png' not found (looked "
      "for '" +
      dir_.File("images/003.png") +
      "'; image paths are relative to the dataset file)";
  ExpectError(std::string(kHeader) + sample, "image:", what);
  // With corners the image is not needed: a warning only.
  ASSERT_TRUE(
      Read(std::string(kHeader) + sample + "    corners: [[1, 2, 3]]\n"))
      << error_;
  EXPECT_THAT(warnings_, ElementsAre(At("image:") + what));
}

TEST_F(DatasetIoTest, ImageWithoutCamera) {
  dir_.Write("a.png", "");
  std::string text =
      std::string(kHeader) +
      "  - id: \"003\"\n    image: a.png\n    joints: [0, 0, 0, 0, 0, 0]\n";
  text = Replace(text,
                 "camera:\n  width: 640\n  height: 480\n  model: opencv\n"
                 "  intrinsics: [500, 500, 320, 240]\n"
                 "  distortion: [0.1, -0.05, 0.001, 0.002, 0.01]\n",
                 "");
  ExpectError(text,
              "image:",
              "sample \"003\": key 'image': an image needs a 'camera' and a "
              "'target' at the top level of the file");
}

TEST_F(DatasetIoTest, CornerIdOutsideTheBoard) {
  ExpectError(std::string(kHeader) +
                  "  - id: \"003\"\n    joints: [0, 0, 0, 0, 0, 0]\n"
                  "    corners:\n      - [0, 1, 2]\n      - [54, 10, 20]\n",
              "[54, 10, 20]",
              "sample \"003\": key 'corners[1]': corner id 54 is outside the "
              "board (ids 0..53 for a 9x6 chessboard)");
  ExpectError(std::string(kHeader) +
                  "  - id: \"003\"\n    joints: [0, 0, 0, 0, 0, 0]\n"
                  "    corners: [[-1, 1, 2]]\n",
              "[[-1, 1, 2]]",
              "sample \"003\": key 'corners[0]': corner id -1 is outside the "
              "board (ids 0..53 for a 9x6 chessboard)");
}

TEST_F(DatasetIoTest, CornerIdTwiceOrNotAnInteger) {
  ExpectError(std::string(kHeader) +
                  "  - id: \"003\"\n    joints: [0, 0, 0, 0, 0, 0]\n"
                  "    corners: [[7, 1, 2], [7, 3, 4]]\n",
              "corners:",
              "sample \"003\": key 'corners[1]': corner id 7 appears twice in "
              "this sample");
  ExpectError(
      std::string(kHeader) +
          "  - id: \"003\"\n    joints: [0, 0, 0, 0, 0, 0]\n"
          "    corners: [[1.5, 1, 2]]\n",
      "corners:",
      "sample \"003\": key 'corners[0][0]': expected an integer, got '1.5'");
  ExpectError(
      std::string(kHeader) +
          "  - id: \"003\"\n    joints: [0, 0, 0, 0, 0, 0]\n"
          "    corners: [[1, 2]]\n",
      "corners:",
      "sample \"003\": key 'corners[0]': expected [id, u, v], got 2 values");
}

TEST_F(DatasetIoTest, CornerOutsideTheImageIsAWarning) {
  ASSERT_TRUE(Read(std::string(kHeader) +
                   "  - id: \"003\"\n    joints: [0, 0, 0, 0, 0, 0]\n"
                   "    corners: [[1, 641, 2]]\n"))
      << error_;
  EXPECT_THAT(warnings_,
              ElementsAre(At("corners:") +
                          "sample \"003\": key 'corners[0]': corner 1 at (641, "
                          "2) lies outside the 640x480 image"));
}

TEST_F(DatasetIoTest, CornersWithoutCameraOrTarget) {
  const std::string no_camera =
      Replace(std::string(kHeader) + kGoodSample,
              "camera:\n  width: 640\n  height: 480\n  model: opencv\n"
              "  intrinsics: [500, 500, 320, 240]\n"
              "  distortion: [0.1, -0.05, 0.001, 0.002, 0.01]\n",
              "");
  ExpectError(no_camera,
              "corners:",
              "sample \"001\": key 'corners': corners need a 'camera' at the "
              "top level of the file (the ids and pixels refer to them)");
  const std::string no_target = Replace(
      std::string(kHeader) + kGoodSample,
      "target:\n  type: chessboard\n  cols: 9\n  rows: 6\n  square: 0.025\n",
      "");
  ExpectError(no_target,
              "corners:",
              "sample \"001\": key 'corners': corners need a 'target' at the "
              "top level of the file (the ids and pixels refer to them)");
}


}  // namespace
}  // namespace handeye
