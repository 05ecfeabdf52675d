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
#include <sstream>
#include <string>
#include <vector>

#include "io/report/internal/report_html_plots.h"
#include "io/report/internal/report_svg.h"
#include "io/vision/image_file.h"
#include "tests/test_util.h"
#include "tests/io/report/report_test_util.h"

namespace handeye {
namespace {

using ::handeye::testing::Gaussian;
using ::handeye::testing::Uniform;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::Count;
using testing::SectionText;
using testing::MakeFullResult;
using testing::kViews;
using testing::kCols;
using testing::kRows;
using testing::kSigmaPx;
using testing::kOddId;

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
// The browser as the script finds it: $CHROMIUM, else chromium or
// chromium-browser on the PATH; empty when there is none.
std::string FindChromium() {
  if (const char* env = std::getenv("CHROMIUM")) {
    return access(env, X_OK) == 0 ? std::string(env) : std::string();
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    for (const char* name : {"chromium", "chromium-browser"}) {
      const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
      if (access(candidate.c_str(), X_OK) == 0) return candidate;
    }
  }
  return "";
}

TEST(ReportHtmlTest, HeadlessBrowserScreenshot) {
  if (FindChromium().empty()) {
    GTEST_SKIP() << "no headless browser: $CHROMIUM is unset or not "
                    "executable and neither chromium nor chromium-browser "
                    "is on the PATH (Debian: apt-get install chromium)";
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
  cv::Mat image;
  ASSERT_TRUE(ReadImageFile(png, ImageChannels::kBgr, &image, &error)) << error;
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
