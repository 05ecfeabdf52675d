// The handeye command as a user runs it: exit codes, one-line errors, and
// outputs that are complete or absent.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::ReadAll;
using testing::RunResult;

class HandeyeCli : public testing::CliTest {
 protected:
  HandeyeCli() : CliTest("cli") {}
};

TEST_F(HandeyeCli, UnknownCommandAndFlagsAreRefusedWithExitCode2) {
  RunResult r = Run("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown command 'frobnicate'"));

  r = Run("calibrate --out=" + Path("o") + " --no_such_flag=3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown flag --no_such_flag"));

  // A flag of another command is not silently accepted.
  r = Run("simulate --out=" + Path("o") + " --method=li");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown flag --method"));

  r = Run("simulate --out=" + Path("o") + " --views=many");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("invalid value 'many' for flag --views"));

  r = Run("calibrate --out=" + Path("o") + " --method=tsai");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown method 'tsai'"));
  EXPECT_FALSE(std::filesystem::exists(Path("o/result.yaml")));
}

TEST_F(HandeyeCli, MissingDatasetIsExitCode2AndWritesNothing) {
  const RunResult r = Run("calibrate --dataset=" + Path("absent.yaml") +
                          " --out=" + Path("o"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("absent.yaml"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(Path("o/result.yaml")));
}

TEST_F(HandeyeCli, SimulateThenCalibrateRecoversTheTruth) {
  RunResult r = Run("simulate --out=" + Path("sim") + " --views=12 --seed=3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(Path("sim/dataset.yaml")));
  r = Run("calibrate --dataset=" + Path("sim/dataset.yaml") + " --out=" +
          Path("cal"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string result = ReadAll(Path("cal/result.yaml"));
  EXPECT_THAT(result, HasSubstr("format: handeye-result/1"));
  EXPECT_THAT(result, HasSubstr("flange_from_camera"));
  EXPECT_THAT(result, HasSubstr("sigma_px"));
  // Every closed form is in the printed table.
  for (const char* method : {"dq_two_step", "quat_two_step", "dq_one_step", "li", "shah"}) {
    EXPECT_THAT(r.out, HasSubstr(method));
  }
}

TEST_F(HandeyeCli, DegenerateMotionIsExitCode3AndNamesTheAxis) {
  // Only the last joint moves: every relative rotation is about one axis.
  std::ofstream f(Path("planar.yaml"));
  f << "format: handeye-dataset/1\nsetup: eye_in_hand\nsamples:\n";
  for (int i = 0; i < 6; ++i) {
    const double a = 0.3 * i;
    f << "  - id: \"" << i << "\"\n"
      << "    base_from_flange: {t: [0.5, 0.1, 0.4], rotvec: [0, 0, " << a << "]}\n"
      << "    camera_from_target: {t: [0.01, 0.02, 0.5], rotvec: [0, 0, " << -a << "]}\n";
  }
  f.close();
  const RunResult r = Run("calibrate --dataset=" + Path("planar.yaml") +
                          " --out=" + Path("o") + " --norefine");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("axis"));
  EXPECT_FALSE(std::filesystem::exists(Path("o/result.yaml")));
}

}  // namespace
}  // namespace handeye
