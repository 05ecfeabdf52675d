#include "io/formats/dataset_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/rotation.h"
#include "io/formats/internal/yaml_writer.h"
#include "tests/io/io_test_util.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using testing::LineOf;
using ::testing::StartsWith;
using testing::TempDir;

constexpr double kTol = 1e-12;
constexpr double kDeg = M_PI / 180.0;

// Everything a sample may refer to; the samples follow.
constexpr char kHeader[] = R"(format: handeye-dataset/1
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

constexpr char kGoodSample[] = R"(  - id: "001"
    joints: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    corners: [[0, 100.5, 200.25], [53, 300, 400]]
)";

std::string Replace(std::string text,
                    const std::string& from,
                    const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void ExpectPoseNear(const Rigid3d& actual,
                    const Rigid3d& expected,
                    double tol) {
  EXPECT_LE(actual.rotation.angularDistance(expected.rotation), tol);
  EXPECT_LE((actual.translation - expected.translation).norm(), tol)
      << actual.translation.transpose() << " vs "
      << expected.translation.transpose();
}

void ExpectRobotNear(const RobotModel& a, const RobotModel& b, double tol) {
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

void ExpectCameraNear(const CameraModel& a, const CameraModel& b, double tol) {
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

void ExpectTargetNear(const TargetSpec& a, const TargetSpec& b, double tol) {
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

void ExpectDatasetNear(const Dataset& a, const Dataset& b, double tol) {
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

// ------------------------------------------------------------ valid input

TEST_F(DatasetIoTest, ReadsAValidDataset) {
  ASSERT_TRUE(Read(std::string(kHeader) + kGoodSample)) << error_;
  EXPECT_THAT(warnings_, IsEmpty());
  EXPECT_EQ(dataset_.setup, Setup::kEyeInHand);
  ASSERT_TRUE(dataset_.camera.has_value());
  EXPECT_EQ(dataset_.camera->model, CameraModelType::kOpenCv);
  EXPECT_EQ(dataset_.camera->distortion.size(), 5u);
  ASSERT_TRUE(dataset_.target.has_value());
  EXPECT_EQ(NumCorners(*dataset_.target), 54);
  ASSERT_TRUE(dataset_.robot.has_value());
  EXPECT_EQ(dataset_.robot->name, "paper");
  ASSERT_EQ(dataset_.samples.size(), 1u);
  const Sample& s = dataset_.samples[0];
  EXPECT_EQ(s.id, "001");
  ASSERT_TRUE(s.joints.has_value());
  EXPECT_EQ(s.joints->size(), 6u);
  ASSERT_EQ(s.corners.size(), 2u);
  EXPECT_EQ(s.corners[1].id, 53);
  EXPECT_EQ(s.corners[0].uv, Eigen::Vector2d(100.5, 200.25));
  Rigid3d base_from_flange;
  EXPECT_TRUE(SampleBaseFromFlange(dataset_, s, &base_from_flange));
}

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

Dataset RandomDataset(Setup setup) {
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
    if (i % 2 == 0) s.base_from_flange = testing::RandomRigid(1.0);
    if (i % 3 != 2) {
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

TEST_F(DatasetIoTest, WriteReadRoundTrip) {
  for (handeye::Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    SCOPED_TRACE(SetupName(setup));
    const Dataset original = RandomDataset(setup);
    for (const Sample& s : original.samples) {
      if (!s.image.empty()) dir_.Write(s.image, "");
    }
    const std::string path = dir_.File("dataset.yaml");
    std::string error;
    ASSERT_TRUE(WriteDataset(original, path, &error)) << error;
    const std::string text = testing::ReadFileText(path);
    EXPECT_THAT(text, StartsWith("format: handeye-dataset/1\n"));
    EXPECT_THAT(text, HasSubstr("units: {length: m, angle: rad}\n"));
    Dataset again;
    std::vector<std::string> warnings;
    ASSERT_TRUE(ReadDataset(path, &again, &warnings, &error)) << error;
    EXPECT_THAT(warnings, IsEmpty());
    ExpectDatasetNear(again, original, kTol);
    // Numbers are written to read back exactly.
    EXPECT_EQ(again.camera->cx, original.camera->cx);
    EXPECT_EQ(again.samples[3].corners[2].uv,
              original.samples[3].corners[2].uv);
    EXPECT_EQ((*again.samples[0].joints)[4], (*original.samples[0].joints)[4]);
    EXPECT_EQ(DatasetToYaml(again), text);
  }
}

TEST_F(DatasetIoTest, JsonIsAccepted) {
  const std::string json = R"({
  "format": "handeye-dataset/1",
  "setup": "eye_in_hand",
  "units": {"length": "mm", "angle": "deg"},
  "robot": {"model": "paper"},
  "samples": [
    {"id": "001", "joints": [0, 10, 20, 30, 40, 50],
     "camera_from_target": {"t": [0, 0, 500], "rotvec": [0, 0, 90]}},
    {"id": "002", "base_from_flange": {"t": [100, 0, 0], "q_wxyz": [1, 0, 0, 0]},
     "camera_from_target": {"t": [0, 0, 500], "q_xyzw": [0, 0, 0, 1]}}
  ]
})";
  ASSERT_TRUE(Read(json)) << error_;
  EXPECT_THAT(warnings_, IsEmpty());
  ASSERT_EQ(dataset_.samples.size(), 2u);
  EXPECT_NEAR((*dataset_.samples[0].joints)[5], 50 * kDeg, kTol);
  EXPECT_NEAR(RotationAngle(dataset_.samples[0].camera_from_target->rotation),
              M_PI / 2,
              kTol);
  EXPECT_NEAR(dataset_.samples[1].base_from_flange->translation.x(), 0.1, kTol);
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
              "key 'robot': unknown built-in robot 'ur5' (known: paper); or "
              "give {convention, joints}");
  ExpectError(
      head + "robot: {model: paper, convention: modified_dh}\n" + samples,
      "robot:",
      "key 'robot': give either 'model' (a built-in robot) or "
      "'convention' and 'joints', not both");
  ExpectError(head + "robot: {joints: [{a: 0}]}\n" + samples,
              "robot:",
              "key 'robot.convention': missing (modified_dh or standard_dh)");
}

TEST_F(DatasetIoTest, ImagePathsAreRelativeToTheDatasetFile) {
  dir_.Write("images/001.png", "not really a png");
  ASSERT_TRUE(Read(std::string(kHeader) +
                   "  - id: \"001\"\n    image: images/001.png\n"
                   "    joints: [0, 0, 0, 0, 0, 0]\n"))
      << error_;
  EXPECT_THAT(warnings_, IsEmpty());
  EXPECT_EQ(dataset_.samples[0].image, "images/001.png");
  EXPECT_EQ(ResolveDatasetPath(path_, "images/001.png"),
            dir_.File("images/001.png"));
  EXPECT_EQ(ResolveDatasetPath(path_, "/abs/x.png"), "/abs/x.png");
  EXPECT_EQ(ResolveDatasetPath("dataset.yaml", "a/b.png"), "a/b.png");
}

// ----------------------------------------------- refusals, one per message

TEST_F(DatasetIoTest, MissingFile) {
  const std::string path = dir_.File("nope.yaml");
  EXPECT_FALSE(ReadDataset(path, &dataset_, &warnings_, &error_));
  EXPECT_EQ(error_, path + ": cannot read: No such file or directory");
}

TEST_F(DatasetIoTest, DirectoryInsteadOfFile) {
  EXPECT_FALSE(ReadDataset(dir_.path(), &dataset_, &warnings_, &error_));
  EXPECT_EQ(error_, dir_.path() + ": cannot read: is a directory");
}

TEST_F(DatasetIoTest, EmptyFile) {
  EXPECT_FALSE(Read(""));
  EXPECT_EQ(error_, path_ + ": the file is empty");
}

TEST_F(DatasetIoTest, YamlSyntaxErrorNamesTheLine) {
  EXPECT_FALSE(
      Read("format: handeye-dataset/1\nsetup: eye_in_hand\n"
           "samples:\n  - id: \"001\"\n    joints: [1, 2\n"));
  EXPECT_THAT(error_, StartsWith(path_ + ":6: YAML syntax error: "));
  EXPECT_FALSE(
      Read("format: handeye-dataset/1\nsetup: eye_in_hand\n"
           "  samples: 3\n"));
  EXPECT_THAT(error_, StartsWith(path_ + ":3: YAML syntax error: "));
}

TEST_F(DatasetIoTest, TabIndentationIsNamed) {
  EXPECT_FALSE(
      Read("format: handeye-dataset/1\nsetup: eye_in_hand\nsamples:\n"
           "  - id: \"1\"\n\tjoints: [1]\n"));
  EXPECT_EQ(error_,
            path_ +
                ":5: YAML syntax error: end of map not found (line 5 "
                "is indented with a tab; YAML allows spaces only)");
}

TEST_F(DatasetIoTest, NotAMapping) {
  ExpectError("- a\n- b\n",
              "- a",
              "not a handeye dataset: expected a mapping with 'format: "
              "handeye-dataset/1' at the top level");
}

TEST_F(DatasetIoTest, FormatMissing) {
  ExpectError("setup: eye_in_hand\nsamples: []\n",
              "setup",
              "key 'format': missing (expected 'format: handeye-dataset/1')");
}

TEST_F(DatasetIoTest, FormatWrong) {
  ExpectError(Replace(std::string(kHeader) + kGoodSample,
                      "handeye-dataset/1",
                      "handeye-result/1"),
              "format:",
              "key 'format': expected 'handeye-dataset/1', got "
              "'handeye-result/1'");
}

TEST_F(DatasetIoTest, UnknownSetup) {
  ExpectError(
      Replace(std::string(kHeader) + kGoodSample, "eye_in_hand", "eye_on_hand"),
      "setup:",
      "key 'setup': unknown setup 'eye_on_hand' (eye_in_hand: camera "
      "on the flange, or eye_to_hand: camera fixed)");
}

TEST_F(DatasetIoTest, UnknownUnits) {
  ExpectError(Replace(std::string(kHeader) + kGoodSample,
                      "setup: eye_in_hand\n",
                      "setup: eye_in_hand\nunits: {length: cm}\n"),
              "units:",
              "key 'units.length': unknown length unit 'cm' (m or mm)");
  ExpectError(Replace(std::string(kHeader) + kGoodSample,
                      "setup: eye_in_hand\n",
                      "setup: eye_in_hand\nunits: {angle: grad}\n"),
              "units:",
              "key 'units.angle': unknown angle unit 'grad' (rad or deg)");
}

TEST_F(DatasetIoTest, NoSamples) {
  ExpectError("format: handeye-dataset/1\nsetup: eye_in_hand\n",
              "format",
              "key 'samples': missing (the list of views)");
  ExpectError("format: handeye-dataset/1\nsetup: eye_in_hand\nsamples: []\n",
              "samples",
              "key 'samples': expected a non-empty list of samples (- id: "
              "\"001\" ...)");
}

// A sample with only a robot pose and a (measured) target pose.
std::string PoseSample(const std::string& id, const std::string& pose) {
  return "  - id: \"" + id + "\"\n    base_from_flange: " + pose +
         "\n    camera_from_target: {t: [0, 0, 1], q_wxyz: [1, 0, 0, 0]}\n";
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
      "key 'camera.model': unknown camera model 'fisheye' (pinhole or opencv)");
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

TEST_F(DatasetIoTest, GroundTruthUsesTheSetupsNames) {
  const std::string base = std::string(kHeader) + kGoodSample;
  ASSERT_TRUE(
      Read(base +
           "ground_truth:\n"
           "  flange_from_camera: {t: [0, 0, 0.1], q_wxyz: [1, 0, 0, 0]}\n"
           "  base_from_target: {t: [1, 0, 0], q_wxyz: [1, 0, 0, 0]}\n"
           "  pixel_noise: 0.5\n"))
      << error_;
  ASSERT_TRUE(dataset_.ground_truth.has_value());
  EXPECT_EQ(dataset_.ground_truth->robot_side.translation.z(), 0.1);
  EXPECT_EQ(dataset_.ground_truth->world_side.translation.x(), 1.0);
  EXPECT_EQ(dataset_.ground_truth->pixel_noise, 0.5);
  ExpectError(
      Replace(base, "eye_in_hand", "eye_to_hand") +
          "ground_truth:\n"
          "  flange_from_camera: {t: [0, 0, 0.1], q_wxyz: [1, 0, 0, 0]}\n",
      "flange_from_camera:",
      "key 'ground_truth.flange_from_camera': is the eye_in_hand name "
      "of an unknown; for setup eye_to_hand give 'flange_from_target' "
      "and 'base_from_camera'");
  ExpectError(
      base +
          "ground_truth:\n"
          "  flange_from_camera: {t: [0, 0, 0.1], q_wxyz: [1, 0, 0, 0]}\n",
      "flange_from_camera:",
      "key 'ground_truth.base_from_target': missing");
}

TEST_F(DatasetIoTest, UnknownKeysAreWarnings) {
  std::string text =
      std::string(kHeader) + kGoodSample +
      "  - id: \"002\"\n    imgae: a.png\n"
      "    base_from_flange: {t: [0, 0, 0], q_wxyz: [1, 0, 0, 0], frame: "
      "tool0}\n"
      "    camera_from_target: {t: [0, 0, 1], q_wxyz: [1, 0, 0, 0]}\n"
      "comment: recorded on Monday\n";
  text = Replace(text, "  model: opencv\n", "  model: opencv\n  focal: 8\n");
  ASSERT_TRUE(Read(text)) << error_;
  EXPECT_THAT(
      warnings_,
      ElementsAre(At("comment:") + "unknown key 'comment' (ignored)",
                  At("focal:") + "unknown key 'camera.focal' (ignored)",
                  At("imgae:") +
                      "sample \"002\": unknown key 'imgae' (ignored; "
                      "did you mean 'image'?)",
                  At("frame: tool0") + "sample \"002\": unknown key "
                                       "'base_from_flange.frame' (ignored)"));
}

TEST_F(DatasetIoTest, DuplicateKey) {
  const std::string text = Replace(std::string(kHeader) + kGoodSample,
                                   "  height: 480\n",
                                   "  height: 480\n  width: 641\n");
  EXPECT_FALSE(Read(text));
  EXPECT_EQ(error_,
            At("width: 641") +
                "key 'camera.width': given twice (first at line " +
                std::to_string(LineOf(text, "width: 640")) + ")");
}

}  // namespace
}  // namespace handeye
