// calibrate names the fix: a spoiled simulated dataset (each spoiling
// applied here, so the right fix is known) is refused with code 3 and the
// fix in the file's terms; clean Monte-Carlo sets in both setups are
// calibrated without a refusal and without a plausibility check failing.
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/sim/synthetic_scene.h"
#include "tools/calib/calibrate.h"
#include "tools/calib/plausibility.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;

Dataset Scene(Setup setup, bool joints, uint64_t seed,
              double pose_noise_deg = 0.0, double pose_noise_mm = 0.0) {
  SceneOptions options;
  options.setup = setup;
  options.views = 15;
  options.use_joints = joints;
  options.pose_noise_rotation = pose_noise_deg * M_PI / 180.0;
  options.pose_noise_translation = pose_noise_mm * 1e-3;
  options.seed = seed;
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SynthesizeScene(options, &dataset, nullptr, &error)) << error;
  return dataset;
}

CalibrateOptions Options() {
  CalibrateOptions options;
  options.leave_one_out = false;
  return options;
}

// The refusal of a spoiled dataset: false, exit code 3, the words given.
void ExpectRefused(const Dataset& dataset,
                   const std::vector<std::string>& words) {
  CalibrateOutput out;
  std::string error;
  EXPECT_FALSE(Calibrate(Options(), dataset, &out, &error));
  EXPECT_EQ(out.status, CalibrateStatus::kUndetermined) << error;
  for (const std::string& w : words) EXPECT_THAT(error, HasSubstr(w));
}

TEST(CalibrateConventionsTest, SpoiledDatasetsAreRefusedWithTheFix) {
  for (handeye::Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    SCOPED_TRACE(SetupName(setup));
    const Dataset clean = Scene(setup, false, 21);
    Dataset inverted = clean;
    for (Sample& s : inverted.samples) {
      s.base_from_flange = s.base_from_flange->Inverse();
    }
    ExpectRefused(inverted, {"flange_from_base", "--robot_pose",
                             "setup: "});
    for (double s : {1000.0, 0.001}) {
      Dataset scaled = clean;
      for (Sample& sample : scaled.samples) {
        sample.base_from_flange->translation *= s;
      }
      ExpectRefused(scaled, {"robot's lengths", s == 1000.0
                                                    ? "multiply them by 0.001"
                                                    : "multiply them by 1000"});
      Dataset target = clean;
      target.target->square *= s;
      ExpectRefused(target, {"target.square"});
    }
  }
}

TEST(CalibrateConventionsTest, CleanSetsRaiseNoAlarm) {
  int runs = 0;
  for (handeye::Setup setup : {Setup::kEyeInHand, Setup::kEyeToHand}) {
    for (uint64_t seed = 1; seed <= 4; ++seed) {
      // Exact robot poses, and poses with 0.05 deg / 0.5 mm of error.
      for (bool noisy : {false, true}) {
        SCOPED_TRACE(std::string(SetupName(setup)) + " seed " +
                     std::to_string(seed) + (noisy ? " noisy" : ""));
        const Dataset d =
            Scene(setup, seed % 2 == 0, seed, noisy ? 0.05 : 0.0,
                  noisy ? 0.5 : 0.0);
        CalibrateOutput out;
        std::string error;
        ASSERT_TRUE(Calibrate(Options(), d, &out, &error)) << error;
        EXPECT_TRUE(out.conventions_fix.empty()) << out.conventions_fix;
        int plausibility = 0;
        for (const QaCheck& c : out.result.report->qa.checks) {
          if (!IsPlausibilityCheck(c.name)) continue;
          ++plausibility;
          EXPECT_TRUE(c.pass) << c.name << " " << c.value;
        }
        EXPECT_GE(plausibility, 2);  // distance from the base, PnP distance
        ++runs;
      }
    }
  }
  EXPECT_EQ(runs, 16);
}

}  // namespace
}  // namespace handeye
