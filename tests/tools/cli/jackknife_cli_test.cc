// The reported std against the leave-one-view-out (jackknife) scatter, end
// to end on one camera, as a user runs it: `handeye simulate` (30 views of
// corners, 0.3 px), `handeye calibrate` (leave-one-out on, the default),
// then result.yaml's `std` and `jackknife_std` of the 12 components of the
// two unknowns. Over n views the jackknife variance scatters about the true
// variance as chi2(n - 1) / (n - 1) does, so std / jackknife_std lies in
// the square root of that window's inverse (the 12 components sharing the
// false-alarm rate): about [0.66, 1.8] for n = 30, outside which a std 2x
// too large or too small falls.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "io/formats/result_io.h"
#include "tests/stat_windows.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

class JackknifeCli : public testing::CliTest {
 protected:
  JackknifeCli() : CliTest("jackknife_cli") {}
};

TEST_F(JackknifeCli, ReportedStdMatchesTheLeaveOneOutScatter) {
  constexpr int kViews = 30;
  testing::RunResult r =
      Run("simulate --views=" + std::to_string(kViews) +
          " --pixel_noise=0.3 --seed=17 --out=" + Path("sim"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = Run("calibrate --dataset=" + Path("sim/dataset.yaml") +
          " --robot_noise=none --out=" + Path("cal"));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(ReadResult(Path("cal/result.yaml"), &result, nullptr, &error))
      << error;
  ASSERT_TRUE(result.uncertainty.has_value());
  int used = 0;
  for (const ResultSampleResidual& s : result.residuals.samples) {
    used += s.status == "used";
  }
  ASSERT_GE(used, kViews - 2);
  const double alpha = testing::kFalseAlarmRate / 12;
  const testing::Window ratio = {
      std::sqrt((used - 1) /
                testing::ChiSquareQuantile(1 - 0.5 * alpha, used - 1)),
      std::sqrt((used - 1) / testing::ChiSquareQuantile(0.5 * alpha, used - 1))};
  int compared = 0;
  for (const ResultParameter& p : result.uncertainty->parameters) {
    if (p.unit != "deg" && p.unit != "mm") continue;
    ASSERT_TRUE(p.jackknife_std.has_value()) << p.name;
    ASSERT_GT(*p.jackknife_std, 0.0) << p.name;
    EXPECT_TRUE(ratio.Contains(p.stddev / *p.jackknife_std))
        << p.name << ": std " << p.stddev << " / jackknife "
        << *p.jackknife_std << " = " << p.stddev / *p.jackknife_std
        << " not in " << ratio;
    ++compared;
  }
  EXPECT_EQ(compared, 12);
}

}  // namespace
}  // namespace handeye
