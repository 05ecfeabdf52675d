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
                         "next-views",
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

}  // namespace
}  // namespace handeye
