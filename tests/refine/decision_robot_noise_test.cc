// The two decisions of robot_noise auto (refine/noise_model.h) at their
// boundary: the score screen (pixel-only model kept when S <= 4) and the
// likelihood-ratio test (robot model kept when -2 log(L_none / L_model) >
// 9.55). The thresholds are derived here from what they stand for, not read
// from the header, so that a threshold moved in the header is seen:
//   * the screen keeps the pixel-only model when every z_k <= 2: S <= 2^2;
//   * the likelihood ratio's null distribution at the boundary is
//     1/2 chi2_0 + 1/2 chi2_1 (one component, joints), its 1e-3 false-alarm
//     point x has P(chi2_1 > x) = 2e-3: x = 9.5495.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "refine/refinement.h"
#include "tests/refine/refine_test_util.h"
#include "tests/stat_windows.h"

namespace handeye {
namespace {

using testing::AddPixelNoise;
using testing::Gaussian;
using testing::PerturbedStart;
using testing::UnderSanitizer;

constexpr double kDeg = M_PI / 180.0;

double ScoreLimit() { return 2.0 * 2.0; }
double LrLimit() {
  return testing::ChiSquareQuantile(1.0 - 2.0 * testing::kFalseAlarmRate, 1);
}
// A statistic within this of a threshold is not judged (the header rounds
// 9.5495 to 9.55).
constexpr double kRoundOff = 0.01;

// Whether robot_noise auto fitted the robot model (the likelihood ratio was
// formed or the fit was tried), from the reason it gives.
bool Fitted(const RefineSummary& s) {
  return s.noise_reason.find("score statistic") == std::string::npos;
}

// One trial: the 20-view scene with 0.3 px corners and joint noise
// `joint_sigma_rad` on every reported joint.
void RunTrial(const Dataset& truth_dataset, const SceneTruth& truth,
              double joint_sigma_rad, const RefineOptions& options,
              RefineSummary* summary) {
  Dataset dataset = truth_dataset;
  AddPixelNoise(0.3, &dataset);
  for (Sample& s : dataset.samples) {
    for (double& q : *s.joints) q += Gaussian(joint_sigma_rad);
  }
  RefineResult result;
  ASSERT_TRUE(Refine(dataset, PerturbedStart(truth, 0.5 * kDeg, 0.005),
                     options, &result, summary))
      << summary->message;
}

// Joint noise swept through the detection limit (0.0008 .. 0.0022 deg at
// 0.3 px, 20 views: z from about 1 to about 5), so that runs fall on both
// sides of each threshold and of its double and half: every run must
// decide as the thresholds above say. A screen at 2 or 8 (or 40) decides
// differently on a run with S in (2, 4] or (4, 8]; a likelihood-ratio
// threshold at 4.77 or 19.1 (or 0.955) on a run with the ratio in
// (4.77, 9.55] or (9.55, 19.1]. The sweep must put runs in each of those
// intervals (checked: a sweep that misses one cannot see that mutant).
TEST(RobotNoiseDecisionTest, DecisionsFollowTheThresholdsAcrossTheBoundary) {
  Dataset truth_dataset;
  SceneTruth truth;
  testing::MakeScene(Setup::kEyeInHand, 20, /*use_joints=*/true,
                     &truth_dataset, &truth, /*seed=*/41);
  const int trials = UnderSanitizer() ? 8 : 24;
  int score_below = 0, score_above = 0, lr_below = 0, lr_above = 0;
  int kept_under_40 = 0;
  const double s_limit = ScoreLimit(), lr_limit = LrLimit();
  for (int t = 0; t < trials; ++t) {
    const double level =
        (0.0003 + 0.0008 * t / std::max(1, trials - 1)) * kDeg;
    RefineSummary s;
    RunTrial(truth_dataset, truth, level, RefineOptions(), &s);
    if (HasFatalFailure()) return;
    const double score = s.robot_noise_score, lr = s.robot_noise_lr;
    SCOPED_TRACE("trial " + std::to_string(t) + ": score " +
                 std::to_string(score) + ", lr " + std::to_string(lr) +
                 ", reason: " + s.noise_reason);
    if (std::abs(score - s_limit) < kRoundOff) continue;
    if (score <= s_limit) {
      EXPECT_FALSE(Fitted(s));
      EXPECT_EQ(s.noise_model, RobotNoise::kNone);
      score_below += score > 0.5 * s_limit;
      continue;
    }
    EXPECT_TRUE(Fitted(s));
    score_above += score <= 2.0 * s_limit;
    if (std::abs(lr - lr_limit) < kRoundOff) continue;
    EXPECT_EQ(s.noise_model,
              lr > lr_limit ? RobotNoise::kJoints : RobotNoise::kNone);
    lr_below += lr <= lr_limit && lr > 0.5 * lr_limit;
    lr_above += lr > lr_limit && lr <= 2.0 * lr_limit;
    kept_under_40 += lr > lr_limit && score <= 10.0 * s_limit;
  }
  // The sanitizer pass runs 8 of the sweep's 24 levels: too few to reach
  // every band, so it checks the decisions of the runs it makes only.
  if (UnderSanitizer()) return;
  EXPECT_GE(score_below, 1) << "no run with S in (2, 4]";
  EXPECT_GE(score_above, 1) << "no run with S in (4, 8]";
  EXPECT_GE(lr_below, 1) << "no run with the ratio in (4.77, 9.55]";
  EXPECT_GE(lr_above, 1) << "no run with the ratio in (9.55, 19.1]";
  EXPECT_GE(kept_under_40, 1) << "no robot model kept with S <= 40";
}

// Clean data (no robot noise), the likelihood-ratio test alone
// (robot_noise_screen false): the robot model may be kept in at most a
// 1e-3 fraction of runs. `trials` runs tell 1e-3 from 1e-1: the count's
// 1e-3 window at p = 1e-3 ends at 2, where 0.1 gives at least 3 with
// probability 1 - 2e-3. (Measured: the statistic is negative in all 100
// runs, at most -0.08: the robot model is evaluated at its
// variance-component estimates, not at its maximum likelihood, so the test
// is conservative and the rate is below 1e-3; a threshold moved to 0.955
// or 4.77 does not show here, only in the sweep above.)
TEST(RobotNoiseDecisionTest, CleanDataFalseAlarmRate) {
  Dataset truth_dataset;
  SceneTruth truth;
  testing::MakeScene(Setup::kEyeInHand, 8, /*use_joints=*/true,
                     &truth_dataset, &truth, /*seed=*/43);
  const int trials = UnderSanitizer() ? 30 : 100;
  RefineOptions options;
  options.robot_noise_screen = false;
  int kept = 0, formed = 0;
  for (int t = 0; t < trials; ++t) {
    RefineSummary s;
    RunTrial(truth_dataset, truth, 0.0, options, &s);
    if (HasFatalFailure()) return;
    formed += s.noise_reason.find("-2 log") != std::string::npos;
    kept += s.noise_model == RobotNoise::kJoints;
    EXPECT_EQ(s.noise_model == RobotNoise::kJoints,
              s.robot_noise_lr > LrLimit())
        << s.robot_noise_lr;
  }
  EXPECT_EQ(formed, trials);
  const testing::Window window = testing::BinomialCountWindow(trials, 1e-3);
  EXPECT_TRUE(window.Contains(kept)) << kept << " of " << trials << " "
                                     << window;
}

}  // namespace
}  // namespace handeye
