// Calibrate() on a SCARA (every rotation about the vertical) and --fix:
// the undetermined direction named on every run and held; with the true
// value held the other 11 components' NEES in their chi-square window and
// the value kept exactly; the same on a six-axis set; a wrong held value
// reported; unknown names refused with the valid ones listed.
//
// Each Monte-Carlo run is a fresh noise-free scene (seed) with N(0, 0.3^2)
// pixel noise on top (20 views): the runs are independent draws. The
// default suite runs kFastRuns per case; HANDEYE_LONG_TESTS five times as
// many. Measured (mean NEES of the 11 free pose components, chi2(11) mean
// 11): 12 runs, window [7.08, 16.01]: SCARA eye_in_hand 9.96, eye_to_hand
// 11.97, six-axis 12.89; 60 runs, window [9.12, 13.10]: 10.91, 12.17,
// 12.51. The direction was named on 12/12 and 60/60 runs of each setup.
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/pose_error.h"
#include "core/sim/synthetic_scene.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"
#include "tools/calib/calibrate.h"
#include "tools/calib/calibrate_held.h"
#include "tools/calib/plan.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::AddPixelNoise;
using testing::MeanChiSquareWindow;

constexpr double kPixelNoise = 0.3;
constexpr int kViews = 20;
constexpr int kFastRuns = 12;

int Runs() {
  return testing::UnderSanitizer() ? 4
         : testing::LongTests()    ? 5 * kFastRuns
                                   : kFastRuns;
}

struct Scene {
  Dataset clean;
  SceneTruth truth;
};

Scene MakeScene(Setup setup, bool scara, uint64_t seed) {
  Scene s;
  SceneOptions options;
  options.setup = setup;
  if (scara) options.robot = ScaraRobot();
  options.views = kViews;
  options.pixel_noise = 0.0;
  options.seed = seed;
  std::string error;
  EXPECT_TRUE(SynthesizeScene(options, &s.clean, &s.truth, &error)) << error;
  return s;
}

const char* RobotSide(Setup setup) {
  return setup == Setup::kEyeInHand ? "flange_from_camera" : "flange_from_target";
}
const char* WorldSide(Setup setup) {
  return setup == Setup::kEyeInHand ? "base_from_target" : "base_from_camera";
}

CalibrateOptions Options(const std::string& fix) {
  CalibrateOptions options;
  options.leave_one_out = false;
  std::string error;
  EXPECT_TRUE(ParseHeldValues(fix, &options.refine_options.held_values,
                              &error))
      << error;
  return options;
}

// The 12-vector error and the NEES of the components other than `held`
// (index into the 12 pose coordinates) under the reported covariance.
double NeesWithout(const CalibrateOutput& out, const SceneTruth& truth,
                   int held) {
  const Uncertainty& u = *out.result.uncertainty;
  Eigen::Matrix<double, 12, 1> e;
  e << PoseTangentError(out.result.refined->robot_side, truth.robot_side),
      PoseTangentError(out.result.refined->world_side, truth.world_side);
  std::vector<int> keep;
  for (int k = 0; k < 12; ++k) {
    if (k != held) keep.push_back(k);
  }
  const int n = static_cast<int>(keep.size());
  Eigen::MatrixXd p(n, n);
  Eigen::VectorXd ek(n);
  for (int i = 0; i < n; ++i) {
    ek[i] = e[keep[i]];
    for (int j = 0; j < n; ++j) p(i, j) = u.covariance(keep[i], keep[j]);
  }
  return ek.dot(p.ldlt().solve(ek));
}

class ScaraHeld : public ::testing::TestWithParam<Setup> {};

TEST_P(ScaraHeld, DirectionNamedAndHeldWithoutFix) {
  const handeye::Setup setup = GetParam();
  const Scene s = MakeScene(setup, /*scara=*/true, 7);
  Dataset dataset = s.clean;
  AddPixelNoise(kPixelNoise, &dataset);
  CalibrateOutput out;
  std::string error;
  ASSERT_TRUE(Calibrate(Options(""), dataset, &out, &error)) << error;
  ASSERT_EQ(out.result.unobservable.size(), 1u);
  const ResultUnobservable& u = out.result.unobservable[0];
  const std::string robot_tz = std::string(RobotSide(setup)) + ".tz";
  const std::string world_tz = std::string(WorldSide(setup)) + ".tz";
  EXPECT_THAT(u.direction, HasSubstr(robot_tz));
  EXPECT_THAT(u.direction, HasSubstr(world_tz));
  EXPECT_EQ(u.parameters.size(), 2u);
  EXPECT_EQ(u.fixed, robot_tz);
  EXPECT_EQ(u.source, kFixSourceClosedForm);
  ASSERT_EQ(out.result.fixed.size(), 1u);
  EXPECT_EQ(out.result.fixed[0].name, robot_tz);
  // The value held is the refined value, and the closed form's.
  EXPECT_EQ(out.result.refined->robot_side.translation.z(), u.value);
  EXPECT_NEAR(out.result.closed_form.robot_side.translation.z(), u.value,
              1e-12);
  // The covariance keeps the label with a zero row and column.
  const Uncertainty& unc = *out.result.uncertainty;
  ASSERT_EQ(unc.covariance_labels[5], robot_tz);
  EXPECT_EQ(unc.covariance.row(5).norm(), 0.0);
  EXPECT_EQ(unc.covariance.col(5).norm(), 0.0);
  EXPECT_GT(unc.covariance(11, 11), 0.0);
  // The console and the report say it in one sentence.
  std::string console;
  for (const std::string& line : out.lines) console += line + "\n";
  EXPECT_THAT(console, HasSubstr("Not determined by the data: "));
  EXPECT_THAT(console, HasSubstr("--fix=" + robot_tz + "=<mm>"));
  EXPECT_THAT(out.result.report->motion.advice,
              HasSubstr("Not determined by the data: "));
  // Held, not uncertain: the QA passes on these clean-ish data.
  EXPECT_TRUE(out.result.report->qa.pass) << out.result.report->qa.summary;
}

TEST_P(ScaraHeld, NamedOnEveryRunAndNeesOfTheOther11WithTheTrueValueHeld) {
  const handeye::Setup setup = GetParam();
  const int runs = Runs();
  const std::string robot_tz = std::string(RobotSide(setup)) + ".tz";
  int named = 0;
  double nees_sum = 0.0;
  for (int run = 0; run < runs; ++run) {
    SCOPED_TRACE("run " + std::to_string(run));
    const Scene s = MakeScene(setup, /*scara=*/true, 100 + run);
    Dataset dataset = s.clean;
    AddPixelNoise(kPixelNoise, &dataset);
    std::string error;
    CalibrateOutput free_run;
    ASSERT_TRUE(Calibrate(Options(""), dataset, &free_run, &error)) << error;
    named += free_run.result.unobservable.size() == 1 &&
             free_run.result.unobservable[0].fixed == robot_tz;
    const double truth_mm = s.truth.robot_side.translation.z() * 1e3;
    char fix[128];
    std::snprintf(fix, sizeof(fix), "%s=%.17g", robot_tz.c_str(), truth_mm);
    CalibrateOutput out;
    ASSERT_TRUE(Calibrate(Options(fix), dataset, &out, &error)) << error;
    ASSERT_EQ(out.result.unobservable.size(), 1u);
    EXPECT_EQ(out.result.unobservable[0].source, kFixSourceUser);
    // Kept exactly: the refined value is the held one, bit for bit.
    EXPECT_EQ(out.result.refined->robot_side.translation.z(),
              truth_mm / 1e3);
    nees_sum += NeesWithout(out, s.truth, 5);
  }
  EXPECT_EQ(named, runs) << "the direction was named on " << named << " of "
                         << runs << " runs";
  const testing::Window window = MeanChiSquareWindow(11, runs);
  const double mean = nees_sum / runs;
  EXPECT_TRUE(window.Contains(mean))
      << "mean NEES of 11 " << mean << " over " << runs << " runs, window "
      << window;
  std::printf("  SCARA %s: named %d/%d, mean NEES(11) %.2f over %d runs, "
              "window %s\n",
              setup == Setup::kEyeInHand ? "eye_in_hand" : "eye_to_hand",
              named, runs, mean, runs,
              (std::to_string(window.lo) + ".." + std::to_string(window.hi))
                  .c_str());
}

INSTANTIATE_TEST_SUITE_P(Setups, ScaraHeld,
                         ::testing::Values(Setup::kEyeInHand,
                                           Setup::kEyeToHand),
                         [](const ::testing::TestParamInfo<Setup>& info) {
                           return info.param == Setup::kEyeInHand
                                      ? std::string("EyeInHand")
                                      : std::string("EyeToHand");
                         });

TEST(ScaraPlan, ProposesViewsWithinTheJointLimits) {
  const Scene s = MakeScene(Setup::kEyeInHand, /*scara=*/true, 7);
  Dataset dataset = s.clean;
  AddPixelNoise(kPixelNoise, &dataset);
  CalibrateOutput out;
  std::string error;
  ASSERT_TRUE(Calibrate(Options(""), dataset, &out, &error)) << error;
  PlanProblem problem;
  ASSERT_TRUE(PlanProblemOfCalibration(out.dataset, out.records,
                                       out.refine_result, out.refine_summary,
                                       &problem, &error))
      << error;
  // The held height is known: the current sigmas are finite.
  PlanOptions options;
  options.count = 4;
  EXPECT_TRUE(std::isfinite(
      SigmasOfInformation(problem.information, options).criterion));
  std::vector<Sample> pool;
  std::string how;
  ASSERT_TRUE(SampleCandidates(problem, CandidateSampling(), options, &pool,
                               &how, &error))
      << error;
  ASSERT_FALSE(pool.empty());
  PlanResult plan;
  ASSERT_TRUE(PlanNextViews(problem, pool, options, &plan, &error)) << error;
  ASSERT_EQ(plan.selected.size(), 4u);
  const RobotModel robot = ScaraRobot();
  for (const PlannedView& v : plan.selected) {
    ASSERT_TRUE(v.joints.has_value()) << v.id;
    for (int j = 0; j < robot.NumJoints(); ++j) {
      EXPECT_GE((*v.joints)[j], robot.joints[j].lower) << v.id << " joint " << j;
      EXPECT_LE((*v.joints)[j], robot.joints[j].upper) << v.id << " joint " << j;
    }
    EXPECT_TRUE(std::isfinite(v.sigmas.criterion)) << v.id;
  }
}

TEST(SixAxisHeld, NeesOfTheOther11WithTheTrueHeightHeld) {
  const int runs = Runs();
  double nees_sum = 0.0;
  for (int run = 0; run < runs; ++run) {
    SCOPED_TRACE("run " + std::to_string(run));
    const Scene s = MakeScene(Setup::kEyeInHand, /*scara=*/false, 200 + run);
    Dataset dataset = s.clean;
    AddPixelNoise(kPixelNoise, &dataset);
    const double truth_mm = s.truth.robot_side.translation.z() * 1e3;
    char fix[128];
    std::snprintf(fix, sizeof(fix), "flange_from_camera.tz=%.17g", truth_mm);
    CalibrateOutput out;
    std::string error;
    ASSERT_TRUE(Calibrate(Options(fix), dataset, &out, &error)) << error;
    EXPECT_TRUE(out.result.unobservable.empty());
    ASSERT_EQ(out.result.fixed.size(), 1u);
    EXPECT_EQ(out.result.fixed[0].source, kFixSourceUser);
    EXPECT_EQ(out.result.refined->robot_side.translation.z(),
              truth_mm / 1e3);
    EXPECT_EQ(out.result.uncertainty->covariance.row(5).norm(), 0.0);
    // The true value agrees with the data.
    ASSERT_TRUE(out.refine_summary.held_check.has_value());
    EXPECT_TRUE(out.refine_summary.held_check->consistent)
        << out.refine_summary.held_check->chi2;
    nees_sum += NeesWithout(out, s.truth, 5);
  }
  const testing::Window window = MeanChiSquareWindow(11, runs);
  const double mean = nees_sum / runs;
  EXPECT_TRUE(window.Contains(mean))
      << "mean NEES of 11 " << mean << " over " << runs << " runs, window "
      << window;
  std::printf("  six-axis, tz held at the truth: mean NEES(11) %.2f over %d "
              "runs\n", mean, runs);
}

TEST(SixAxisHeld, AValueTheDataRefuseIsReported) {
  const Scene s = MakeScene(Setup::kEyeInHand, /*scara=*/false, 9);
  Dataset dataset = s.clean;
  AddPixelNoise(kPixelNoise, &dataset);
  // 3 mm off, where the data's sigma on tz is a fraction of a millimetre.
  const double wrong_mm = s.truth.robot_side.translation.z() * 1e3 + 3.0;
  char fix[128];
  std::snprintf(fix, sizeof(fix), "flange_from_camera.tz=%.6f", wrong_mm);
  CalibrateOutput out;
  std::string error;
  ASSERT_TRUE(Calibrate(Options(fix), dataset, &out, &error)) << error;
  ASSERT_TRUE(out.refine_summary.held_check.has_value());
  EXPECT_FALSE(out.refine_summary.held_check->consistent);
  EXPECT_GT(out.refine_summary.held_check->chi2,
            out.refine_summary.held_check->threshold);
  std::string console;
  for (const std::string& line : out.lines) console += line + "\n";
  EXPECT_THAT(console, HasSubstr("The data disagree with the held value of "
                                 "flange_from_camera.tz"));
}

TEST(SixAxisHeld, UnknownAndRotationNamesAreRefused) {
  const Scene s = MakeScene(Setup::kEyeInHand, /*scara=*/false, 9);
  CalibrateOutput out;
  std::string error;
  EXPECT_FALSE(Calibrate(Options("flange_from_camera.tw=1"), s.clean, &out,
                         &error));
  EXPECT_EQ(out.status, CalibrateStatus::kBadInput);
  EXPECT_THAT(error, HasSubstr("unknown parameter 'flange_from_camera.tw'; "
                               "valid names: flange_from_camera.rx, "));
  EXPECT_THAT(error, HasSubstr("base_from_target.tz"));
  EXPECT_EQ(error.find('\n'), std::string::npos);
  EXPECT_FALSE(Calibrate(Options("flange_from_camera.rz=3"), s.clean, &out,
                         &error));
  EXPECT_THAT(error, HasSubstr("a rotation component cannot be held"));
}

TEST(ParseHeldValues, ListsAndRefusals) {
  std::vector<HeldValue> held;
  std::string error;
  ASSERT_TRUE(ParseHeldValues("a.tz=71.2, b.tx=-3", &held, &error)) << error;
  ASSERT_EQ(held.size(), 2u);
  EXPECT_EQ(held[0].name, "a.tz");
  EXPECT_EQ(held[0].human_value, 71.2);
  EXPECT_EQ(held[1].human_value, -3.0);
  EXPECT_TRUE(ParseHeldValues("", &held, &error));
  EXPECT_TRUE(held.empty());
  EXPECT_FALSE(ParseHeldValues("a.tz", &held, &error));
  EXPECT_THAT(error, HasSubstr("is not NAME=VALUE"));
  EXPECT_FALSE(ParseHeldValues("a.tz=abc", &held, &error));
  EXPECT_THAT(error, HasSubstr("is not a finite number"));
  EXPECT_FALSE(ParseHeldValues("a.tz=1,a.tz=2", &held, &error));
  EXPECT_THAT(error, HasSubstr("given twice"));
}

}  // namespace
}  // namespace handeye
