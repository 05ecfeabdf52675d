// `handeye report` and the QA side of `handeye calibrate`, run as a user
// runs them: the report rebuilt from result.yaml alone, --qa_strict's exit
// code, and one-line refusals of a missing or corrupt result.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/rigid3.h"
#include "core/rotation.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::ReadAll;
using testing::RunResult;

class ReportCli : public testing::CliTest {
 protected:
  ReportCli() : CliTest("report_cli") {}

  // The built-in simulated dataset, small.
  RunResult Calibrate(const std::string& out, const std::string& flags = "") {
    return Run("calibrate --views=8 --seed=2 --out=" + Path(out) + " " + flags);
  }
};

int Lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST_F(ReportCli, CalibrateWritesBothFilesAndReportRebuildsThePage) {
  RunResult r = Calibrate("cal");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  // The summary: both RMS, the unknowns with their std, the verdict.
  EXPECT_THAT(r.out, HasSubstr("reprojection RMS: closed form (dq_two_step)"));
  EXPECT_THAT(r.out, HasSubstr(", refined "));
  EXPECT_THAT(r.out, HasSubstr("flange_from_camera: t = ["));
  EXPECT_THAT(r.out, HasSubstr(" ± "));
  EXPECT_THAT(r.out, HasSubstr("QA PASS: 7 of 7 checks pass, 4 n/a"));
  const std::string result = ReadAll(Path("cal/result.yaml"));
  EXPECT_THAT(result, HasSubstr("\nreport:\n"));
  EXPECT_THAT(result, HasSubstr("matrix.flange_from_camera"));
  EXPECT_THAT(result, HasSubstr("position_quaternion.base_from_target"));
  const std::string original = ReadAll(Path("cal/report.html"));
  ASSERT_FALSE(original.empty());
  EXPECT_THAT(original, Not(HasSubstr("http://")));
  EXPECT_THAT(original, Not(HasSubstr("https://")));
  EXPECT_THAT(original, Not(HasSubstr("<script src")));

  r = Run("report --result=" + Path("cal/result.yaml") +
          " --out=" + Path("again.html"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The page comes from result.yaml alone: the same page again.
  EXPECT_EQ(ReadAll(Path("again.html")), original);
}

TEST_F(ReportCli, QaStrictWithAnImpossibleThresholdExits4AfterWritingBoth) {
  const RunResult r =
      Calibrate("cal", "--noloo --qa_strict --qa_max_rms_px=0.001");
  EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("QA failed (--qa_strict): FAIL: 5 of 6"));
  EXPECT_THAT(r.err, HasSubstr("reprojection RMS"));
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_TRUE(std::filesystem::exists(Path("cal/result.yaml")));
  EXPECT_TRUE(std::filesystem::exists(Path("cal/report.html")));
  EXPECT_THAT(ReadAll(Path("cal/result.yaml")), HasSubstr("pass: false"));
  // Without --qa_strict the same verdict is reported, not an exit code.
  const RunResult lax = Calibrate("lax", "--noloo --qa_max_rms_px=0.001");
  EXPECT_EQ(lax.exit_code, 0) << lax.err;
  EXPECT_THAT(lax.out, HasSubstr("QA FAIL: 5 of 6 checks pass"));
}

TEST_F(ReportCli, NoLooLeavesLeaveOneOutOut) {
  const RunResult r = Calibrate("cal", "--noloo --norefine");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string result = ReadAll(Path("cal/result.yaml"));
  EXPECT_THAT(result, Not(HasSubstr("leave_one_out:")));
  // Without refinement there is no covariance: the std checks cannot pass.
  EXPECT_THAT(result, HasSubstr("no covariance: refinement off"));
  EXPECT_THAT(r.out, HasSubstr("QA FAIL: 4 of 6 checks pass"));
}

TEST_F(ReportCli, BadQaFlagIsRefused) {
  const RunResult r = Calibrate("cal", "--qa_max_rms_px=-1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("flag --qa_max_rms_px"));
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(Path("cal/result.yaml")));
}

TEST_F(ReportCli, MissingResultIsExitCode2NamingThePath) {
  const RunResult r = Run("report --result=" + Path("absent/result.yaml") +
                          " --out=" + Path("r.html"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(Path("absent/result.yaml")));
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(Path("r.html")));
}

TEST_F(ReportCli, CorruptResultIsExitCode2WithTheLine) {
  std::ofstream(Path("bad.yaml")) << "format: handeye-result/1\nsetup: [\n";
  const RunResult r =
      Run("report --result=" + Path("bad.yaml") + " --out=" + Path("r.html"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(Path("bad.yaml") + ":"));
  EXPECT_THAT(r.err, HasSubstr("YAML syntax error"));
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(Path("r.html")));
}

TEST_F(ReportCli, ResultWithoutAReportSectionStillGivesAPage) {
  ASSERT_EQ(Calibrate("cal", "--noloo").exit_code, 0);
  const std::string full = ReadAll(Path("cal/result.yaml"));
  const size_t at = full.find("\nreport:\n");
  ASSERT_NE(at, std::string::npos);
  std::ofstream(Path("core.yaml")) << full.substr(0, at + 1);
  const RunResult r =
      Run("report --result=" + Path("core.yaml") + " --out=" + Path("r.html"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("no 'report' section"));
  const std::string html = ReadAll(Path("r.html"));
  EXPECT_THAT(html, HasSubstr("flange_from_camera"));
  EXPECT_THAT(html, Not(HasSubstr("https://")));
}

std::string PoseFlow(const Rigid3d& pose) {
  const Eigen::Vector3d r = LogSO3(pose.RotationMatrix());
  std::ostringstream out;
  out.precision(17);
  out << "{t: [" << pose.translation.x() << ", " << pose.translation.y() << ", "
      << pose.translation.z() << "], rotvec: [" << r.x() << ", " << r.y()
      << ", " << r.z() << "]}";
  return out.str();
}

TEST_F(ReportCli, PoorlyExcitedMotionGetsAdviceNamingTheCameraAxis) {
  // Rotations about the flange (= camera) z axis with a little tilt about x
  // and none about y: y is the direction to add.
  const Rigid3d flange_from_camera(Eigen::Quaterniond::Identity(),
                                   Eigen::Vector3d(0.05, -0.02, 0.1));
  const Rigid3d base_from_target(
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())),
      Eigen::Vector3d(0.5, 0.1, -0.3));
  std::ofstream f(Path("weak.yaml"));
  f << "format: handeye-dataset/1\nsetup: eye_in_hand\nsamples:\n";
  for (int i = 0; i < 8; ++i) {
    const Eigen::Matrix3d r =
        (Eigen::AngleAxisd(0.4 * i, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(i % 2 == 0 ? 0.1 : -0.1, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const Rigid3d base_from_flange = Rigid3d::FromRotationTranslation(
        r, Eigen::Vector3d(0.4 + 0.02 * i, 0.1 * (i % 3), 0.5));
    const Rigid3d camera_from_target = flange_from_camera.Inverse() *
                                       base_from_flange.Inverse() *
                                       base_from_target;
    f << "  - id: \"" << i << "\"\n"
      << "    base_from_flange: " << PoseFlow(base_from_flange) << "\n"
      << "    camera_from_target: " << PoseFlow(camera_from_target) << "\n";
  }
  f.close();
  const RunResult r = Run("calibrate --dataset=" + Path("weak.yaml") +
                          " --out=" + Path("cal"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("motion: rotations about the camera's y axis"));
  EXPECT_THAT(ReadAll(Path("cal/result.yaml")),
              HasSubstr("advice: \"rotations about the camera's y axis"));
}

}  // namespace
}  // namespace handeye
