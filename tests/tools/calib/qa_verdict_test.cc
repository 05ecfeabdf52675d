// The QA verdict (tools/calib/qa_verdict.h): each check failing on its own,
// values exactly at the limit, units of the uncertainty rows, and the checks
// that cannot be evaluated.
#include "tools/calib/qa_verdict.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/report/report_html.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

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
  ASSERT_EQ(qa.checks.size(), 8u);
  // Without leave-one-out, pose-only samples or a robot component the
  // sigma, pose and robot checks do not apply.
  EXPECT_EQ(qa.summary, "PASS: 3 of 3 checks pass, 5 n/a");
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
            "FAIL: 2 of 3 checks pass, 5 n/a (largest rotation std 0.25 deg > "
            "0.1 deg); cause: the data");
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
            "FAIL: 1 of 3 checks pass, 5 n/a (largest rotation std not "
            "available (no covariance: refinement off); largest translation "
            "std not available (no covariance: refinement off)); cause: the "
            "data");
}

TEST(QaVerdict, NoCornersMakesTheRmsCheckNotAvailable) {
  CalibrationResult r = GoodResult();
  for (ResultSampleResidual& s : r.residuals.samples) s.corners = 0;
  r.residuals.rms_px = 0.0;
  const QaVerdict qa = EvaluateQa(r, QaLimits());
  const QaCheck& c = Check(qa, "reprojection RMS");
  // Pose-only samples: the check does not apply, it is not a failure.
  EXPECT_FALSE(c.applies);
  EXPECT_TRUE(c.pass);
  EXPECT_TRUE(std::isnan(c.value));
  EXPECT_THAT(c.note, HasSubstr("no corners"));
  EXPECT_TRUE(qa.pass);
  EXPECT_EQ(qa.summary, "PASS: 2 of 2 checks pass, 6 n/a");
}

// Gives every uncertainty row the jackknife scatter std / ratio, so that
// std / jackknife = ratio on every row.
void SetJackknife(CalibrationResult* r, double ratio) {
  for (ResultParameter& p : r->uncertainty->parameters) {
    p.jackknife_std = p.stddev / ratio;
  }
}

TEST(QaVerdict, SigmaAgreeingWithTheLeaveOneOutScatterPasses) {
  CalibrationResult r = GoodResult();
  SetJackknife(&r, 1.0);
  const QaVerdict qa = EvaluateQa(r, QaLimits());
  const QaCheck& c = Check(qa, "sigma vs leave-one-out scatter");
  EXPECT_TRUE(c.applies);
  EXPECT_TRUE(c.pass);
  EXPECT_NEAR(c.value, 1.0, 1e-12);
  EXPECT_EQ(qa.summary, "PASS: 4 of 4 checks pass, 4 n/a");
}

TEST(QaVerdict, SigmaMoreThanTwiceTooSmallFailsAtThatComponent) {
  CalibrationResult r = GoodResult();
  SetJackknife(&r, 1.0);
  // 0.01 deg reported, 0.03 deg scatter: a third.
  Row(&r, "base_from_target.rz").jackknife_std = 0.03;
  QaVerdict qa = EvaluateQa(r, QaLimits());
  const QaCheck& c = Check(qa, "sigma vs leave-one-out scatter");
  EXPECT_FALSE(c.pass);
  EXPECT_NEAR(c.value, 1.0 / 3.0, 1e-12);
  EXPECT_EQ(c.limit, 0.5);
  EXPECT_THAT(c.note, HasSubstr("base_from_target.rz"));
  EXPECT_FALSE(qa.pass);
  EXPECT_THAT(qa.summary,
              HasSubstr("sigma vs leave-one-out scatter 0.333 < 0.5"));
  // The factor is the limit's: at 0.3 a third passes.
  QaLimits lenient;
  lenient.min_sigma_ratio = 0.3;
  qa = EvaluateQa(r, lenient);
  EXPECT_TRUE(Check(qa, "sigma vs leave-one-out scatter").pass);
  EXPECT_TRUE(qa.pass);
  // Exactly at the limit passes; a translation row counts as well.
  SetJackknife(&r, 1.0);
  Row(&r, "flange_from_camera.ty").jackknife_std = 0.2;  // 0.1 / 0.2
  qa = EvaluateQa(r, QaLimits());
  EXPECT_TRUE(Check(qa, "sigma vs leave-one-out scatter").pass);
  Row(&r, "flange_from_camera.ty").jackknife_std = 0.2001;
  qa = EvaluateQa(r, QaLimits());
  EXPECT_FALSE(Check(qa, "sigma vs leave-one-out scatter").pass);
}

TEST(QaVerdict, SigmaCheckIsNotApplicableWithoutLeaveOneOut) {
  CalibrationResult r = GoodResult();
  QaVerdict qa = EvaluateQa(r, QaLimits());
  const QaCheck& c = Check(qa, "sigma vs leave-one-out scatter");
  EXPECT_FALSE(c.applies);
  EXPECT_TRUE(c.pass);
  EXPECT_THAT(c.note, HasSubstr("leave-one-out did not run"));
  // One of the 12 rows without its scatter: still n/a, not a partial check.
  SetJackknife(&r, 1.0);
  Row(&r, "flange_from_camera.rx").jackknife_std.reset();
  qa = EvaluateQa(r, QaLimits());
  EXPECT_FALSE(Check(qa, "sigma vs leave-one-out scatter").applies);
  EXPECT_TRUE(qa.pass);
}

TEST(QaVerdict, EyeToHandReadsItsOwnFrameNames) {
  CalibrationResult r = GoodResult();
  r.setup = Setup::kEyeToHand;
  // The eye-in-hand rows do not count for an eye-to-hand result.
  const QaVerdict qa = EvaluateQa(r, QaLimits());
  EXPECT_FALSE(Check(qa, "largest rotation std").pass);
  EXPECT_TRUE(std::isnan(Check(qa, "largest rotation std").value));
}

// Pose-only samples: the RMS over the used ones of rot_deg and trans_mm
// (rejected pairs do not count) against the limits; the camera is the cause.
TEST(QaVerdict, PoseResidualChecksOnPoseOnlySamples) {
  CalibrationResult r = GoodResult();
  r.residuals.samples.clear();
  for (const double rot : {0.3, 0.4}) {  // RMS sqrt((0.09 + 0.16) / 2)
    ResultSampleResidual s;
    s.id = "p";
    s.pose = true;
    s.rot_deg = rot;
    s.trans_mm = 3.0;
    r.residuals.samples.push_back(s);
  }
  ResultSampleResidual outlier;
  outlier.id = "x";
  outlier.pose = true;
  outlier.rot_deg = 20.0;
  outlier.trans_mm = 300.0;
  outlier.status = "rejected";
  r.residuals.samples.push_back(outlier);
  QaVerdict qa = EvaluateQa(r, QaLimits());
  const QaCheck& rot = Check(qa, "pose residual rotation RMS");
  EXPECT_TRUE(rot.applies);
  EXPECT_NEAR(rot.value, std::sqrt(0.125), 1e-12);
  EXPECT_TRUE(rot.pass);
  EXPECT_NEAR(Check(qa, "pose residual translation RMS").value, 3.0, 1e-12);
  EXPECT_FALSE(Check(qa, "reprojection RMS").applies);
  EXPECT_TRUE(qa.pass);
  QaLimits tight;
  tight.max_pose_translation_mm = 2.0;
  qa = EvaluateQa(r, tight);
  EXPECT_FALSE(Check(qa, "pose residual translation RMS").pass);
  EXPECT_FALSE(qa.pass);
  EXPECT_THAT(qa.summary, HasSubstr("; cause: the camera"));
}

// An estimated robot component against its limits: the robot is the cause;
// a component fixed by a flag is not checked.
TEST(QaVerdict, RobotErrorChecksNameTheRobot) {
  CalibrationResult r = GoodResult();
  NoiseModelInfo noise;
  noise.model = "pose";
  noise.chosen_by = "test";
  noise.components = {{"pixel", 0.3, 0.01, "px", true},
                      {"robot.rotation", 0.8, 0.1, "deg", true},
                      {"robot.translation", 3.0, 0.4, "mm", true}};
  r.noise = noise;
  QaVerdict qa = EvaluateQa(r, QaLimits());
  EXPECT_FALSE(Check(qa, "robot error rotation").pass);
  EXPECT_DOUBLE_EQ(Check(qa, "robot error rotation").value, 0.8);
  EXPECT_TRUE(Check(qa, "robot error translation").pass);
  EXPECT_FALSE(qa.pass);
  EXPECT_THAT(qa.summary, HasSubstr("; cause: the robot"));
  // The camera-model check found the robot error halving with a lens
  // distortion refined: the camera model is named instead of the robot, in
  // the verdict and in the plain sentence.
  {
    CalibrationResult suspect = r;
    suspect.report = ReportData();
    suspect.report->camera.distortion_check = "refit";
    suspect.report->camera.distortion_suspect = true;
    const QaVerdict camera = EvaluateQa(suspect, QaLimits());
    EXPECT_FALSE(camera.pass);
    EXPECT_THAT(camera.summary,
                HasSubstr("; cause: the camera model (no lens distortion)"));
    EXPECT_THAT(camera.summary, Not(HasSubstr("the robot")));
    EXPECT_THAT(RobotErrorSentence(suspect),
                HasSubstr("not the robot, is the likelier cause"));
    EXPECT_THAT(RobotErrorSentence(r),
                HasSubstr("that, not the camera, limits"));
  }
  // With a failing std too, both causes are named.
  Row(&r, "base_from_target.tz").stddev = 2.0;
  qa = EvaluateQa(r, QaLimits());
  EXPECT_THAT(qa.summary, HasSubstr("; cause: the data and the robot"));
  // Fixed by a flag: n/a.
  r.noise->components[1].estimated = false;
  r.noise->components[2].estimated = false;
  qa = EvaluateQa(r, QaLimits());
  EXPECT_FALSE(Check(qa, "robot error rotation").applies);
  // The joints model has its own check.
  r.noise->model = "joints";
  r.noise->components = {{"pixel", 0.3, 0.01, "px", true}};
  for (int j = 1; j <= 6; ++j) {
    r.noise->components.push_back(
        {"robot.joint" + std::to_string(j), 0.05, 0.004, "deg", true});
  }
  qa = EvaluateQa(r, QaLimits());
  EXPECT_TRUE(Check(qa, "robot error joints").pass);
  QaLimits tight;
  tight.max_robot_joint_deg = 0.02;
  qa = EvaluateQa(r, tight);
  EXPECT_FALSE(Check(qa, "robot error joints").pass);
}

// Each of the checks that compare a value with a limit: exactly at the
// limit passes, the next double above fails, and the failure is in the
// summary with the right cause.
TEST(QaVerdict, EveryLimitIsInclusiveAndTheNextValueFails) {
  CalibrationResult r = GoodResult();
  Row(&r, "flange_from_camera.rz").stddev = 0.1;
  Row(&r, "base_from_target.tz").stddev = 1.0;
  EXPECT_TRUE(EvaluateQa(r, QaLimits()).pass);
  Row(&r, "flange_from_camera.rz").stddev = std::nextafter(0.1, 1.0);
  QaVerdict qa = EvaluateQa(r, QaLimits());
  EXPECT_FALSE(Check(qa, "largest rotation std").pass);
  EXPECT_TRUE(Check(qa, "largest translation std").pass);
  EXPECT_THAT(qa.summary, HasSubstr("largest rotation std 0.1 deg > 0.1 deg"));
  EXPECT_THAT(qa.summary, HasSubstr("; cause: the data"));
  Row(&r, "flange_from_camera.rz").stddev = 0.1;
  Row(&r, "base_from_target.tz").stddev = std::nextafter(1.0, 2.0);
  qa = EvaluateQa(r, QaLimits());
  EXPECT_TRUE(Check(qa, "largest rotation std").pass);
  EXPECT_FALSE(Check(qa, "largest translation std").pass);

  // The robot's estimated error at its limits (0.5 deg, 5 mm).
  r = GoodResult();
  NoiseModelInfo noise;
  noise.model = "pose";
  noise.components = {{"robot.rotation", 0.5, 0.05, "deg", true},
                      {"robot.translation", 5.0, 0.5, "mm", true}};
  r.noise = noise;
  EXPECT_TRUE(EvaluateQa(r, QaLimits()).pass);
  r.noise->components[1].sigma = std::nextafter(5.0, 6.0);
  qa = EvaluateQa(r, QaLimits());
  EXPECT_TRUE(Check(qa, "robot error rotation").pass);
  EXPECT_FALSE(Check(qa, "robot error translation").pass);
  EXPECT_THAT(qa.summary, HasSubstr("; cause: the robot"));

  // A pose-only sample's residual at the limits (0.5 deg, 5 mm).
  r = GoodResult();
  r.residuals.samples.clear();
  ResultSampleResidual pose;
  pose.id = "p";
  pose.pose = true;
  pose.rot_deg = 0.5;
  pose.trans_mm = 5.0;
  r.residuals.samples = {pose, pose};
  EXPECT_TRUE(EvaluateQa(r, QaLimits()).pass);
  r.residuals.samples[1].rot_deg = 0.51;
  qa = EvaluateQa(r, QaLimits());
  EXPECT_FALSE(Check(qa, "pose residual rotation RMS").pass);
  EXPECT_TRUE(Check(qa, "pose residual translation RMS").pass);
}

// A robot sigma given in radians or metres is converted before the
// comparison: 0.01 rad (0.57 deg) fails the 0.5 deg limit although
// 0.01 < 0.5, and 0.004 m is 4 mm. A unit the verdict does not know is
// "not available" (a failure), never n/a or a pass.
TEST(QaVerdict, RobotSigmaInRadiansIsNotTakenAsDegrees) {
  CalibrationResult r = GoodResult();
  NoiseModelInfo noise;
  noise.model = "pose";
  noise.components = {{"robot.rotation", 0.01, 0.001, "rad", true},
                      {"robot.translation", 0.004, 0.0005, "m", true}};
  r.noise = noise;
  QaVerdict qa = EvaluateQa(r, QaLimits());
  const QaCheck& rotation = Check(qa, "robot error rotation");
  EXPECT_TRUE(rotation.applies);
  EXPECT_FALSE(rotation.pass);
  EXPECT_NEAR(rotation.value, 0.01 * 180.0 / M_PI, 1e-12);
  EXPECT_TRUE(Check(qa, "robot error translation").pass);
  EXPECT_NEAR(Check(qa, "robot error translation").value, 4.0, 1e-12);
  EXPECT_FALSE(qa.pass);

  r.noise->components[0] = {"robot.rotation", 0.2, 0.01, "grad", true};
  qa = EvaluateQa(r, QaLimits());
  const QaCheck& unknown = Check(qa, "robot error rotation");
  EXPECT_TRUE(unknown.applies);
  EXPECT_FALSE(unknown.pass);
  EXPECT_THAT(unknown.note, HasSubstr("robot.rotation in 'grad'"));
  EXPECT_FALSE(qa.pass);

  // Joints: the largest revolute joint in deg; a joint in rad converted;
  // a prismatic joint (mm) is not compared with the angle limit.
  r.noise->model = "joints";
  r.noise->components = {{"robot.joint1", 50.0, 1.0, "mm", true},
                         {"robot.joint2", 0.05, 0.004, "deg", true},
                         {"robot.joint3", 0.002, 0.0001, "rad", true}};
  qa = EvaluateQa(r, QaLimits());
  EXPECT_NEAR(Check(qa, "robot error joints").value, 0.002 * 180.0 / M_PI,
              1e-12);
  EXPECT_FALSE(Check(qa, "robot error joints").pass);  // 0.115 > 0.1 deg
  r.noise->components[2].sigma = 0.001;               // 0.057 deg
  qa = EvaluateQa(r, QaLimits());
  EXPECT_NEAR(Check(qa, "robot error joints").value, 0.001 * 180.0 / M_PI,
              1e-12);
  EXPECT_TRUE(Check(qa, "robot error joints").pass);
}

// Every check that does not apply is n/a (not counted, not a failure),
// and a result with nothing but n/a besides the applicable ones passes;
// the count in the summary is of the applicable checks.
TEST(QaVerdict, NotApplicableChecksAreNeitherPassesNorFailures) {
  CalibrationResult r = GoodResult();
  QaVerdict qa = EvaluateQa(r, QaLimits());
  int not_applicable = 0;
  for (const QaCheck& c : qa.checks) {
    if (c.applies) continue;
    ++not_applicable;
    EXPECT_TRUE(c.pass) << c.name;
    EXPECT_TRUE(std::isnan(c.value)) << c.name;
    EXPECT_FALSE(c.note.empty()) << c.name;
  }
  // The sigma ratio, two pose-residual and two robot checks.
  EXPECT_EQ(not_applicable, 5);
  // A failing check that does not apply cannot fail the verdict: a robot
  // component over its limit but fixed by a flag.
  NoiseModelInfo noise;
  noise.model = "pose";
  noise.components = {{"robot.rotation", 5.0, 0.0, "deg", false},
                      {"robot.translation", 50.0, 0.0, "mm", false}};
  r.noise = noise;
  qa = EvaluateQa(r, QaLimits());
  EXPECT_FALSE(Check(qa, "robot error rotation").applies);
  EXPECT_TRUE(qa.pass) << qa.summary;
  // But a check that applies and cannot be evaluated fails.
  r.uncertainty.reset();
  qa = EvaluateQa(r, QaLimits());
  EXPECT_TRUE(Check(qa, "largest rotation std").applies);
  EXPECT_FALSE(qa.pass);
}

}  // namespace
}  // namespace handeye
