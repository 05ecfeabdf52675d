// The full result the report tests render: every section filled, with a
// sample id that needs escaping.
#ifndef HANDEYE_TESTS_IO_REPORT_REPORT_TEST_UTIL_H_
#define HANDEYE_TESTS_IO_REPORT_REPORT_TEST_UTIL_H_

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/report/internal/report_html_plots.h"
#include "io/report/internal/report_svg.h"
#include "tests/test_util.h"

namespace handeye {
namespace testing {

inline constexpr int kViews = 15;
inline constexpr int kCols = 9, kRows = 6;  // 54 corners per view
inline constexpr double kSigmaPx = 0.3;
inline constexpr char kOddId[] = "view<b>&1";

inline int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos;
       at = text.find(what, at + what.size())) {
    ++n;
  }
  return n;
}

// The text of <section id="id">...</section>.
inline std::string SectionText(const std::string& page, const std::string& id) {
  const size_t start = page.find("<section id=\"" + id + "\"");
  if (start == std::string::npos) return "";
  const size_t end = page.find("</section>", start);
  return page.substr(start, end - start);
}

// A hand-made eye_in_hand result with everything the report shows: 15 used
// views of a 9x6 board with N(0, 0.3 px) residuals, one view rejected, one
// without detection (with an id that needs escaping), 13 free parameters
// with one strongly correlated pair.
inline CalibrationResult MakeFullResult() {
  CalibrationResult r;
  r.setup = Setup::kEyeInHand;
  r.dataset_path = "cell7/dataset.yaml";
  r.dataset_sha256 = std::string(64, 'a');
  const Rigid3d x(Eigen::Quaterniond(Eigen::AngleAxisd(
                      0.3, Eigen::Vector3d(1, 2, 3).normalized())),
                  Eigen::Vector3d(0.0123456, -0.0421, 0.1034));
  const Rigid3d y(
      Eigen::Quaterniond(Eigen::AngleAxisd(1.2, Eigen::Vector3d(0, 0, 1))),
      Eigen::Vector3d(0.812, 0.045, -0.0101));
  r.closed_form.method = "dq_two_step";
  r.closed_form.robot_side = x;
  r.closed_form.world_side = y;
  r.closed_form.diagnostics.gap = 0.21;
  r.closed_form.diagnostics.rho = 5400;
  for (const char* m : {"quat_two_step", "dq_one_step", "li", "shah"}) {
    ClosedFormSolution s = r.closed_form;
    s.method = m;
    r.alternatives.push_back(s);
  }
  r.refined = RefinedSolution{x, y, std::nullopt, std::nullopt};
  r.solver = SolverInfo{12, "CONVERGENCE", 0.41};
  r.exports = StandardExports(r.setup, x, y);

  ReportData rep;
  rep.dataset_description = "dataset.yaml (17 views)";
  rep.target_description = "chessboard 9x6, 25.0 mm";
  rep.views_total = kViews + 2;
  rep.camera.source = "calibrated";
  rep.camera.camera.width = 1280;
  rep.camera.camera.height = 1024;
  rep.camera.camera.model = CameraModelType::kOpenCv;
  rep.camera.camera.fx = rep.camera.camera.fy = 1210.5;
  rep.camera.camera.cx = 641.2;
  rep.camera.camera.cy = 509.8;
  rep.camera.camera.distortion = {-0.12, 0.05, 0.0003, -0.0002, 0.0};
  rep.camera.calibration_rms_px = 0.287;
  rep.camera.intrinsics = {{"fx", 1210.5, 0.8},
                           {"fy", 1210.5, 0.8},
                           {"cx", 641.2, 0.6},
                           {"cy", 509.8, 0.6},
                           {"k1", -0.12, 0.002}};

  double sum_all = 0.0;
  int n_all = 0;
  for (int v = 0; v < kViews + 1; ++v) {
    char id[8];
    std::snprintf(id, sizeof(id), "%03d", v + 1);
    const bool rejected_view = v == kViews;  // its robot pose is off
    const double cu = Uniform(330, 950), cv = Uniform(280, 740);
    const double s = Uniform(38, 60), a = Uniform(-0.6, 0.6);
    double sum = 0.0;
    for (int row = 0; row < kRows; ++row) {
      for (int col = 0; col < kCols; ++col) {
        const double gx = (col - 4) * s, gy = (row - 2.5) * s;
        CornerResidual c;
        c.sample_id = id;
        c.corner_id = row * kCols + col;
        c.u = cu + std::cos(a) * gx - std::sin(a) * gy;
        c.v = cv + std::sin(a) * gx + std::cos(a) * gy;
        c.du = Gaussian(rejected_view ? 4 * kSigmaPx : kSigmaPx);
        c.dv = Gaussian(rejected_view ? 4 * kSigmaPx : kSigmaPx);
        // Two corners of view 004 lie far off: rejected as outliers.
        c.kept = !rejected_view && !(v == 3 && c.corner_id < 2);
        if (!c.kept && !rejected_view) c.du += 3.5;
        sum += c.du * c.du + c.dv * c.dv;
        if (c.kept) {
          sum_all += c.du * c.du + c.dv * c.dv;
          ++n_all;
        }
        rep.corners.push_back(c);
      }
    }
    ResultSampleResidual sr;
    sr.id = id;
    sr.corners = kCols * kRows;
    sr.rms_px = std::sqrt(sum / sr.corners);
    sr.status = rejected_view ? "rejected" : "used";
    if (rejected_view) sr.reason = "view RMS 1.2 px is an outlier (> 3 MAD)";
    r.residuals.samples.push_back(sr);
  }
  r.residuals.samples.push_back(
      {kOddId, 0.0, 0, "no_detection", "no chessboard found in <image>"});
  r.residuals.rms_px = std::sqrt(sum_all / n_all);
  r.residuals.median_px = 0.35;
  r.residuals.p95_px = 0.74;

  Uncertainty u;
  u.sigma_px = kSigmaPx;
  for (const char* frame : {"flange_from_camera", "base_from_target"}) {
    const Rigid3d& pose = frame[0] == 'f' ? x : y;
    const Eigen::AngleAxisd aa(pose.rotation);
    const Eigen::Vector3d rv = aa.axis() * aa.angle() * 180.0 / M_PI;
    for (int i = 0; i < 6; ++i) {
      const bool rot = i < 3;
      const std::string name =
          std::string(frame) + "." + (rot ? "r" : "t") + "xyz"[i % 3];
      u.covariance_labels.push_back(name);
      u.parameters.push_back({name,
                              rot ? rv[i] : 1000.0 * pose.translation[i - 3],
                              rot ? 0.0123 : 0.051,
                              rot ? "deg" : "mm"});
    }
  }
  u.covariance_labels.push_back("robot.joint2.theta");
  u.parameters.push_back({"robot.joint2.theta", 0.01, 0.002, "deg"});
  const int n = static_cast<int>(u.covariance_labels.size());
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) a(i, j) = Gaussian(1.0);
  }
  a.row(9) = a.row(3) + 0.05 * a.row(9);  // base tx ~ flange tx
  u.covariance = 1e-8 * a * a.transpose();
  u.fixed.push_back({"robot.joint1.theta", "indistinguishable from <yaw>"});
  r.uncertainty = u;

  for (const char* m :
       {"dq_two_step", "quat_two_step", "dq_one_step", "li", "shah"}) {
    MethodComparison mc;
    mc.method = m;
    mc.status = "ok";
    mc.ok = true;
    mc.rms_px = 0.9 + Uniform(0, 0.5);
    mc.loo_rms_px = mc.rms_px + 0.1;
    mc.has_truth_error = true;
    mc.robot_side_rotation_error_deg = 0.05;
    mc.robot_side_translation_error_mm = 0.8;
    mc.world_side_rotation_error_deg = 0.04;
    mc.world_side_translation_error_mm = 1.1;
    rep.methods.push_back(mc);
  }
  rep.methods[4].ok = false;
  rep.methods[4].status = "degenerate";
  rep.methods[4].message = "rotation axes are parallel";
  MethodComparison refined = rep.methods[0];
  refined.method = "refined";
  refined.rms_px = r.residuals.rms_px;
  rep.methods.push_back(refined);

  for (int v = 0; v + 1 < kViews; ++v) {
    MotionRotation m;
    m.from_id = r.residuals.samples[v].id;
    m.to_id = r.residuals.samples[v + 1].id;
    m.axis = ::handeye::testing::GaussianVector(1.0).normalized();
    m.angle_deg = Uniform(10, 60);
    rep.motion.rotations.push_back(m);
  }
  rep.motion.gap = 0.21;
  rep.motion.rho = 5400;
  rep.motion.weakest_axis_camera = Eigen::Vector3d(0, 0, 1);
  rep.motion.weakest_axis_share = 0.08;
  rep.motion.advice = "rotate more about the optical axis";
  for (int v = 0; v < kViews; ++v) {
    rep.leave_one_out.push_back({r.residuals.samples[v].id,
                                 0.9 + Uniform(0, 0.6),
                                 0.3 + Uniform(0, 0.1)});
    rep.corrections.push_back(
        {r.residuals.samples[v].id, Uniform(0, 0.05), Uniform(0, 0.4)});
  }
  rep.has_target_origin = true;
  rep.target_origin_semi_axes_mm = Eigen::Vector3d(0.9, 0.4, 0.2);
  rep.qa.pass = true;
  rep.qa.summary = "PASS: 3 of 3 checks";
  rep.qa.checks = {{"reprojection RMS", 0.301, 0.5, "px", true, ""},
                   {"rotation σ", 0.0123, 0.1, "deg", true, ""},
                   {"translation σ", 0.051, 0.5, "mm", true, ""}};
  r.report = rep;
  return r;
}


}  // namespace testing
}  // namespace handeye

#endif  // HANDEYE_TESTS_IO_REPORT_REPORT_TEST_UTIL_H_
