#include "io/report/report_html.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "io/report/internal/report_html_plots.h"
#include "io/report/internal/report_svg.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using ::handeye::testing::Gaussian;
using ::handeye::testing::Uniform;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr int kViews = 15;
constexpr int kCols = 9, kRows = 6;  // 54 corners per view
constexpr double kSigmaPx = 0.3;
constexpr char kOddId[] = "view<b>&1";

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos;
       at = text.find(what, at + what.size())) {
    ++n;
  }
  return n;
}

// The text of <section id="id">...</section>.
std::string SectionText(const std::string& page, const std::string& id) {
  const size_t start = page.find("<section id=\"" + id + "\"");
  if (start == std::string::npos) return "";
  const size_t end = page.find("</section>", start);
  return page.substr(start, end - start);
}

// A hand-made eye_in_hand result with everything the report shows: 15 used
// views of a 9x6 board with N(0, 0.3 px) residuals, one view rejected, one
// without detection (with an id that needs escaping), 13 free parameters
// with one strongly correlated pair.
CalibrationResult MakeFullResult() {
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

TEST(ReportHtmlTest, HasEverySection) {
  const std::string page = RenderReportHtml(MakeFullResult());
  for (const char* id : {"verdict",
                         "setup",
                         "data",
                         "camera",
                         "target",
                         "answer",
                         "exports",
                         "methods",
                         "uncertainty",
                         "residuals",
                         "motion",
                         "leave-one-out",
                         "corrections"}) {
    EXPECT_THAT(page, HasSubstr(std::string("<section id=\"") + id + "\""))
        << id;
  }
  EXPECT_THAT(SectionText(page, "verdict"), HasSubstr(">PASS<"));
  // The frame names of the setup, never X and Y.
  EXPECT_THAT(SectionText(page, "answer"), HasSubstr("flange_from_camera"));
  EXPECT_THAT(SectionText(page, "answer"), HasSubstr("base_from_target"));
  // Seven plots, each with a caption; nothing is "not available".
  EXPECT_EQ(Count(page, "<figure>"), 7);
  EXPECT_EQ(Count(page, "<figcaption>"), 7);
  EXPECT_THAT(page, Not(HasSubstr("not available")));
  // Every closed form and the refinement in the comparison table.
  for (const char* m : {"dq_two_step",
                        "quat_two_step",
                        "dq_one_step",
                        "<code>li</code>",
                        "<code>shah</code>",
                        "refined"}) {
    EXPECT_THAT(SectionText(page, "methods"), HasSubstr(m)) << m;
  }
  // The exports: the matrix, and ROS and URDF snippets from result.exports.
  const std::string exports = SectionText(page, "exports");
  EXPECT_THAT(exports, HasSubstr("static_transform_publisher"));
  EXPECT_THAT(exports, HasSubstr("&lt;origin xyz="));
  EXPECT_THAT(exports, HasSubstr("flange camera"));
}

TEST(ReportHtmlTest, NumbersInReportUnits) {
  const std::string page = RenderReportHtml(MakeFullResult());
  const std::string answer = SectionText(page, "answer");
  EXPECT_THAT(answer, HasSubstr(">12.346<"));   // tx mm, 3 decimals
  EXPECT_THAT(answer, HasSubstr(">812.000<"));  // base_from_target tx
  EXPECT_THAT(answer, HasSubstr(">±0.051<"));   // σ mm
  EXPECT_THAT(answer, HasSubstr(">±0.0123<"));  // σ deg, 4 decimals
  EXPECT_THAT(answer, HasSubstr(">68.7549<"));  // 1.2 rad about z, in deg
  EXPECT_THAT(answer, HasSubstr(">17.1887<"));  // 0.3 rad angle
  EXPECT_THAT(SectionText(page, "verdict"), HasSubstr(">0.301<"));
}

TEST(ReportHtmlTest, NoNetworkNoScript) {
  const std::string page = RenderReportHtml(MakeFullResult());
  for (const char* bad :
       {"http://", "https://", "<script", "src=", "@import", "url("}) {
    EXPECT_THAT(page, Not(HasSubstr(bad))) << bad;
  }
}

TEST(ReportHtmlTest, EscapesTextFromTheFile) {
  const std::string page = RenderReportHtml(MakeFullResult());
  EXPECT_THAT(page, HasSubstr("view&lt;b&gt;&amp;1"));
  EXPECT_THAT(page, Not(HasSubstr(kOddId)));
  EXPECT_THAT(page, Not(HasSubstr("<image>")));
  EXPECT_THAT(page, Not(HasSubstr("<yaw>")));
  EXPECT_THAT(page, HasSubstr("no chessboard found in &lt;image&gt;"));
}

TEST(ReportHtmlTest, HeatMapHasOneCellPerCovarianceEntry) {
  const CalibrationResult r = MakeFullResult();
  const std::string page = RenderReportHtml(r);
  const int n = static_cast<int>(r.uncertainty->covariance.rows());
  EXPECT_EQ(Count(page, "class=\"hm-cell\""), n * n);
  // The strongly correlated pair is named in words.
  const std::string u = SectionText(page, "uncertainty");
  EXPECT_THAT(u,
              HasSubstr("<code>flange_from_camera.tx</code> and "
                        "<code>base_from_target.tx</code>: ρ = +0.99"));
  EXPECT_THAT(u, HasSubstr("correlation ρ"));  // the colour scale's title
}

TEST(ReportHtmlTest, MarkupIsBalanced) {
  const std::string page = RenderReportHtml(MakeFullResult());
  // The motion and correction figures have two panels each.
  EXPECT_EQ(Count(page, "<svg "), 9);
  for (const char* tag : {"svg",
                          "figure",
                          "section",
                          "table",
                          "text",
                          "title",
                          "g",
                          "pre",
                          "ul",
                          "details"}) {
    EXPECT_EQ(Count(page, std::string("<") + tag + " ") +
                  Count(page, std::string("<") + tag + ">"),
              Count(page, std::string("</") + tag + ">"))
        << tag;
  }
  // Every plot has axis titles and tick labels.
  for (size_t at = page.find("<svg "); at != std::string::npos;
       at = page.find("<svg ", at + 1)) {
    const std::string svg = page.substr(at, page.find("</svg>", at) - at);
    EXPECT_GE(Count(svg, "class=\"axis-title\""), 1);
    EXPECT_GE(Count(svg, "class=\"tick\""), 4);
  }
}

TEST(ReportHtmlTest, FailingVerdict) {
  CalibrationResult r = MakeFullResult();
  r.report->qa.pass = false;
  r.report->qa.checks[0] = {
      "reprojection RMS", NAN, 0.5, "px", false, "no residuals"};
  const std::string v = SectionText(RenderReportHtml(r), "verdict");
  EXPECT_THAT(v, HasSubstr("class=\"verdict fail\""));
  EXPECT_THAT(v, HasSubstr(">FAIL<"));
  EXPECT_THAT(v, HasSubstr("no residuals"));
  EXPECT_THAT(v, HasSubstr(">—<"));
}

TEST(ReportHtmlTest, MissingDataSaysNotAvailable) {
  CalibrationResult r = MakeFullResult();
  r.report.reset();
  r.refined.reset();
  r.uncertainty.reset();
  r.exports.clear();
  const std::string page = RenderReportHtml(r);
  EXPECT_THAT(SectionText(page, "verdict"), HasSubstr("NO VERDICT"));
  for (const char* id : {"verdict",
                         "camera",
                         "target",
                         "methods",
                         "uncertainty",
                         "residuals",
                         "motion",
                         "leave-one-out",
                         "corrections"}) {
    EXPECT_THAT(SectionText(page, id), HasSubstr("not available: ")) << id;
  }
  EXPECT_THAT(SectionText(page, "answer"), HasSubstr("refinement was off"));
  EXPECT_THAT(page, Not(HasSubstr("hm-cell")));
  // The per-view bars need only result.residuals: still drawn.
  EXPECT_EQ(Count(page, "<figure>"), 1);
  // The exports are computed from the answer.
  EXPECT_THAT(SectionText(page, "exports"),
              HasSubstr("static_transform_publisher"));

  CalibrationResult no_truth = MakeFullResult();
  for (MethodComparison& m : no_truth.report->methods) {
    m.has_truth_error = false;
  }
  no_truth.report->corrections.clear();
  const std::string page2 = RenderReportHtml(no_truth);
  EXPECT_THAT(SectionText(page2, "methods"),
              HasSubstr("not available: error against ground truth"));
  EXPECT_THAT(SectionText(page2, "corrections"), HasSubstr("not available: "));

  CalibrationResult empty;  // nothing at all: still a page
  const std::string page3 = RenderReportHtml(empty);
  EXPECT_THAT(page3, HasSubstr("</html>"));
  EXPECT_THAT(SectionText(page3, "data"), HasSubstr("not available: "));
}

TEST(ReportHtmlTest, PerViewRmsFromCornersWhenTheResultHasNone) {
  CalibrationResult r = MakeFullResult();
  for (ResultSampleResidual& s : r.residuals.samples) s.rms_px = 0.0;
  r.residuals.median_px = r.residuals.p95_px = 0.0;
  double sum = 0.0;
  int n = 0;
  for (const CornerResidual& c : r.report->corners) {
    if (c.sample_id != "001" || !c.kept) continue;
    sum += c.du * c.du + c.dv * c.dv;
    ++n;
  }
  char expected[64];
  std::snprintf(expected,
                sizeof(expected),
                "001: %.3f px, 54 corners",
                std::sqrt(sum / n));
  const std::string page = RenderReportHtml(r);
  // The 15 used views; the rejected one has no kept corner.
  EXPECT_THAT(SectionText(page, "residuals"),
              HasSubstr("The result gives no RMS for 15 views"));
  EXPECT_THAT(SectionText(page, "residuals"), HasSubstr(expected));
  EXPECT_THAT(SectionText(page, "data"),
              HasSubstr("from the report's kept corners"));
  EXPECT_THAT(SectionText(page, "data"), Not(HasSubstr("median 0.000")));
}

// Without median and p95 in the result, the page derives them from the kept
// corners with the project's one definition: the median, and the 0.95
// quantile interpolated between order statistics at 0.95 (n - 1).
TEST(ReportHtmlTest, MedianAndP95FromCornersUseTheInterpolatedQuantile) {
  CalibrationResult r = MakeFullResult();
  r.residuals.median_px = r.residuals.p95_px = 0.0;
  std::vector<double> m;
  for (const CornerResidual& c : r.report->corners) {
    if (c.kept) m.push_back(std::hypot(c.du, c.dv));
  }
  ASSERT_GT(m.size(), 20u);
  std::sort(m.begin(), m.end());
  const size_t n = m.size();
  const double median = n % 2 == 1 ? m[n / 2] : 0.5 * (m[n / 2 - 1] + m[n / 2]);
  const double h = 0.95 * static_cast<double>(n - 1);
  const size_t lo = static_cast<size_t>(h);
  const double p95 =
      m[lo] + (h - static_cast<double>(lo)) * (m[lo + 1] - m[lo]);
  char expected[96];
  std::snprintf(expected,
                sizeof(expected),
                "median %.3f px, 95th percentile %.3f px",
                median,
                p95);
  EXPECT_THAT(SectionText(RenderReportHtml(r), "data"), HasSubstr(expected));
}

TEST(ReportHtmlTest, CorrelationFromCovariance) {
  Eigen::Matrix3d c;
  c << 4, 2, 0,  //
      2, 9, 0,   //
      0, 0, 0;
  const Eigen::MatrixXd rho = report_html::CorrelationFromCovariance(c);
  EXPECT_DOUBLE_EQ(rho(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(rho(0, 1), 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(rho(1, 0), 2.0 / 6.0);
  EXPECT_TRUE(std::isnan(rho(2, 2)));
  EXPECT_TRUE(std::isnan(rho(0, 2)));
}

TEST(ReportHtmlTest, NiceTicks) {
  const report_html::Ticks t = report_html::NiceTicks(0, 1280, 8);
  ASSERT_FALSE(t.values.empty());
  EXPECT_DOUBLE_EQ(t.values.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.values[1], 200.0);
  EXPECT_DOUBLE_EQ(t.values.back(), 1200.0);
  EXPECT_EQ(t.decimals, 0);
  const report_html::Ticks s = report_html::NiceTicks(-1, 1, 4);
  EXPECT_EQ(s.values.size(), 5u);
  EXPECT_EQ(s.decimals, 1);
  EXPECT_DOUBLE_EQ(report_html::NiceCeil(0.37), 0.5);
  EXPECT_DOUBLE_EQ(report_html::NiceCeil(2.2), 2.5);
}

TEST(ReportHtmlTest, WriteReportHtml) {
  char dir_template[] = "/tmp/report_html_testXXXXXX";
  const std::string dir = mkdtemp(dir_template);
  const CalibrationResult r = MakeFullResult();
  std::string error;
  ASSERT_TRUE(WriteReportHtml(r, dir + "/report.html", &error)) << error;
  std::ifstream in(dir + "/report.html");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), RenderReportHtml(r));
  EXPECT_FALSE(WriteReportHtml(r, dir + "/missing/report.html", &error));
  EXPECT_THAT(error, HasSubstr(dir + "/missing/report.html"));
  std::remove((dir + "/report.html").c_str());
  rmdir(dir.c_str());
}

// Renders the page with headless Chromium (scripts/report_screenshot.sh)
// and checks the picture: 1280 px wide, mostly drawn, with the green PASS
// banner near the top.
TEST(ReportHtmlTest, HeadlessBrowserScreenshot) {
  if (access("/usr/bin/chromium", X_OK) != 0) {
    GTEST_SKIP() << "/usr/bin/chromium is not installed";
  }
  char dir_template[] = "/tmp/report_html_shotXXXXXX";
  const std::string dir = mkdtemp(dir_template);
  std::string error;
  ASSERT_TRUE(WriteReportHtml(MakeFullResult(), dir + "/report.html", &error))
      << error;
  const std::string png = dir + "/report.png";
  const std::string command = std::string("bash '") + HANDEYE_SOURCE_DIR +
                              "/scripts/report_screenshot.sh' '" + dir +
                              "/report.html' '" + png + "' 3000 2>'" + dir +
                              "/log.txt'";
  ASSERT_EQ(std::system(command.c_str()), 0) << "see " << dir << "/log.txt";
  const cv::Mat image = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << png;
  EXPECT_EQ(image.cols, 1280);
  EXPECT_EQ(image.rows, 3000);
  int drawn = 0, green = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);  // BGR
      if (p[0] < 235 || p[1] < 235 || p[2] < 235) ++drawn;
      // The PASS banner: #1a7f37 text and border.
      if (y < 600 && std::abs(p[0] - 0x37) < 30 && std::abs(p[1] - 0x7f) < 30 &&
          std::abs(p[2] - 0x1a) < 30) {
        ++green;
      }
    }
  }
  EXPECT_GT(drawn, image.rows * image.cols / 50) << "the page looks blank";
  EXPECT_GT(green, 500) << "no PASS banner near the top";
  // To look at the page: HANDEYE_KEEP_REPORT=DIR keeps both files there.
  if (const char* keep = std::getenv("HANDEYE_KEEP_REPORT")) {
    std::rename((dir + "/report.html").c_str(),
                (std::string(keep) + "/report.html").c_str());
    std::rename(png.c_str(), (std::string(keep) + "/report.png").c_str());
  }
  std::remove(png.c_str());
  std::remove((dir + "/report.html").c_str());
  std::remove((dir + "/log.txt").c_str());
  rmdir(dir.c_str());
}

}  // namespace
}  // namespace handeye
