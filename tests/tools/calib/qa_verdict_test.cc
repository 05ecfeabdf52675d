// The QA verdict (tools/calib/qa_verdict.h): each check failing on its own,
// values exactly at the limit, units of the uncertainty rows, and the checks
// that cannot be evaluated.
#include "tools/calib/qa_verdict.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace handeye {
namespace {

using ::testing::HasSubstr;

// An eye-in-hand result with 0.5 px RMS over 40 corners and every std row
// of both unknowns at 0.01 deg and 0.1 mm.
CalibrationResult GoodResult() {
  CalibrationResult r;
  r.setup = Setup::kEyeInHand;
  r.residuals.rms_px = 0.5;
  r.residuals.samples = {{"a", 0.5, 20, "used", ""}, {"b", 0.5, 20, "used", ""}};
  r.refined = RefinedSolution();
  Uncertainty u;
  for (const char* frame : {"flange_from_camera", "base_from_target"}) {
    for (const char* axis : {"x", "y", "z"}) {
      u.parameters.push_back(
          {std::string(frame) + ".r" + axis, 0.0, 0.01, "deg"});
      u.parameters.push_back(
          {std::string(frame) + ".t" + axis, 0.0, 0.1, "mm"});
    }
  }
  r.uncertainty = u;
  return r;
}

ResultParameter& Row(CalibrationResult* r, const std::string& name) {
  for (ResultParameter& p : r->uncertainty->parameters) {
    if (p.name == name) return p;
  }
  ADD_FAILURE() << name;
  return r->uncertainty->parameters.front();
}

const QaCheck& Check(const QaVerdict& qa, const std::string& name) {
  for (const QaCheck& c : qa.checks) {
    if (c.name == name) return c;
  }
  ADD_FAILURE() << name;
  return qa.checks.front();
}

TEST(QaVerdict, GoodResultPassesAllThree) {
  const QaVerdict qa = EvaluateQa(GoodResult(), QaLimits());
  EXPECT_TRUE(qa.pass);
  ASSERT_EQ(qa.checks.size(), 3u);
  EXPECT_EQ(qa.summary, "PASS: 3 of 3 checks pass");
  EXPECT_DOUBLE_EQ(Check(qa, "largest rotation std").value, 0.01);
  EXPECT_DOUBLE_EQ(Check(qa, "largest translation std").value, 0.1);
}

TEST(QaVerdict, RotationStdOfEitherUnknownFails) {
  CalibrationResult r = GoodResult();
  Row(&r, "base_from_target.ry").stddev = 0.25;
  const QaVerdict qa = EvaluateQa(r, QaLimits());
  EXPECT_FALSE(qa.pass);
  EXPECT_FALSE(Check(qa, "largest rotation std").pass);
  EXPECT_DOUBLE_EQ(Check(qa, "largest rotation std").value, 0.25);
  EXPECT_TRUE(Check(qa, "largest translation std").pass);
  EXPECT_EQ(qa.summary,
            "FAIL: 2 of 3 checks pass (largest rotation std 0.25 deg > 0.1 "
            "deg)");
}

TEST(QaVerdict, TranslationStdFails) {
  CalibrationResult r = GoodResult();
  Row(&r, "flange_from_camera.tz").stddev = 1.5;
  const QaVerdict qa = EvaluateQa(r, QaLimits());
  EXPECT_FALSE(qa.pass);
  EXPECT_TRUE(Check(qa, "largest rotation std").pass);
  EXPECT_FALSE(Check(qa, "largest translation std").pass);
  EXPECT_THAT(qa.summary, HasSubstr("largest translation std 1.5 mm > 1 mm"));
}

TEST(QaVerdict, ValuesExactlyAtTheLimitPass) {
  CalibrationResult r = GoodResult();
  r.residuals.rms_px = 0.75;
  Row(&r, "flange_from_camera.rx").stddev = 0.125;
  Row(&r, "base_from_target.tx").stddev = 2.5;
  QaLimits limits;
  limits.max_rms_px = 0.75;
  limits.max_rotation_std_deg = 0.125;
  limits.max_translation_std_mm = 2.5;
  EXPECT_TRUE(EvaluateQa(r, limits).pass);
  limits.max_rms_px = std::nextafter(0.75, 0.0);
  const QaVerdict qa = EvaluateQa(r, limits);
  EXPECT_FALSE(Check(qa, "reprojection RMS").pass);
  EXPECT_TRUE(Check(qa, "largest rotation std").pass);
}

TEST(QaVerdict, RadiansAndMetresAreConvertedNotTakenAsDegreesAndMm) {
  CalibrationResult r = GoodResult();
  // 0.01 rad = 0.573 deg: over the 0.1 deg limit although 0.01 < 0.1.
  ResultParameter& rotation = Row(&r, "flange_from_camera.rz");
  rotation.stddev = 0.01;
  rotation.unit = "rad";
  // 0.0005 m = 0.5 mm: within 1 mm; 0.002 m = 2 mm is not.
  ResultParameter& translation = Row(&r, "base_from_target.ty");
  translation.stddev = 0.0005;
  translation.unit = "m";
  QaVerdict qa = EvaluateQa(r, QaLimits());
  EXPECT_FALSE(Check(qa, "largest rotation std").pass);
  EXPECT_NEAR(Check(qa, "largest rotation std").value, 0.01 * 180.0 / M_PI,
              1e-12);
  EXPECT_TRUE(Check(qa, "largest translation std").pass);
  EXPECT_NEAR(Check(qa, "largest translation std").value, 0.5, 1e-12);
  Row(&r, "base_from_target.ty").stddev = 0.002;
  qa = EvaluateQa(r, QaLimits());
  EXPECT_FALSE(Check(qa, "largest translation std").pass);
  EXPECT_NEAR(Check(qa, "largest translation std").value, 2.0, 1e-12);
}

TEST(QaVerdict, UnknownUnitIsNotAvailable) {
  CalibrationResult r = GoodResult();
  Row(&r, "base_from_target.rx").unit = "grad";
  const QaVerdict qa = EvaluateQa(r, QaLimits());
  const QaCheck& c = Check(qa, "largest rotation std");
  EXPECT_FALSE(c.pass);
  EXPECT_TRUE(std::isnan(c.value));
  EXPECT_THAT(c.note, HasSubstr("base_from_target.rx"));
  EXPECT_THAT(qa.summary, HasSubstr("largest rotation std not available"));
}

TEST(QaVerdict, WithoutCovarianceTheStdChecksAreNotAvailable) {
  CalibrationResult r = GoodResult();
  r.uncertainty.reset();
  QaVerdict qa = EvaluateQa(r, QaLimits());
  EXPECT_FALSE(qa.pass);
  EXPECT_TRUE(Check(qa, "reprojection RMS").pass);
  EXPECT_TRUE(std::isnan(Check(qa, "largest rotation std").value));
  EXPECT_EQ(Check(qa, "largest rotation std").note,
            "no covariance: the refinement could not compute it");
  r.refined.reset();
  qa = EvaluateQa(r, QaLimits());
  EXPECT_EQ(Check(qa, "largest translation std").note,
            "no covariance: refinement off");
  EXPECT_EQ(qa.summary,
            "FAIL: 1 of 3 checks pass (largest rotation std not available "
            "(no covariance: refinement off); largest translation std not "
            "available (no covariance: refinement off))");
}

TEST(QaVerdict, NoCornersMakesTheRmsCheckNotAvailable) {
  CalibrationResult r = GoodResult();
  for (ResultSampleResidual& s : r.residuals.samples) s.corners = 0;
  r.residuals.rms_px = 0.0;
  const QaVerdict qa = EvaluateQa(r, QaLimits());
  const QaCheck& c = Check(qa, "reprojection RMS");
  EXPECT_FALSE(c.pass);
  EXPECT_TRUE(std::isnan(c.value));
}

TEST(QaVerdict, EyeToHandReadsItsOwnFrameNames) {
  CalibrationResult r = GoodResult();
  r.setup = Setup::kEyeToHand;
  // The eye-in-hand rows do not count for an eye-to-hand result.
  const QaVerdict qa = EvaluateQa(r, QaLimits());
  EXPECT_FALSE(Check(qa, "largest rotation std").pass);
  EXPECT_TRUE(std::isnan(Check(qa, "largest rotation std").value));
}

}  // namespace
}  // namespace handeye
