// io/formats/dataset_io.h: the pose encodings, units, and the refusals and
// repairs of rotations (io/formats/FORMATS.md's tolerances).
#include "io/formats/dataset_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "io/formats/internal/yaml_writer.h"
#include "tests/io/formats/dataset_io_test_util.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::StartsWith;
using namespace dataset_test;  // NOLINT: the fixture


TEST_F(DatasetIoTest, EveryPoseEncodingGivesThePose) {
  const Eigen::Vector3d w(0.3, -0.2, 0.5);
  const Rigid3d pose(
      Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized())),
      Eigen::Vector3d(0.1, -0.2, 0.3));
  const Eigen::Matrix4d m = pose.Matrix();
  const Eigen::Quaterniond& q = pose.rotation;
  using internal::FormatNumber;
  std::string matrix = "[";
  for (int r = 0; r < 4; ++r) {
    matrix += r > 0 ? ", [" : "[";
    for (int c = 0; c < 4; ++c) {
      matrix += (c > 0 ? ", " : "") + FormatNumber(m(r, c));
    }
    matrix += "]";
  }
  matrix += "]";
  const std::string t = "[0.1, -0.2, 0.3]";
  const std::string wxyz = "[" + FormatNumber(q.w()) + ", " +
                           FormatNumber(q.x()) + ", " + FormatNumber(q.y()) +
                           ", " + FormatNumber(q.z()) + "]";
  const std::string xyzw = "[" + FormatNumber(q.x()) + ", " +
                           FormatNumber(q.y()) + ", " + FormatNumber(q.z()) +
                           ", " + FormatNumber(q.w()) + "]";
  const std::string encodings[] = {
      "{matrix: " + matrix + "}",
      "{t: " + t + ", q_wxyz: " + wxyz + "}",
      "{t: " + t + ", q_xyzw: " + xyzw + "}",
      "{t: " + t + ", rotvec: [0.3, -0.2, 0.5]}",
      // Block style too.
      "\n      t: " + t + "\n      rotvec: [0.3, -0.2, 0.5]",
  };
  std::string text = kHeader;
  int index = 0;
  for (const std::string& encoding : encodings) {
    const std::string id = std::to_string(++index);
    text += "  - id: \"" + id + "\"\n    base_from_flange: " + encoding +
            "\n    camera_from_target: " + encoding + "\n";
  }
  ASSERT_TRUE(Read(text)) << error_;
  EXPECT_THAT(warnings_, IsEmpty());
  ASSERT_EQ(dataset_.samples.size(), 5u);
  for (const Sample& s : dataset_.samples) {
    SCOPED_TRACE(s.id);
    ExpectPoseNear(*s.base_from_flange, pose, kTol);
    ExpectPoseNear(*s.camera_from_target, pose, kTol);
  }
  // And back through the writer.
  std::string error;
  const std::string out = dir_.File("out.yaml");
  ASSERT_TRUE(WriteDataset(dataset_, out, &error)) << error;
  Dataset again;
  std::vector<std::string> warnings;
  ASSERT_TRUE(ReadDataset(out, &again, &warnings, &error)) << error;
  EXPECT_THAT(warnings, IsEmpty());
  ExpectDatasetNear(again, dataset_, kTol);
}

TEST_F(DatasetIoTest, MillimetresAndDegreesEqualMetresAndRadians) {
  const std::string si = R"(format: handeye-dataset/1
setup: eye_to_hand
units: {length: m, angle: rad}
camera: {width: 640, height: 480, model: pinhole, intrinsics: [500, 500, 320, 240]}
target: {type: charuco, cols: 5, rows: 4, square: 0.04, marker: 0.03}
robot:
  convention: standard_dh
  joints:
    - {a: 0.1, alpha: 1.5707963267948966, d: 0.2, theta: 0.5235987755982988}
    - {a: 0.3, alpha: 0, d: 0, theta: -0.7853981633974483}
  base_from_link0: {t: [0.01, 0.02, 0.03], rotvec: [0, 0, 0.17453292519943295]}
  last_from_flange: {matrix: [[1, 0, 0, 0.005], [0, 1, 0, 0], [0, 0, 1, 0.1], [0, 0, 0, 1]]}
samples:
  - id: "a"
    joints: [0.17453292519943295, -0.3490658503988659]
    camera_from_target: {t: [0.1, 0.2, 0.5], rotvec: [0.3490658503988659, 0, 0]}
  - id: "b"
    base_from_flange: {t: [0.4, -0.1, 0.25], q_xyzw: [0, 0, 0, 1]}
    camera_from_target: {matrix: [[1, 0, 0, 0.05], [0, 1, 0, -0.02], [0, 0, 1, 0.6], [0, 0, 0, 1]]}
ground_truth:
  flange_from_target: {t: [0, 0, 0.1], rotvec: [0, 0.5235987755982988, 0]}
  base_from_camera: {t: [1, 0, 1], q_wxyz: [1, 0, 0, 0]}
  robot:
    convention: standard_dh
    joints: [{a: 0.1, alpha: 0, d: 0.2, theta: 0}]
  pixel_noise: 0.25
)";
  const std::string mm = R"(format: handeye-dataset/1
setup: eye_to_hand
units: {length: mm, angle: deg}
camera: {width: 640, height: 480, model: pinhole, intrinsics: [500, 500, 320, 240]}
target: {type: charuco, cols: 5, rows: 4, square: 40, marker: 30}
robot:
  convention: standard_dh
  joints:
    - {a: 100, alpha: 90, d: 200, theta: 30}
    - {a: 300, alpha: 0, d: 0, theta: -45}
  base_from_link0: {t: [10, 20, 30], rotvec: [0, 0, 10]}
  last_from_flange: {matrix: [[1, 0, 0, 5], [0, 1, 0, 0], [0, 0, 1, 100], [0, 0, 0, 1]]}
samples:
  - id: "a"
    joints: [10, -20]
    camera_from_target: {t: [100, 200, 500], rotvec: [20, 0, 0]}
  - id: "b"
    base_from_flange: {t: [400, -100, 250], q_xyzw: [0, 0, 0, 1]}
    camera_from_target: {matrix: [[1, 0, 0, 50], [0, 1, 0, -20], [0, 0, 1, 600], [0, 0, 0, 1]]}
ground_truth:
  flange_from_target: {t: [0, 0, 100], rotvec: [0, 30, 0]}
  base_from_camera: {t: [1000, 0, 1000], q_wxyz: [1, 0, 0, 0]}
  robot:
    convention: standard_dh
    joints: [{a: 100, alpha: 0, d: 200, theta: 0}]
  pixel_noise: 0.25
)";
  ASSERT_TRUE(Read(si)) << error_;
  EXPECT_THAT(warnings_, IsEmpty());
  const Dataset in_si = dataset_;
  ASSERT_TRUE(Read(mm)) << error_;
  EXPECT_THAT(warnings_, IsEmpty());
  ExpectDatasetNear(dataset_, in_si, kTol);
  // Spot checks that the scaling happened (not just equal mistakes).
  EXPECT_NEAR(dataset_.target->square, 0.04, kTol);
  EXPECT_NEAR(dataset_.robot->joints[0].alpha, 90 * kDeg, kTol);
  EXPECT_NEAR((*dataset_.samples[0].joints)[1], -20 * kDeg, kTol);
  EXPECT_NEAR(
      dataset_.samples[1].camera_from_target->translation.z(), 0.6, kTol);
  EXPECT_NEAR(dataset_.ground_truth->world_side.translation.x(), 1.0, kTol);
}


TEST_F(DatasetIoTest, RotationMatrixTooFarFromARotation) {
  ExpectError(
      std::string(kHeader) + kGoodSample +
          PoseSample("003",
                     "{matrix: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 2, 0], "
                     "[0, 0, 0, 1]]}"),
      "matrix:",
      "sample \"003\": key 'base_from_flange.matrix': the rotation "
      "block is not a rotation matrix (|R^T R - I| = 3 > 1e-3)");
}

TEST_F(DatasetIoTest, RotationMatrixIsAReflection) {
  ExpectError(
      std::string(kHeader) + kGoodSample +
          PoseSample("003",
                     "{matrix: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 0], "
                     "[0, 0, 0, 1]]}"),
      "matrix:",
      "sample \"003\": key 'base_from_flange.matrix': the rotation "
      "block is a reflection (determinant -1): a left-handed frame or "
      "a flipped axis, not a rotation");
}

TEST_F(DatasetIoTest, RotationMatrixLastRow) {
  ExpectError(
      std::string(kHeader) + kGoodSample +
          PoseSample("003",
                     "{matrix: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], "
                     "[0, 0, 1, 1]]}"),
      "matrix:",
      "sample \"003\": key 'base_from_flange.matrix[3]': the last row "
      "of a rigid transform must be [0, 0, 0, 1]");
}

TEST_F(DatasetIoTest, SlightlyNonOrthonormalMatrixIsRepairedWithAWarning) {
  const std::string text =
      std::string(kHeader) + kGoodSample +
      PoseSample(
          "003",
          "{matrix: [[1, 0.0000001, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 0], "
          "[0, 0, 0, 1]]}");
  ASSERT_TRUE(Read(text)) << error_;
  ASSERT_EQ(warnings_.size(), 1u);
  EXPECT_THAT(warnings_[0],
              StartsWith(At("matrix:") +
                         "sample \"003\": key 'base_from_flange.matrix': "
                         "rotation re-orthonormalised (|R^T R - I| = "));
  EXPECT_THAT(warnings_[0], HasSubstr("give more digits"));
  const Rigid3d& pose = *dataset_.samples[1].base_from_flange;
  EXPECT_NEAR(pose.rotation.norm(), 1.0, 1e-15);
  EXPECT_NEAR(RotationAngle(pose.rotation), 5e-8, 1e-12);
  EXPECT_EQ(pose.translation.x(), 0.5);
  // Below 1e-9: no warning.
  ASSERT_TRUE(Read(Replace(text, "0.0000001", "1e-13"))) << error_;
  EXPECT_THAT(warnings_, IsEmpty());
}

TEST_F(DatasetIoTest, ZeroQuaternion) {
  ExpectError(std::string(kHeader) + kGoodSample +
                  PoseSample("003", "{t: [0, 0, 0], q_wxyz: [0, 0, 0, 0]}"),
              "q_wxyz: [0, 0, 0, 0]",
              "sample \"003\": key 'base_from_flange.q_wxyz': zero quaternion: "
              "no rotation (a unit quaternion has norm 1)");
}

TEST_F(DatasetIoTest, NonUnitQuaternionIsNormalisedWithAWarning) {
  ASSERT_TRUE(Read(std::string(kHeader) + kGoodSample +
                   PoseSample("003", "{t: [0, 0, 0], q_xyzw: [0, 0, 0, 2]}")))
      << error_;
  EXPECT_THAT(
      warnings_,
      ElementsAre(At("q_xyzw") +
                  "sample \"003\": key 'base_from_flange.q_xyzw': "
                  "quaternion of norm 2 normalised (check the component "
                  "order: [x, y, z, w])"));
  EXPECT_NEAR(dataset_.samples[1].base_from_flange->rotation.w(), 1.0, kTol);
}

TEST_F(DatasetIoTest, PoseWithBothEncodings) {
  ExpectError(
      std::string(kHeader) + kGoodSample +
          PoseSample("003",
                     "{matrix: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], "
                     "[0, 0, 0, 1]], t: [0, 0, 0], q_wxyz: [1, 0, 0, 0]}"),
      "matrix:",
      "sample \"003\": key 'base_from_flange': give either 'matrix' or "
      "'t' with a rotation, not both encodings");
}

TEST_F(DatasetIoTest, PoseWithNoEncoding) {
  ExpectError(
      std::string(kHeader) + kGoodSample + PoseSample("003", "{}"),
      "base_from_flange: {}",
      "sample \"003\": key 'base_from_flange': no pose encoding: "
      "expected {matrix: [[...], [...], [...], [0, 0, 0, 1]]} or {t: "
      "[x, y, z], q_wxyz: [w, x, y, z] | q_xyzw: [x, y, z, w] | rotvec: "
      "[rx, ry, rz]}");
}

TEST_F(DatasetIoTest, PoseWithTwoRotations) {
  ExpectError(
      std::string(kHeader) + kGoodSample +
          PoseSample("003",
                     "{t: [0, 0, 0], q_wxyz: [1, 0, 0, 0], rotvec: [0, 0, 0]}"),
      "rotvec: [0, 0, 0]",
      "sample \"003\": key 'base_from_flange': more than one rotation "
      "(q_wxyz, rotvec): give exactly one");
}

TEST_F(DatasetIoTest, PoseWithoutTranslationOrRotation) {
  ExpectError(std::string(kHeader) + kGoodSample +
                  PoseSample("003", "{rotvec: [0, 0, 1]}"),
              "rotvec: [0, 0, 1]",
              "sample \"003\": key 'base_from_flange': missing 't' (the "
              "translation) next to 'rotvec'");
  ExpectError(
      std::string(kHeader) + kGoodSample + PoseSample("003", "{t: [0, 0, 1]}"),
      "t: [0, 0, 1]}",
      "sample \"003\": key 'base_from_flange': missing the rotation "
      "next to 't': 'q_wxyz', 'q_xyzw' or 'rotvec'");
}

TEST_F(DatasetIoTest, PoseVectorOfWrongLength) {
  ExpectError(
      std::string(kHeader) + kGoodSample +
          PoseSample("003", "{t: [0, 0], q_wxyz: [1, 0, 0, 0]}"),
      "t: [0, 0]",
      "sample \"003\": key 'base_from_flange.t': expected 3 values, got 2");
}


TEST_F(DatasetIoTest, NonFiniteNumbers) {
  ExpectError(
      std::string(kHeader) + kGoodSample +
          PoseSample("003", "{t: [0.1, .nan, 0.3], q_wxyz: [1, 0, 0, 0]}"),
      ".nan",
      "sample \"003\": key 'base_from_flange.t[1]': not a finite number "
      "('.nan')");
  ExpectError(std::string(kHeader) +
                  "  - id: \"004\"\n    joints: [0, 0, -.inf, 0, 0, 0]\n"
                  "    corners: [[1, 2, 3]]\n",
              "-.inf",
              "sample \"004\": key 'joints[2]': not a finite number ('-.inf')");
  ExpectError(Replace(std::string(kHeader) + kGoodSample,
                      "[500, 500, 320, 240]",
                      "[nan, 500, 320, 240]"),
              "intrinsics:",
              "key 'camera.intrinsics[0]': not a finite number ('nan')");
  ExpectError(
      Replace(
          std::string(kHeader) + kGoodSample, "square: 0.025", "square: .inf"),
      "square:",
      "key 'target.square': not a finite number ('.inf')");
  ExpectError(Replace(std::string(kHeader) + kGoodSample, "100.5", "-Infinity"),
              "corners:",
              "sample \"001\": key 'corners[0][1]': not a finite number "
              "('-Infinity')");
  ExpectError(
      Replace(std::string(kHeader) + kGoodSample, "100.5", "info"),
      "corners:",
      "sample \"001\": key 'corners[0][1]': expected a number, got 'info'");
  ExpectError(
      Replace(std::string(kHeader) + kGoodSample, "100.5", "abc"),
      "corners:",
      "sample \"001\": key 'corners[0][1]': expected a number, got 'abc'");
}


}  // namespace
}  // namespace handeye
