// The `report:` section of result.yaml: every field of ReportData round-
// trips exactly, unknown keys inside it are warnings, malformed values are
// refused naming the key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "io/formats/report_data.h"
#include "io/formats/result_io.h"
#include "tests/io/io_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

CalibrationResult MinimalResult(Setup setup) {
  CalibrationResult r;
  r.setup = setup;
  r.dataset_path = "data/cell.yaml";
  r.closed_form.method = "dq_two_step";
  r.closed_form.robot_side.translation = Eigen::Vector3d(0.05, -0.03, 0.1);
  r.closed_form.world_side.translation = Eigen::Vector3d(0.6, 0.1, -0.2);
  r.residuals.rms_px = 0.31;
  return r;
}

ReportData FullReport() {
  ReportData d;
  d.dataset_description = "data/cell.yaml (3 views)";
  d.target_description = "chessboard 9x6, 25 mm";
  d.views_total = 3;
  d.camera.source = "calibrated";
  d.camera.camera.width = 640;
  d.camera.camera.height = 480;
  d.camera.camera.model = CameraModelType::kOpenCv;
  d.camera.camera.fx = 600.25;
  d.camera.camera.fy = 601.5;
  d.camera.camera.cx = 319.5;
  d.camera.camera.cy = 239.75;
  d.camera.camera.distortion = {-0.12, 0.05, 4e-4, -3e-4, 0.0};
  d.camera.calibration_rms_px = 0.173;
  d.camera.distortion_check = "with a lens distortion refined: 0.05 deg";
  d.camera.distortion_suspect = true;
  d.camera.intrinsics = {{"fx", 600.25, 0.81}, {"k1", -0.12, 0.0031}};

  MethodComparison closed;
  closed.method = "dq_two_step";
  closed.status = "weak";
  closed.ok = true;
  closed.message = "poorly excited: \"add rotations\"";
  closed.rms_px = 0.5123;
  closed.loo_rms_px = 0.61;
  closed.has_truth_error = true;
  closed.robot_side_rotation_error_deg = 0.0123;
  closed.robot_side_translation_error_mm = 0.456;
  closed.world_side_rotation_error_deg = 0.0456;
  closed.world_side_translation_error_mm = 1.25;
  MethodComparison failed;
  failed.method = "li";
  failed.status = "degenerate";
  failed.ok = false;
  failed.message = "parallel axes";
  MethodComparison refined = closed;
  refined.method = "refined";
  refined.status = "ok";
  refined.message = "";
  refined.rms_px = 0.2987;
  d.methods = {closed, failed, refined};

  d.corners = {{"001", 0, 100.25, 200.5, 0.1234, -0.0567, true},
               {"001", 53, 400.0, 300.125, -2.5, 3.0, false},
               {"002", 7, 10.5, 20.25, 0.0, 0.25, true}};

  d.motion.rotations = {{"001", "002", Eigen::Vector3d(0.6, 0.0, 0.8), 23.5},
                        {"002", "003", Eigen::Vector3d(0.0, -1.0, 0.0), 4.25}};
  d.motion.gap = 0.031;
  d.motion.rho = 176.5;
  d.motion.weakest_axis_camera = Eigen::Vector3d(0.0, 0.6, 0.8);
  d.motion.weakest_axis_share = 0.0123;
  d.motion.advice = "add rotations about the camera's x axis";

  d.leave_one_out = {{"001", 0.55, 0.33}, {"002", 0.75, -1.0}};
  d.corrections = {{"001", 0.021, 0.35}, {"003", 0.5, 2.25}};
  d.has_target_origin = true;
  d.target_origin_semi_axes_mm = Eigen::Vector3d(1.5, 0.75, 0.25);
  d.target_origin_axes << 0.0, 1.0, 0.0,  //
      -1.0, 0.0, 0.0,                     //
      0.0, 0.0, 1.0;

  d.qa.pass = false;
  d.qa.summary = "FAIL: 1 of 3 checks pass";
  d.qa.checks = {
      {"reprojection RMS", 0.2987, 1.0, "px", true, ""},
      {"largest rotation std", 0.25, 0.1, "deg", false, ""},
      {"largest translation std", std::numeric_limits<double>::quiet_NaN(),
       1.0, "mm", false, "no covariance: refinement off"}};
  return d;
}

void ExpectReportEq(const ReportData& a, const ReportData& b) {
  EXPECT_EQ(a.dataset_description, b.dataset_description);
  EXPECT_EQ(a.target_description, b.target_description);
  EXPECT_EQ(a.views_total, b.views_total);
  EXPECT_EQ(a.camera.source, b.camera.source);
  EXPECT_EQ(a.camera.camera.width, b.camera.camera.width);
  EXPECT_EQ(a.camera.camera.height, b.camera.camera.height);
  EXPECT_EQ(a.camera.camera.model, b.camera.camera.model);
  EXPECT_EQ(a.camera.camera.fx, b.camera.camera.fx);
  EXPECT_EQ(a.camera.camera.fy, b.camera.camera.fy);
  EXPECT_EQ(a.camera.camera.cx, b.camera.camera.cx);
  EXPECT_EQ(a.camera.camera.cy, b.camera.camera.cy);
  EXPECT_EQ(a.camera.camera.distortion, b.camera.camera.distortion);
  EXPECT_EQ(a.camera.calibration_rms_px, b.camera.calibration_rms_px);
  EXPECT_EQ(a.camera.distortion_check, b.camera.distortion_check);
  EXPECT_EQ(a.camera.distortion_suspect, b.camera.distortion_suspect);
  ASSERT_EQ(a.camera.intrinsics.size(), b.camera.intrinsics.size());
  for (size_t i = 0; i < a.camera.intrinsics.size(); ++i) {
    EXPECT_EQ(a.camera.intrinsics[i].name, b.camera.intrinsics[i].name);
    EXPECT_EQ(a.camera.intrinsics[i].value, b.camera.intrinsics[i].value);
    EXPECT_EQ(a.camera.intrinsics[i].stddev, b.camera.intrinsics[i].stddev);
  }
  ASSERT_EQ(a.methods.size(), b.methods.size());
  for (size_t i = 0; i < a.methods.size(); ++i) {
    const MethodComparison& x = a.methods[i];
    const MethodComparison& y = b.methods[i];
    EXPECT_EQ(x.method, y.method);
    EXPECT_EQ(x.status, y.status);
    EXPECT_EQ(x.ok, y.ok);
    EXPECT_EQ(x.message, y.message);
    EXPECT_EQ(x.rms_px, y.rms_px);
    EXPECT_EQ(x.loo_rms_px, y.loo_rms_px);
    EXPECT_EQ(x.has_truth_error, y.has_truth_error);
    EXPECT_EQ(x.robot_side_rotation_error_deg, y.robot_side_rotation_error_deg);
    EXPECT_EQ(x.robot_side_translation_error_mm,
              y.robot_side_translation_error_mm);
    EXPECT_EQ(x.world_side_rotation_error_deg, y.world_side_rotation_error_deg);
    EXPECT_EQ(x.world_side_translation_error_mm,
              y.world_side_translation_error_mm);
  }
  ASSERT_EQ(a.corners.size(), b.corners.size());
  for (size_t i = 0; i < a.corners.size(); ++i) {
    EXPECT_EQ(a.corners[i].sample_id, b.corners[i].sample_id);
    EXPECT_EQ(a.corners[i].corner_id, b.corners[i].corner_id);
    EXPECT_EQ(a.corners[i].u, b.corners[i].u);
    EXPECT_EQ(a.corners[i].v, b.corners[i].v);
    EXPECT_EQ(a.corners[i].du, b.corners[i].du);
    EXPECT_EQ(a.corners[i].dv, b.corners[i].dv);
    EXPECT_EQ(a.corners[i].kept, b.corners[i].kept);
  }
  ASSERT_EQ(a.motion.rotations.size(), b.motion.rotations.size());
  for (size_t i = 0; i < a.motion.rotations.size(); ++i) {
    EXPECT_EQ(a.motion.rotations[i].from_id, b.motion.rotations[i].from_id);
    EXPECT_EQ(a.motion.rotations[i].to_id, b.motion.rotations[i].to_id);
    EXPECT_EQ(a.motion.rotations[i].axis, b.motion.rotations[i].axis);
    EXPECT_EQ(a.motion.rotations[i].angle_deg, b.motion.rotations[i].angle_deg);
  }
  EXPECT_EQ(a.motion.gap, b.motion.gap);
  EXPECT_EQ(a.motion.rho, b.motion.rho);
  EXPECT_EQ(a.motion.weakest_axis_camera, b.motion.weakest_axis_camera);
  EXPECT_EQ(a.motion.weakest_axis_share, b.motion.weakest_axis_share);
  EXPECT_EQ(a.motion.advice, b.motion.advice);
  ASSERT_EQ(a.leave_one_out.size(), b.leave_one_out.size());
  for (size_t i = 0; i < a.leave_one_out.size(); ++i) {
    EXPECT_EQ(a.leave_one_out[i].id, b.leave_one_out[i].id);
    EXPECT_EQ(a.leave_one_out[i].closed_form_rms_px,
              b.leave_one_out[i].closed_form_rms_px);
    EXPECT_EQ(a.leave_one_out[i].refined_rms_px,
              b.leave_one_out[i].refined_rms_px);
  }
  ASSERT_EQ(a.corrections.size(), b.corrections.size());
  for (size_t i = 0; i < a.corrections.size(); ++i) {
    EXPECT_EQ(a.corrections[i].id, b.corrections[i].id);
    EXPECT_EQ(a.corrections[i].rotation_deg, b.corrections[i].rotation_deg);
    EXPECT_EQ(a.corrections[i].translation_mm, b.corrections[i].translation_mm);
  }
  EXPECT_EQ(a.has_target_origin, b.has_target_origin);
  EXPECT_EQ(a.target_origin_semi_axes_mm, b.target_origin_semi_axes_mm);
  EXPECT_EQ(a.target_origin_axes, b.target_origin_axes);
  EXPECT_EQ(a.qa.pass, b.qa.pass);
  EXPECT_EQ(a.qa.summary, b.qa.summary);
  ASSERT_EQ(a.qa.checks.size(), b.qa.checks.size());
  for (size_t i = 0; i < a.qa.checks.size(); ++i) {
    const QaCheck& x = a.qa.checks[i];
    const QaCheck& y = b.qa.checks[i];
    EXPECT_EQ(x.name, y.name);
    if (std::isnan(x.value)) {
      EXPECT_TRUE(std::isnan(y.value));
    } else {
      EXPECT_EQ(x.value, y.value);
    }
    EXPECT_EQ(x.limit, y.limit);
    EXPECT_EQ(x.unit, y.unit);
    EXPECT_EQ(x.pass, y.pass);
    EXPECT_EQ(x.note, y.note);
  }
}

TEST(ReportDataIo, FullReportRoundTripsExactlyForBothSetups) {
  TempDir dir;
  for (handeye::Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    SCOPED_TRACE(SetupName(setup));
    CalibrationResult original = MinimalResult(setup);
    original.report = FullReport();
    const std::string path = dir.File("result.yaml");
    std::string error;
    ASSERT_TRUE(WriteResult(original, path, &error)) << error;
    CalibrationResult again;
    std::vector<std::string> warnings;
    ASSERT_TRUE(ReadResult(path, &again, &warnings, &error)) << error;
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    ASSERT_TRUE(again.report.has_value());
    ExpectReportEq(*original.report, *again.report);
    // The truth errors are keyed by the setup's frame names.
    EXPECT_THAT(ResultToYaml(original),
                HasSubstr(std::string(RobotSideName(setup)) +
                          ": {rotation_deg: 0.0123"));
  }
}

TEST(ReportDataIo, ResultWithoutReportHasNone) {
  const std::string text = ResultToYaml(MinimalResult(Setup::kEyeInHand));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("report:")));
  CalibrationResult again;
  std::string error;
  ASSERT_TRUE(ParseResult(text, "r.yaml", &again, nullptr, &error)) << error;
  EXPECT_FALSE(again.report.has_value());
}

TEST(ReportDataIo, UnknownKeyInsideTheReportIsAWarning) {
  CalibrationResult original = MinimalResult(Setup::kEyeInHand);
  original.report = FullReport();
  std::string text = ResultToYaml(original);
  const size_t at = text.find("  views_total:");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "  views_totl: 4\n");
  CalibrationResult again;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(ParseResult(text, "r.yaml", &again, &warnings, &error)) << error;
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("unknown key 'report.views_totl'"));
  EXPECT_EQ(again.report->views_total, 3);
}

TEST(ReportDataIo, MalformedCornerRowIsRefusedNamingTheKey) {
  CalibrationResult original = MinimalResult(Setup::kEyeInHand);
  original.report = FullReport();
  std::string text = ResultToYaml(original);
  const std::string row = "- [\"002\", 7, 10.5, 20.25, 0, 0.25, true]";
  const size_t at = text.find(row);
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, row.size(), "- [\"002\", 7, 10.5]");
  CalibrationResult again;
  std::string error;
  EXPECT_FALSE(ParseResult(text, "r.yaml", &again, nullptr, &error));
  EXPECT_THAT(error, HasSubstr("r.yaml:"));
  EXPECT_THAT(error, HasSubstr("key 'report.corners[2]'"));
  EXPECT_THAT(error, HasSubstr("expected [sample, corner, u, v, du, dv, kept]"));
}

TEST(ReportDataIo, ExportsHoldTheMatrixAndPositionQuaternionForms) {
  Rigid3d x;
  x.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  x.translation = Eigen::Vector3d(0.1, 0.2, 0.3);
  const auto exports = StandardExports(Setup::kEyeInHand, x, Rigid3d());
  ASSERT_EQ(exports.count("matrix.flange_from_camera"), 1u);
  ASSERT_EQ(exports.count("position_quaternion.flange_from_camera"), 1u);
  EXPECT_EQ(exports.at("matrix.base_from_target"),
            "[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]");
  EXPECT_THAT(exports.at("matrix.flange_from_camera"),
              HasSubstr(", 0.1], "));
  EXPECT_THAT(exports.at("matrix.flange_from_camera"),
              HasSubstr("[0, 0, 0, 1]]"));
  EXPECT_EQ(exports.at("position_quaternion.base_from_target"),
            "{position: [0, 0, 0], orientation_xyzw: [0, 0, 0, 1]}");
  EXPECT_THAT(exports.at("position_quaternion.flange_from_camera"),
              HasSubstr("position: [0.1, 0.2, 0.3]"));
}

}  // namespace
}  // namespace handeye
