// The report's next views (issue 14 item 4): when the QA verdict fails on a
// standard deviation, Calibrate() lists the 3 poses that would most help,
// result.yaml carries them and the page shows them.
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/formats/result_io.h"
#include "io/report/report_html.h"
#include "tests/tools/calib/calib_test_util.h"
#include "tools/calib/calibrate.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::SimulatedDataset;

const QaCheck* FindCheck(const QaVerdict& qa, const std::string& name) {
  for (const QaCheck& c : qa.checks) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

CalibrateOutput CalibrateSmall(const QaLimits& qa) {
  // Six views: the stds are those of a short session.
  const Dataset dataset = SimulatedDataset(6, 0.3, 5);
  CalibrateOptions options;
  options.leave_one_out = false;
  // The pixel-only model: the plan's information is that model's, so the
  // reported std and the plan's "now" are the same quantity.
  options.refine_options.robot_noise = RobotNoise::kNone;
  options.qa = qa;
  CalibrateOutput out;
  std::string error;
  EXPECT_TRUE(Calibrate(options, dataset, &out, &error)) << error;
  return out;
}

TEST(ReportNextViews, FailingTranslationStdListsThreeViewsThatLowerIt) {
  QaLimits qa;
  qa.max_translation_std_mm = 0.01;  // no six-view session meets this
  const CalibrateOutput out = CalibrateSmall(qa);
  ASSERT_TRUE(out.result.report.has_value());
  const ReportData& report = *out.result.report;
  ASSERT_FALSE(report.qa.pass);
  const QaCheck* translation = FindCheck(report.qa, "largest translation std");
  const QaCheck* rotation = FindCheck(report.qa, "largest rotation std");
  ASSERT_NE(translation, nullptr);
  ASSERT_NE(rotation, nullptr);
  ASSERT_FALSE(translation->pass);

  const NextViews& next = report.next_views;
  ASSERT_TRUE(next.present);
  ASSERT_EQ(next.views.size(), 3u) << ::testing::PrintToString(next.notes);
  // "Now" is the std the verdict read from the refinement's covariance
  // (refine/covariance), recomputed by the plan from the per-view
  // information (refine/view_information): the same model, two codes.
  EXPECT_NEAR(next.current_max_translation_std_mm, translation->value,
              0.03 * translation->value);
  EXPECT_NEAR(next.current_max_rotation_std_deg, rotation->value,
              0.03 * rotation->value);
  EXPECT_THAT(next.candidates, HasSubstr("neighbourhood"));

  std::set<std::string> taken;
  for (const Sample& s : out.dataset.samples) taken.insert(s.id);
  double previous = next.current_max_translation_std_mm;
  for (const SuggestedView& v : next.views) {
    EXPECT_EQ(taken.count(v.id), 0u) << v.id;
    taken.insert(v.id);
    EXPECT_GE(v.corners, 6) << v.id;
    // Information only adds: each row's std is at most the one above.
    EXPECT_LE(v.max_translation_std_mm, previous * (1.0 + 1e-9)) << v.id;
    previous = v.max_translation_std_mm;
  }
  // Three views next to six move the largest translation std well down.
  EXPECT_LT(next.views.back().max_translation_std_mm,
            0.9 * next.current_max_translation_std_mm);

  // result.yaml keeps them, and the page lists them.
  CalibrationResult read;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(ParseResult(ResultToYaml(out.result), "result.yaml", &read,
                          &warnings, &error))
      << error;
  EXPECT_TRUE(warnings.empty()) << ::testing::PrintToString(warnings);
  ASSERT_TRUE(read.report.has_value());
  const NextViews& back = read.report->next_views;
  ASSERT_TRUE(back.present);
  ASSERT_EQ(back.views.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const SuggestedView& a = next.views[i];
    const SuggestedView& b = back.views[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_NEAR(a.max_translation_std_mm, b.max_translation_std_mm,
                1e-9 * a.max_translation_std_mm);
    EXPECT_NEAR((a.base_from_flange.translation -
                 b.base_from_flange.translation).norm(), 0.0, 1e-9);
    EXPECT_NEAR(a.base_from_flange.rotation.angularDistance(
                    b.base_from_flange.rotation), 0.0, 1e-9);
  }
  const std::string page = RenderReportHtml(read);
  EXPECT_THAT(page, HasSubstr("id=\"next-views\""));
  for (const SuggestedView& v : next.views) {
    EXPECT_THAT(page, HasSubstr("<td>" + v.id + "</td>"));
  }
}

TEST(ReportNextViews, AbsentWhenTheStdsPass) {
  QaLimits qa;
  qa.max_rms_px = 0.01;  // fails, but on the RMS: no views would fix that
  qa.max_rotation_std_deg = 10.0;
  qa.max_translation_std_mm = 100.0;
  const CalibrateOutput out = CalibrateSmall(qa);
  ASSERT_TRUE(out.result.report.has_value());
  EXPECT_FALSE(out.result.report->qa.pass);
  EXPECT_FALSE(out.result.report->next_views.present);
  EXPECT_THAT(ResultToYaml(out.result), Not(HasSubstr("next_views")));
  EXPECT_THAT(RenderReportHtml(out.result),
              HasSubstr("the QA verdict does not fail on a standard"));
}

}  // namespace
}  // namespace handeye
