// io/formats/dataset_io.h: the robot, camera and target sections.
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


TEST_F(DatasetIoTest, PointsTargetInMillimetres) {
  const std::string body = R"(
samples:
  - id: "1"
    base_from_flange: {t: [0, 0, 0], q_wxyz: [1, 0, 0, 0]}
    corners: [[0, 10, 10], [3, 20, 20]]
)";
  ASSERT_TRUE(Read(R"(format: handeye-dataset/1
setup: eye_in_hand
units: {length: mm}
camera: {width: 100, height: 100}
target:
  type: points
  points: [[0, 0, 0], [10, 0, 0], [0, 20, 0], [5, 5, 1.5]]
)" + body))
      << error_;
  const Dataset in_mm = dataset_;
  ASSERT_TRUE(Read(R"(format: handeye-dataset/1
setup: eye_in_hand
camera: {width: 100, height: 100}
target:
  type: points
  points: [[0, 0, 0], [0.01, 0, 0], [0, 0.02, 0], [0.005, 0.005, 0.0015]]
)" + body))
      << error_;
  ExpectDatasetNear(in_mm, dataset_, kTol);
  EXPECT_EQ(dataset_.camera->model, CameraModelType::kPinhole);
  EXPECT_EQ(NumCorners(*dataset_.target), 4);
}


TEST_F(DatasetIoTest, BuiltinRobotForms) {
  const std::string samples =
      "samples:\n  - id: \"1\"\n    joints: [0, 0, 0, 0, 0, 0]\n"
      "    camera_from_target: {t: [0, 0, 1], q_wxyz: [1, 0, 0, 0]}\n";
  const std::string head = "format: handeye-dataset/1\nsetup: eye_in_hand\n";
  ASSERT_TRUE(Read(head + "robot: paper\n" + samples)) << error_;
  ExpectRobotNear(*dataset_.robot, PaperRobot(), 0.0);
  ASSERT_TRUE(Read(head + "robot: {model: paper}\n" + samples)) << error_;
  ExpectRobotNear(*dataset_.robot, PaperRobot(), 0.0);
  ASSERT_TRUE(Read(head +
                   "robot: {model: paper, last_from_flange: {t: [0, 0, 0.1], "
                   "q_wxyz: [1, 0, 0, 0]}}\n" +
                   samples))
      << error_;
  EXPECT_NEAR(dataset_.robot->last_from_flange.translation.z(), 0.1, kTol);
  ExpectError(head + "robot: ur5\n" + samples,
              "robot: ur5",
              "key 'robot': unknown built-in robot 'ur5' (known: paper, panda, "
              "positioner, scara); or give {convention, joints}");
  ExpectError(
      head + "robot: {model: paper, convention: modified_dh}\n" + samples,
      "robot:",
      "key 'robot': give either 'model' (a built-in robot) or "
      "'convention' and 'joints', not both");
  ExpectError(head + "robot: {joints: [{a: 0}]}\n" + samples,
              "robot:",
              "key 'robot.convention': missing (modified_dh or standard_dh)");
}


TEST_F(DatasetIoTest, SquareMustBePositive) {
  ExpectError(Replace(std::string(kHeader) + kGoodSample,
                      "square: 0.025",
                      "square: -0.025"),
              "square:",
              "key 'target.square': must be positive, got -0.025");
  ExpectError(
      Replace(std::string(kHeader) + kGoodSample, "square: 0.025", "square: 0"),
      "square:",
      "key 'target.square': must be positive, got 0");
}

TEST_F(DatasetIoTest, TargetProblems) {
  const std::string base = std::string(kHeader) + kGoodSample;
  ExpectError(Replace(base, "type: chessboard", "type: checkerboard"),
              "type:",
              "key 'target.type': unknown target type 'checkerboard' "
              "(chessboard, charuco, circles, asymmetric_circles, points or "
              "marker)");
  ExpectError(Replace(base, "cols: 9", "cols: 1"),
              "cols:",
              "key 'target.cols': expected at least 2 inner corners, got 1");
  ExpectError(Replace(base, "  rows: 6\n", ""),
              "type:",
              "key 'target.rows': missing (number of inner corners)");
  ExpectError(Replace(base, "type: chessboard", "type: charuco"),
              "type:",
              "key 'target.marker': missing (the ArUco marker side)");
  ExpectError(
      Replace(base, "type: chessboard", "type: charuco\n  marker: 0.03"),
      "marker:",
      "key 'target.marker': the marker must be smaller than the square");
  ExpectError(Replace(base,
                      "type: chessboard",
                      "type: charuco\n  marker: 0.02\n  dictionary: 6X6_250"),
              "dictionary:",
              "key 'target.dictionary': expected an OpenCV predefined "
              "dictionary name such as DICT_6X6_250, got '6X6_250'");
}

TEST_F(DatasetIoTest, CameraProblems) {
  const std::string base = std::string(kHeader) + kGoodSample;
  ExpectError(
      Replace(base, "model: opencv", "model: fisheye"),
      "model:",
      "key 'camera.model': unknown camera model 'fisheye' (pinhole, opencv, "
      "kannala_brandt, double_sphere, eucm or mei)");
  // A wide-angle model with the wrong number of coefficients, and one
  // with intrinsics but no distortion.
  ExpectError(Replace(Replace(base, "model: opencv", "model: double_sphere"),
                      "[0.1, -0.05, 0.001, 0.002, 0.01]", "[0.1, -0.05, 0.5]"),
              "distortion:",
              "key 'camera.distortion': expected 2 values [xi, alpha] for "
              "model 'double_sphere', got 3");
  ExpectError(
      Replace(base, "[0.1, -0.05, 0.001, 0.002, 0.01]", "[0.1, -0.05, 0.001]"),
      "distortion:",
      "key 'camera.distortion': expected 4, 5 or 8 values (k1 k2 p1 p2 "
      "[k3 [k4 k5 k6]]), got 3");
  ExpectError(Replace(base, "model: opencv", "model: pinhole"),
              "distortion:",
              "key 'camera.distortion': model 'pinhole' has no distortion; use "
              "model 'opencv' for k1 k2 p1 p2 [k3 [k4 k5 k6]]");
  ExpectError(Replace(base, "width: 640", "width: 0"),
              "width:",
              "key 'camera.width': must be positive, got 0");
  ExpectError(Replace(base, "width: 640", "width: 640.5"),
              "width:",
              "key 'camera.width': expected an integer, got '640.5'");
  ExpectError(Replace(base, "[500, 500, 320, 240]", "[-500, 500, 320, 240]"),
              "intrinsics:",
              "key 'camera.intrinsics': [fx, fy, cx, cy]: fx and fy must be "
              "positive, got -500 and 500");
  ExpectError(Replace(base, "[500, 500, 320, 240]", "[500, 500, 320]"),
              "intrinsics:",
              "key 'camera.intrinsics': expected 4 values, got 3");
}


}  // namespace
}  // namespace handeye

namespace handeye {
namespace {

// Every wide-angle model reads with its coefficients and writes back as it
// was read.
TEST_F(DatasetIoTest, WideAngleModelsReadAndWriteBack) {
  const std::string base = std::string(kHeader) + kGoodSample;
  const struct {
    const char* name;
    const char* distortion;
    CameraModelType model;
    size_t count;
  } cases[] = {
      {"kannala_brandt", "[0.02, -0.005, 0.001, -0.0002]",
       CameraModelType::kKannalaBrandt, 4},
      {"double_sphere", "[-0.2, 0.6]", CameraModelType::kDoubleSphere, 2},
      {"eucm", "[0.6, 1.1]", CameraModelType::kEucm, 2},
      {"mei", "[1.2, -0.15, 0.03, 0.0002, -0.0001]", CameraModelType::kMei, 5},
  };
  for (const auto& c : cases) {
    const std::string text =
        Replace(Replace(base, "model: opencv", std::string("model: ") + c.name),
                "[0.1, -0.05, 0.001, 0.002, 0.01]", c.distortion);
    ASSERT_TRUE(Read(text)) << error_;
    ASSERT_TRUE(dataset_.camera.has_value());
    EXPECT_EQ(dataset_.camera->model, c.model);
    EXPECT_EQ(dataset_.camera->distortion.size(), c.count);
    const Dataset first = dataset_;
    ASSERT_TRUE(Read(DatasetToYaml(first))) << error_;
    EXPECT_EQ(dataset_.camera->model, c.model);
    EXPECT_EQ(dataset_.camera->distortion, first.camera->distortion);
  }
  // Intrinsics without the model's coefficients.
  std::string missing = Replace(base, "model: opencv", "model: eucm");
  missing = Replace(missing, "  distortion: [0.1, -0.05, 0.001, 0.002, 0.01]\n",
                    "");
  EXPECT_FALSE(Read(missing));
  EXPECT_NE(error_.find("model 'eucm' with intrinsics needs distortion"),
            std::string::npos)
      << error_;
}

}  // namespace
}  // namespace handeye
