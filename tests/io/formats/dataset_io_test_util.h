// Fixture of the dataset reader/writer tests (tests/io/formats/dataset_*_test.cc):
// a dataset header and sample, comparisons, random datasets, and a test
// class that writes a text, reads it and checks the exact error line.
#ifndef HANDEYE_TESTS_IO_FORMATS_DATASET_IO_TEST_UTIL_H_
#define HANDEYE_TESTS_IO_FORMATS_DATASET_IO_TEST_UTIL_H_

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/rotation.h"
#include "io/formats/dataset_io.h"
#include "tests/io/io_test_util.h"
#include "tests/test_util.h"

namespace handeye {
namespace dataset_test {

using testing::LineOf;
using testing::TempDir;

inline constexpr double kTol = 1e-12;
inline constexpr double kDeg = M_PI / 180.0;

// Everything a sample may refer to; the samples follow.
inline constexpr char kHeader[] = R"(format: handeye-dataset/1
setup: eye_in_hand
camera:
  width: 640
  height: 480
  model: opencv
  intrinsics: [500, 500, 320, 240]
  distortion: [0.1, -0.05, 0.001, 0.002, 0.01]
target:
  type: chessboard
  cols: 9
  rows: 6
  square: 0.025
robot: paper
samples:
)";

inline constexpr char kGoodSample[] = R"(  - id: "001"
    joints: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    corners: [[0, 100.5, 200.25], [53, 300, 400]]
)";

inline std::string Replace(std::string text,
                    const std::string& from,
                    const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

inline void ExpectPoseNear(const Rigid3d& actual,
                    const Rigid3d& expected,
                    double tol) {
  EXPECT_LE(actual.rotation.angularDistance(expected.rotation), tol);
  EXPECT_LE((actual.translation - expected.translation).norm(), tol)
      << actual.translation.transpose() << " vs "
      << expected.translation.transpose();
}

inline void ExpectRobotNear(const RobotModel& a, const RobotModel& b, double tol) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.convention, b.convention);
  ASSERT_EQ(a.NumJoints(), b.NumJoints());
  for (int i = 0; i < a.NumJoints(); ++i) {
    EXPECT_NEAR(a.joints[i].a, b.joints[i].a, tol) << i;
    EXPECT_NEAR(a.joints[i].alpha, b.joints[i].alpha, tol) << i;
    EXPECT_NEAR(a.joints[i].d, b.joints[i].d, tol) << i;
    EXPECT_NEAR(a.joints[i].theta, b.joints[i].theta, tol) << i;
  }
  ExpectPoseNear(a.base_from_link0, b.base_from_link0, tol);
  ExpectPoseNear(a.last_from_flange, b.last_from_flange, tol);
}

inline void ExpectCameraNear(const CameraModel& a, const CameraModel& b, double tol) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.model, b.model);
  EXPECT_NEAR(a.fx, b.fx, tol);
  EXPECT_NEAR(a.fy, b.fy, tol);
  EXPECT_NEAR(a.cx, b.cx, tol);
  EXPECT_NEAR(a.cy, b.cy, tol);
  ASSERT_EQ(a.distortion.size(), b.distortion.size());
  for (size_t i = 0; i < a.distortion.size(); ++i) {
    EXPECT_NEAR(a.distortion[i], b.distortion[i], tol);
  }
}

inline void ExpectTargetNear(const TargetSpec& a, const TargetSpec& b, double tol) {
  EXPECT_EQ(a.type, b.type);
  EXPECT_EQ(a.cols, b.cols);
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_NEAR(a.square, b.square, tol);
  EXPECT_NEAR(a.marker, b.marker, tol);
  if (a.type == TargetType::kCharuco) {
    EXPECT_EQ(a.dictionary, b.dictionary);
  }
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_LE((a.points[i] - b.points[i]).norm(), tol);
  }
}

inline void ExpectDatasetNear(const Dataset& a, const Dataset& b, double tol) {
  EXPECT_EQ(a.setup, b.setup);
  ASSERT_EQ(a.camera.has_value(), b.camera.has_value());
  if (a.camera) ExpectCameraNear(*a.camera, *b.camera, tol);
  ASSERT_EQ(a.target.has_value(), b.target.has_value());
  if (a.target) ExpectTargetNear(*a.target, *b.target, tol);
  ASSERT_EQ(a.robot.has_value(), b.robot.has_value());
  if (a.robot) ExpectRobotNear(*a.robot, *b.robot, tol);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t i = 0; i < a.samples.size(); ++i) {
    const Sample& s = a.samples[i];
    const Sample& t = b.samples[i];
    SCOPED_TRACE("sample " + s.id);
    EXPECT_EQ(s.id, t.id);
    EXPECT_EQ(s.image, t.image);
    ASSERT_EQ(s.base_from_flange.has_value(), t.base_from_flange.has_value());
    if (s.base_from_flange) {
      ExpectPoseNear(*s.base_from_flange, *t.base_from_flange, tol);
    }
    ASSERT_EQ(s.joints.has_value(), t.joints.has_value());
    if (s.joints) {
      ASSERT_EQ(s.joints->size(), t.joints->size());
      for (size_t j = 0; j < s.joints->size(); ++j) {
        EXPECT_NEAR((*s.joints)[j], (*t.joints)[j], tol);
      }
    }
    ASSERT_EQ(s.corners.size(), t.corners.size());
    for (size_t j = 0; j < s.corners.size(); ++j) {
      EXPECT_EQ(s.corners[j].id, t.corners[j].id);
      EXPECT_LE((s.corners[j].uv - t.corners[j].uv).norm(), tol);
    }
    ASSERT_EQ(s.camera_from_target.has_value(),
              t.camera_from_target.has_value());
    if (s.camera_from_target) {
      ExpectPoseNear(*s.camera_from_target, *t.camera_from_target, tol);
    }
  }
  ASSERT_EQ(a.ground_truth.has_value(), b.ground_truth.has_value());
  if (a.ground_truth) {
    const GroundTruth& g = *a.ground_truth;
    const GroundTruth& h = *b.ground_truth;
    ExpectPoseNear(g.robot_side, h.robot_side, tol);
    ExpectPoseNear(g.world_side, h.world_side, tol);
    ASSERT_EQ(g.robot.has_value(), h.robot.has_value());
    if (g.robot) ExpectRobotNear(*g.robot, *h.robot, tol);
    ASSERT_EQ(g.camera.has_value(), h.camera.has_value());
    if (g.camera) ExpectCameraNear(*g.camera, *h.camera, tol);
    ASSERT_EQ(g.pixel_noise.has_value(), h.pixel_noise.has_value());
    if (g.pixel_noise) {
      EXPECT_NEAR(*g.pixel_noise, *h.pixel_noise, tol);
    }
  }
}

class DatasetIoTest : public ::testing::Test {
 protected:
  // Writes `text` to <tmp>/dataset.yaml and reads it.
  bool Read(const std::string& text) {
    text_ = text;
    path_ = dir_.Write("dataset.yaml", text);
    warnings_.clear();
    error_.clear();
    return ReadDataset(path_, &dataset_, &warnings_, &error_);
  }
  // "<path>:<line of needle>: ".
  std::string At(const std::string& needle) const {
    const int line = LineOf(text_, needle);
    EXPECT_GT(line, 0) << needle;
    return path_ + ":" + std::to_string(line) + ": ";
  }
  // Reads `text`, expects failure with exactly At(needle) + message.
  void ExpectError(const std::string& text,
                   const std::string& needle,
                   const std::string& message) {
    EXPECT_FALSE(Read(text));
    EXPECT_EQ(error_, At(needle) + message);
  }

  TempDir dir_;
  std::string text_;
  std::string path_;
  std::string error_;
  std::vector<std::string> warnings_;
  Dataset dataset_;
};

// A sample with only a robot pose and a (measured) target pose.
inline std::string PoseSample(const std::string& id, const std::string& pose) {
  return "  - id: \"" + id + "\"\n    base_from_flange: " + pose +
         "\n    camera_from_target: {t: [0, 0, 1], q_wxyz: [1, 0, 0, 0]}\n";
}

inline Dataset RandomDataset(Setup setup) {
  Dataset d;
  d.setup = setup;
  CameraModel camera;
  camera.width = 1920;
  camera.height = 1200;
  camera.model = CameraModelType::kOpenCv;
  camera.fx = 1400.123456789;
  camera.fy = 1401.987654321;
  camera.cx = 959.5 + testing::Uniform(-5, 5);
  camera.cy = 599.5 + testing::Uniform(-5, 5);
  camera.distortion = {-0.1, 0.05, 1e-4, -2e-4, 0.01, 0.001, -0.002, 3e-5};
  d.camera = camera;
  TargetSpec target;
  target.type = TargetType::kCharuco;
  target.cols = 8;
  target.rows = 6;
  target.square = 0.03;
  target.marker = 0.022;
  target.dictionary = "DICT_5X5_100";
  d.target = target;
  RobotModel robot = PaperRobot();
  robot.name = "paper, recalibrated";
  robot.convention = DhConvention::kModified;
  for (DhJoint& joint : robot.joints)
    joint.theta = testing::Uniform(-0.01, 0.01);
  robot.base_from_link0 = testing::RandomRigid(0.5);
  robot.last_from_flange = testing::RandomRigid(0.1);
  d.robot = robot;
  for (int i = 0; i < 6; ++i) {
    Sample s;
    s.id = (i < 9 ? "00" : "0") + std::to_string(i + 1);
    // A pose or joints, never both (a dataset with both is refused).
    if (i % 2 == 0) s.base_from_flange = testing::RandomRigid(1.0);
    if (i % 3 != 2 && !s.base_from_flange) {
      s.joints = std::vector<double>(6);
      for (double& q : *s.joints) q = testing::Uniform(-3, 3);
    } else if (!s.base_from_flange) {
      s.base_from_flange = testing::RandomRigid(1.0);
    }
    if (i % 2 == 1) s.image = "images/" + s.id + ".png";
    for (int c = 0; c < 35; c += 3) {
      s.corners.push_back({c,
                           Eigen::Vector2d(testing::Uniform(0, 1919),
                                           testing::Uniform(0, 1199))});
    }
    if (i == 4) s.camera_from_target = testing::RandomRigid(0.5);
    d.samples.push_back(s);
  }
  GroundTruth truth;
  truth.robot_side = testing::RandomRigid(0.1);
  truth.world_side = testing::RandomRigid(1.0);
  truth.robot = robot;
  truth.robot->convention = DhConvention::kStandard;
  truth.camera = camera;
  truth.camera->distortion.resize(4);
  truth.pixel_noise = 0.3;
  d.ground_truth = truth;
  return d;
}

}  // namespace dataset_test
}  // namespace handeye

#endif  // HANDEYE_TESTS_IO_FORMATS_DATASET_IO_TEST_UTIL_H_
