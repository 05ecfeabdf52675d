// The report under a robot-noise model: the sigma table with the
// leave-one-out scatter and the ratio, the per-view corrections against the
// estimated robot sigma (table and plot), the one sentence on the robot's
// error, and pose-only samples held out in degrees and millimetres. The
// expected figures are computed here from the inputs, not read back.
#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/report/internal/report_html_plots.h"
#include "io/report/report_html.h"
#include "tests/io/report/report_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::MakeFullResult;
using testing::SectionText;

// A table row as report_html_util's Table writes it: the first cell plain,
// the numeric ones of class "num".
std::string Row(const std::vector<std::string>& cells) {
  std::string out = "<tr>";
  for (size_t i = 0; i < cells.size(); ++i) {
    out += (i == 0 ? "<td>" : "<td class=\"num\">") + cells[i] + "</td>";
  }
  return out;
}

// A pose-model result: robot error 0.25 deg / 2 mm per axis.
CalibrationResult PoseNoiseResult() {
  CalibrationResult r = MakeFullResult();
  NoiseModelInfo noise;
  noise.model = "pose";
  noise.chosen_by = "robot noise detected";
  noise.components = {{"pixel", 0.3, 0.01, "px", true},
                      {"robot.rotation", 0.25, 0.03, "deg", true},
                      {"robot.translation", 2.0, 0.2, "mm", true}};
  r.noise = noise;
  r.report->corrections = {{"a", 0.433, 3.4641}, {"b", 1.299, 1.0}};
  return r;
}

TEST(ReportNoise, CorrectionsAreShownAgainstTheirExpectedSize) {
  const CalibrationResult r = PoseNoiseResult();
  const std::string section = SectionText(RenderReportHtml(r), "corrections");
  // Over sqrt(3) sigma: 0.433 / (sqrt(3) 0.25) = 1.00, 1.299 / ... = 3.00;
  // 3.4641 / (sqrt(3) 2) = 1.00, 1 / (sqrt(3) 2) = 0.289.
  EXPECT_THAT(section, HasSubstr(Row({"a", "0.4330", "3.464", "1", "1"})));
  EXPECT_THAT(section,
              HasSubstr(Row({"b", "1.2990", "1.000", "3", "0.289"})));
  // The plot draws the expected size: sqrt(3) 0.25 = 0.4330 deg and
  // sqrt(3) 2 = 3.464 mm.
  EXPECT_THAT(section, HasSubstr("√3 σ 0.4330 deg"));
  EXPECT_THAT(section, HasSubstr("√3 σ 3.464 mm"));
  // The sentence with the estimated error.
  EXPECT_THAT(section, HasSubstr("the robot&#39;s poses scatter by about "
                                 "0.25° / 2 mm"));
}

TEST(ReportNoise, WithoutARobotSigmaThereIsNoExpectedLine) {
  CalibrationResult r = PoseNoiseResult();
  r.noise.reset();
  const std::string section = SectionText(RenderReportHtml(r), "corrections");
  EXPECT_THAT(section, Not(HasSubstr("√3 σ")));
  EXPECT_THAT(section, Not(HasSubstr("scatter by about")));
  // The figure alone: no line unless asked for.
  EXPECT_THAT(report_html::CorrectionsFigure(r.report->corrections),
              Not(HasSubstr("√3 σ")));
  EXPECT_THAT(
      report_html::CorrectionsFigure(r.report->corrections, 0.5, 4.0),
      HasSubstr("√3 σ 0.5000 deg"));
}

TEST(ReportNoise, SigmaTableGivesTheScatterAndTheRatio) {
  CalibrationResult r = PoseNoiseResult();
  for (ResultParameter& p : r.uncertainty->parameters) {
    if (p.name == "flange_from_camera.tx") {
      p.stddev = 0.8;
      p.jackknife_std = 1.6;
    }
  }
  const std::string section =
      SectionText(RenderReportHtml(r), "uncertainty");
  EXPECT_THAT(section, HasSubstr("leave-one-out scatter"));
  // The row: sigma 0.8 mm, scatter 1.6 mm, ratio 0.8 / 1.6.
  EXPECT_THAT(section, HasSubstr("<td class=\"num\">±0.800</td>"
                                 "<td class=\"num\">1.600</td>"
                                 "<td class=\"num\">0.5</td><td>mm</td>"));
}

TEST(ReportNoise, JointModelStatesTheJointSigma) {
  CalibrationResult r = PoseNoiseResult();
  r.noise->model = "joints";
  r.noise->components = {{"pixel", 0.3, 0.01, "px", true},
                         {"robot.joint1", 0.04, 0.004, "deg", true},
                         {"robot.joint2", 0.04, 0.004, "deg", true}};
  const std::string section = SectionText(RenderReportHtml(r), "corrections");
  EXPECT_THAT(section, HasSubstr("Estimated joint σ: 0.0400° per joint"));
  EXPECT_THAT(section,
              HasSubstr("the robot&#39;s joints scatter by about 0.04°"));
}

TEST(ReportNoise, PoseOnlySamplesAreHeldOutInDegreesAndMillimetres) {
  CalibrationResult r = PoseNoiseResult();
  LeaveOneOutRow pose;
  pose.id = "p7";
  pose.pose = true;
  pose.closed_form_rot_deg = 0.25;
  pose.closed_form_trans_mm = 2.5;
  pose.refined_rot_deg = 0.125;
  pose.refined_trans_mm = 1.75;
  r.report->leave_one_out.push_back(pose);
  const std::string section =
      SectionText(RenderReportHtml(r), "leave-one-out");
  EXPECT_THAT(section, HasSubstr(Row({"p7", "0.2500", "2.500", "0.1250",
                                      "1.750"})));
  // Not as a pixel row.
  EXPECT_THAT(section, Not(HasSubstr(Row({"p7", "-1.000"}))));
}

}  // namespace
}  // namespace handeye
