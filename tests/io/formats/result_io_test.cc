#include "io/formats/result_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "io/formats/sha256.h"
#include "tests/io/io_test_util.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using testing::LineOf;
using ::testing::StartsWith;
using testing::TempDir;

constexpr double kTol = 1e-12;

void ExpectPoseNear(const Rigid3d& a, const Rigid3d& b, double tol) {
  EXPECT_LE(a.rotation.angularDistance(b.rotation), tol);
  EXPECT_LE((a.translation - b.translation).norm(), tol);
}

void ExpectDiagnosticsEq(const ClosedFormDiagnostics& a,
                         const ClosedFormDiagnostics& b) {
  EXPECT_EQ(a.singular_values, b.singular_values);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.num_poses, b.num_poses);
  EXPECT_EQ(a.gap, b.gap);
  EXPECT_EQ(a.rho, b.rho);
  EXPECT_EQ(a.phi_rms_deg, b.phi_rms_deg);
  EXPECT_EQ(a.predicted_rotation_error_deg, b.predicted_rotation_error_deg);
  EXPECT_EQ(a.mean_rotation_residual_deg, b.mean_rotation_residual_deg);
  EXPECT_EQ(a.mean_translation_residual_m, b.mean_translation_residual_m);
  EXPECT_EQ(a.undetermined_axis, b.undetermined_axis);
}

void ExpectSolutionEq(const ClosedFormSolution& a,
                      const ClosedFormSolution& b) {
  EXPECT_EQ(a.method, b.method);
  ExpectPoseNear(a.robot_side, b.robot_side, kTol);
  ExpectPoseNear(a.world_side, b.world_side, kTol);
  ExpectDiagnosticsEq(a.diagnostics, b.diagnostics);
}

ClosedFormSolution RandomSolution(const std::string& method) {
  ClosedFormSolution s;
  s.method = method;
  s.robot_side = testing::RandomRigid(0.1);
  s.world_side = testing::RandomRigid(1.0);
  s.diagnostics.singular_values = Eigen::Vector4d(19.99, 19.5, 0.01, 0.001);
  s.diagnostics.status = "weak";
  s.diagnostics.message = "rotation about \"z\" is weakly observed;\nadd tilt";
  s.diagnostics.num_poses = 20;
  s.diagnostics.gap = 0.0245;
  s.diagnostics.rho = 49.0 + testing::Uniform(0, 1);
  s.diagnostics.phi_rms_deg = 0.051;
  s.diagnostics.predicted_rotation_error_deg = 0.0123;
  s.diagnostics.mean_rotation_residual_deg = 0.04;
  s.diagnostics.mean_translation_residual_m = 0.0007;
  s.diagnostics.undetermined_axis = Eigen::Vector3d(0, 0, 0);
  return s;
}

CalibrationResult FullResult(Setup setup) {
  CalibrationResult r;
  r.setup = setup;
  r.dataset_path = "/data/cell 3/dataset.yaml";
  r.dataset_sha256 = Sha256Hex("dataset bytes");
  r.closed_form = RandomSolution("dq_two_step");
  r.alternatives = {RandomSolution("li"), RandomSolution("shah")};
  RefinedSolution refined;
  refined.robot_side = testing::RandomRigid(0.1);
  refined.world_side = testing::RandomRigid(1.0);
  refined.robot = PaperRobot();
  refined.robot->joints[1].theta = 1e-4;
  CameraModel camera;
  camera.width = 1920;
  camera.height = 1200;
  camera.model = CameraModelType::kOpenCv;
  camera.fx = 1400.5;
  camera.fy = 1399.25;
  camera.cx = 960.1;
  camera.cy = 600.2;
  camera.distortion = {-0.1, 0.01, 0.0, 0.0, 0.001};
  refined.camera = camera;
  r.refined = refined;
  Uncertainty u;
  u.sigma_px = 0.31;
  const std::string robot_side = RobotSideName(setup);
  u.parameters = {{robot_side + ".rx", 0.5, 0.01, "deg", 0.0125},
                  {robot_side + ".tx", 12.5, 0.2, "mm", std::nullopt}};
  const int n = 13;
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n);
  u.covariance = a * a.transpose() * 1e-6;
  for (const char* frame : {RobotSideName(setup), WorldSideName(setup)}) {
    for (const char* c : {"rx", "ry", "rz", "tx", "ty", "tz"}) {
      u.covariance_labels.push_back(std::string(frame) + "." + c);
    }
  }
  u.covariance_labels.push_back("robot.joint2.theta");
  u.fixed = {{"robot.joint1.theta", "not separable from base_from_link0 rz"}};
  r.uncertainty = u;
  r.residuals.rms_px = 0.33;
  r.residuals.median_px = 0.29;
  r.residuals.p95_px = 0.71;
  r.residuals.samples = {{"001", 0.3, 54, "used", ""},
                         {"002", 4.5, 54, "rejected", "rms 4.5 px > 3 sigma"},
                         {"003", 0.0, 0, "no_detection", "board not found"},
                         {"p04", 0.0, 0, "used", "", true, 0.12, 1.9},
                         {"p05", 0.0, 0, "rejected", "outlier pose: 22 deg",
                          true, 22.1, 307.0}};
  NoiseModelInfo noise;
  noise.model = "pose";
  noise.chosen_by =
      "robot noise detected: -2 log(L_none / L_pose) = 41 > 9.55";
  noise.components = {{"pixel", 0.31, 0.01, "px", true},
                      {"robot.rotation", 0.21, 0.03, "deg", true},
                      {"robot.translation", 2.4, 0.0, "mm", false}};
  r.noise = noise;
  r.solver = SolverInfo{17, "CONVERGENCE", 0.125};
  r.exports = StandardExports(setup, r.RobotSide(), r.WorldSide());
  return r;
}

void ExpectResultEq(const CalibrationResult& a, const CalibrationResult& b) {
  EXPECT_EQ(a.setup, b.setup);
  EXPECT_EQ(a.dataset_path, b.dataset_path);
  EXPECT_EQ(a.dataset_sha256, b.dataset_sha256);
  ExpectSolutionEq(a.closed_form, b.closed_form);
  ASSERT_EQ(a.alternatives.size(), b.alternatives.size());
  for (size_t i = 0; i < a.alternatives.size(); ++i) {
    ExpectSolutionEq(a.alternatives[i], b.alternatives[i]);
  }
  ASSERT_EQ(a.refined.has_value(), b.refined.has_value());
  if (a.refined) {
    ExpectPoseNear(a.refined->robot_side, b.refined->robot_side, kTol);
    ExpectPoseNear(a.refined->world_side, b.refined->world_side, kTol);
    ASSERT_EQ(a.refined->robot.has_value(), b.refined->robot.has_value());
    if (a.refined->robot) {
      ASSERT_EQ(a.refined->robot->NumJoints(), b.refined->robot->NumJoints());
      for (int i = 0; i < a.refined->robot->NumJoints(); ++i) {
        EXPECT_EQ(a.refined->robot->joints[i].theta,
                  b.refined->robot->joints[i].theta);
        EXPECT_EQ(a.refined->robot->joints[i].a, b.refined->robot->joints[i].a);
      }
    }
    ASSERT_EQ(a.refined->camera.has_value(), b.refined->camera.has_value());
    if (a.refined->camera) {
      EXPECT_EQ(a.refined->camera->fx, b.refined->camera->fx);
      EXPECT_EQ(a.refined->camera->distortion, b.refined->camera->distortion);
    }
  }
  ASSERT_EQ(a.uncertainty.has_value(), b.uncertainty.has_value());
  if (a.uncertainty) {
    const Uncertainty& u = *a.uncertainty;
    const Uncertainty& v = *b.uncertainty;
    EXPECT_EQ(u.sigma_px, v.sigma_px);
    ASSERT_EQ(u.parameters.size(), v.parameters.size());
    for (size_t i = 0; i < u.parameters.size(); ++i) {
      EXPECT_EQ(u.parameters[i].name, v.parameters[i].name);
      EXPECT_EQ(u.parameters[i].value, v.parameters[i].value);
      EXPECT_EQ(u.parameters[i].stddev, v.parameters[i].stddev);
      EXPECT_EQ(u.parameters[i].unit, v.parameters[i].unit);
      EXPECT_EQ(u.parameters[i].jackknife_std, v.parameters[i].jackknife_std);
    }
    EXPECT_EQ(u.covariance_labels, v.covariance_labels);
    EXPECT_EQ(u.covariance, v.covariance);
    ASSERT_EQ(u.fixed.size(), v.fixed.size());
    for (size_t i = 0; i < u.fixed.size(); ++i) {
      EXPECT_EQ(u.fixed[i].name, v.fixed[i].name);
      EXPECT_EQ(u.fixed[i].reason, v.fixed[i].reason);
    }
  }
  EXPECT_EQ(a.residuals.rms_px, b.residuals.rms_px);
  EXPECT_EQ(a.residuals.median_px, b.residuals.median_px);
  EXPECT_EQ(a.residuals.p95_px, b.residuals.p95_px);
  ASSERT_EQ(a.residuals.samples.size(), b.residuals.samples.size());
  for (size_t i = 0; i < a.residuals.samples.size(); ++i) {
    EXPECT_EQ(a.residuals.samples[i].id, b.residuals.samples[i].id);
    EXPECT_EQ(a.residuals.samples[i].rms_px, b.residuals.samples[i].rms_px);
    EXPECT_EQ(a.residuals.samples[i].corners, b.residuals.samples[i].corners);
    EXPECT_EQ(a.residuals.samples[i].status, b.residuals.samples[i].status);
    EXPECT_EQ(a.residuals.samples[i].reason, b.residuals.samples[i].reason);
    EXPECT_EQ(a.residuals.samples[i].pose, b.residuals.samples[i].pose);
    EXPECT_EQ(a.residuals.samples[i].rot_deg, b.residuals.samples[i].rot_deg);
    EXPECT_EQ(a.residuals.samples[i].trans_mm,
              b.residuals.samples[i].trans_mm);
  }
  ASSERT_EQ(a.solver.has_value(), b.solver.has_value());
  if (a.solver) {
    EXPECT_EQ(a.solver->iterations, b.solver->iterations);
    EXPECT_EQ(a.solver->termination, b.solver->termination);
    EXPECT_EQ(a.solver->seconds, b.solver->seconds);
  }
  ASSERT_EQ(a.noise.has_value(), b.noise.has_value());
  if (a.noise) {
    EXPECT_EQ(a.noise->model, b.noise->model);
    EXPECT_EQ(a.noise->chosen_by, b.noise->chosen_by);
    ASSERT_EQ(a.noise->components.size(), b.noise->components.size());
    for (size_t i = 0; i < a.noise->components.size(); ++i) {
      const ResultNoiseComponent& c = a.noise->components[i];
      const ResultNoiseComponent& d = b.noise->components[i];
      EXPECT_EQ(c.name, d.name);
      EXPECT_EQ(c.sigma, d.sigma);
      EXPECT_EQ(c.stddev, d.stddev);
      EXPECT_EQ(c.unit, d.unit);
      EXPECT_EQ(c.estimated, d.estimated);
    }
  }
  EXPECT_EQ(a.exports, b.exports);
}

TEST(ResultIo, RoundTrip) {
  TempDir dir;
  for (handeye::Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    SCOPED_TRACE(SetupName(setup));
    const CalibrationResult original = FullResult(setup);
    const std::string path = dir.File("result.yaml");
    std::string error;
    ASSERT_TRUE(WriteResult(original, path, &error)) << error;
    CalibrationResult again;
    std::vector<std::string> warnings;
    ASSERT_TRUE(ReadResult(path, &again, &warnings, &error)) << error;
    EXPECT_THAT(warnings, IsEmpty());
    ExpectResultEq(again, original);
    EXPECT_EQ(ResultToYaml(again), testing::ReadFileText(path));
  }
}

// The contract's spelling (formats.md, "result.yaml additions"): the noise
// section, pose-sample rows in deg / mm without rms_px, jackknife_std only
// where leave-one-out gave one.
TEST(ResultIo, NoiseSectionPoseRowsAndJackknifeAsTheContractSpellsThem) {
  const std::string text = ResultToYaml(FullResult(Setup::kEyeInHand));
  EXPECT_THAT(text, HasSubstr("\nnoise:\n  model: \"pose\"\n"));
  EXPECT_THAT(text, HasSubstr("{name: \"robot.rotation\", sigma: 0.21, std: "
                              "0.03, unit: \"deg\", estimated: true}"));
  EXPECT_THAT(text, HasSubstr("estimated: false}"));
  EXPECT_THAT(text, HasSubstr("{id: \"p04\", rot_deg: 0.12, trans_mm: 1.9, "
                              "status: \"used\", reason: \"\"}"));
  EXPECT_THAT(text, HasSubstr("{id: \"001\", rms_px: 0.3, corners: 54, "));
  EXPECT_THAT(text, HasSubstr("std: 0.01, jackknife_std: 0.0125, unit: "));
  EXPECT_THAT(text, HasSubstr("std: 0.2, unit: \"mm\"}"));
}

// A noise model the contract does not name is an error naming the key.
TEST(ResultIo, UnknownNoiseModelIsAnError) {
  std::string text = ResultToYaml(FullResult(Setup::kEyeInHand));
  const std::string from = "model: \"pose\"";
  text.replace(text.find(from), from.size(), "model: \"robot\"");
  CalibrationResult result;
  std::string error;
  EXPECT_FALSE(ParseResult(text, "r.yaml", &result, nullptr, &error));
  EXPECT_THAT(error, HasSubstr("noise.model"));
  EXPECT_THAT(error, HasSubstr("unknown model 'robot'"));
}

TEST(ResultIo, MinimalResultRoundTrip) {
  CalibrationResult original;
  original.closed_form.method = "shah";
  original.closed_form.robot_side = testing::RandomRigid(0.1);
  original.closed_form.diagnostics.status = "ok";
  CalibrationResult again;
  std::string error;
  ASSERT_TRUE(
      ParseResult(ResultToYaml(original), "r.yaml", &again, nullptr, &error))
      << error;
  ExpectResultEq(again, original);
  EXPECT_FALSE(again.refined.has_value());
  EXPECT_FALSE(again.uncertainty.has_value());
  EXPECT_FALSE(again.solver.has_value());
}

TEST(ResultIo, HeaderStatesTheConventionsAndPosesCarryEveryEncoding) {
  const CalibrationResult result = FullResult(Setup::kEyeInHand);
  const std::string text = ResultToYaml(result);
  EXPECT_THAT(text, StartsWith("# handeye-result/1"));
  EXPECT_THAT(text,
              HasSubstr("#   R <- R * Exp([rx ry rz])   (rotation vector "
                        "applied on the right, radians)\n"));
  EXPECT_THAT(text, HasSubstr("#   t <- t + [tx ty tz]        (metres)\n"));
  EXPECT_LT(text.find("# "), text.find("format: handeye-result/1"));
  const size_t at = text.find("closed_form:\n");
  ASSERT_NE(at, std::string::npos);
  const std::string block = text.substr(at, text.find("diagnostics:", at) - at);
  for (const char* key : {"  flange_from_camera:\n",
                          "  base_from_target:\n",
                          "    matrix: [[",
                          "    t: [",
                          "    q_wxyz: [",
                          "    rotvec: ["}) {
    EXPECT_THAT(block, HasSubstr(key));
  }
  // The eye_to_hand file uses its frame names.
  const std::string to_hand = ResultToYaml(FullResult(Setup::kEyeToHand));
  EXPECT_THAT(to_hand, HasSubstr("  flange_from_target:\n"));
  EXPECT_THAT(to_hand, HasSubstr("  base_from_camera:\n"));
  EXPECT_THAT(to_hand, ::testing::Not(HasSubstr("flange_from_camera")));
}

TEST(ResultIo, StandardExports) {
  const Rigid3d x(
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())),
      Eigen::Vector3d(0.1, 0.2, 0.3));
  const auto exports = StandardExports(Setup::kEyeInHand, x, Rigid3d());
  ASSERT_EQ(exports.count("ros_static_transform_publisher.flange_from_camera"),
            1u);
  EXPECT_THAT(exports.at("ros_static_transform_publisher.flange_from_camera"),
              StartsWith("0.1 0.2 0.3 0 0 0.7071067811865"));
  EXPECT_THAT(exports.at("ros_static_transform_publisher.flange_from_camera"),
              ::testing::EndsWith(" flange camera"));
  EXPECT_EQ(exports.at("ros_static_transform_publisher.base_from_target"),
            "0 0 0 0 0 0 1 base target");
  EXPECT_EQ(exports.at("urdf_origin.base_from_target"),
            "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>");
  EXPECT_THAT(exports.at("urdf_origin.flange_from_camera"),
              StartsWith("<origin xyz=\"0.1 0.2 0.3\" rpy=\"0 "));
  EXPECT_THAT(exports.at("urdf_origin.flange_from_camera"),
              HasSubstr(" 1.57079632679489"));
}

class ResultErrorTest : public ::testing::Test {
 protected:
  void SetUp() override { text_ = ResultToYaml(FullResult(Setup::kEyeInHand)); }
  std::string Replace(const std::string& from, const std::string& to) const {
    std::string text = text_;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  }
  // Parses `text`; expects failure with "r.yaml:<line of needle>: " + what.
  void ExpectError(const std::string& text,
                   const std::string& needle,
                   const std::string& what) {
    CalibrationResult result;
    std::string error;
    EXPECT_FALSE(ParseResult(text, "r.yaml", &result, nullptr, &error));
    EXPECT_EQ(error,
              "r.yaml:" + std::to_string(LineOf(text, needle)) + ": " + what);
  }
  std::string text_;
};

TEST_F(ResultErrorTest, FormatMustBeAResult) {
  ExpectError(
      Replace("format: handeye-result/1", "format: handeye-dataset/1"),
      "format:",
      "key 'format': expected 'handeye-result/1', got 'handeye-dataset/1'");
}

TEST_F(ResultErrorTest, EncodingsThatDisagree) {
  // Change the translation of the first pose's `t` only.
  const size_t at = text_.find("    t: [");
  const size_t end = text_.find('\n', at);
  std::string text = text_;
  text.replace(at, end - at, "    t: [9, 9, 9]");
  CalibrationResult result;
  std::string error;
  EXPECT_FALSE(ParseResult(text, "r.yaml", &result, nullptr, &error));
  EXPECT_THAT(
      error,
      StartsWith("r.yaml:" + std::to_string(LineOf(text, "    matrix: [[")) +
                 ": key 'closed_form.flange_from_camera': its "
                 "encodings disagree: 'q_wxyz' and 'matrix' differ by "));
}

TEST_F(ResultErrorTest, NonFiniteStdIsKeptButNotInAPose) {
  const std::string text = Replace("std: 0.01,", "std: .nan,");
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(ParseResult(text, "r.yaml", &result, nullptr, &error)) << error;
  EXPECT_TRUE(std::isnan(result.uncertainty->parameters[0].stddev));
  const size_t at = text_.find("    t: [");
  std::string bad = text_;
  bad.replace(at, text_.find('\n', at) - at, "    t: [.inf, 0, 0]");
  ExpectError(
      bad,
      "    t: [.inf",
      "key 'closed_form.flange_from_camera.t': not a finite translation");
}

TEST_F(ResultErrorTest, CovarianceSizeMustMatchLabels) {
  const std::string text =
      Replace("\"robot.joint2.theta\"]", "\"robot.joint2.theta\", \"extra\"]");
  CalibrationResult result;
  std::string error;
  EXPECT_FALSE(ParseResult(text, "r.yaml", &result, nullptr, &error));
  // A block sequence starts at its first item, the line after `matrix:`.
  EXPECT_EQ(
      error,
      "r.yaml:" + std::to_string(LineOf(text, "    matrix:\n      - [") + 1) +
          ": key 'uncertainty.covariance.matrix': expected 14 rows "
          "(one per label), got 13");
}

TEST_F(ResultErrorTest, MissingRequiredKey) {
  std::string text = text_;
  text = text.substr(0, text.find("residuals:\n"));
  ExpectError(text, "format:", "key 'residuals': missing");
}

TEST_F(ResultErrorTest, UnknownKeyIsAWarning) {
  const std::string text = Replace("solver: {", "operator: \"me\"\nsolver: {");
  CalibrationResult result;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(ParseResult(text, "r.yaml", &result, &warnings, &error)) << error;
  EXPECT_THAT(warnings,
              ::testing::ElementsAre(
                  "r.yaml:" + std::to_string(LineOf(text, "operator:")) +
                  ": unknown key 'operator' (ignored)"));
}

}  // namespace
}  // namespace handeye
