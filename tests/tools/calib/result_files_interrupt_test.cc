// result.yaml and report.html under an interrupted run
// (tools/calib/result_files.h): a child process writes a new pair over an
// old one and is stopped after each step of the writer, by SIGTERM or
// SIGINT (the directory must then hold the old or the new pair and nothing
// else) or by _exit, as SIGKILL would stop it (after RecoverResultFiles the
// old pair or the new one, nothing else).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/formats/result_io.h"
#include "io/report/report_html.h"
#include "tools/calib/result_files.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using internal::ResultFilesStep;

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

CalibrationResult SomeResult(double x) {
  CalibrationResult r;
  r.setup = Setup::kEyeInHand;
  r.dataset_path = "test.yaml";
  r.closed_form.method = "dq_two_step";
  r.closed_form.robot_side.translation = Eigen::Vector3d(x, 0.0, 0.1);
  r.residuals.rms_px = 0.5;
  return r;
}

// What the child does at the step it is told to stop at.
ResultFilesStep g_stop_at;
int g_how = 0;  // 0: _exit, else the signal to raise

void StopHere(ResultFilesStep step) {
  if (step != g_stop_at) return;
  if (g_how == 0) ::_exit(7);
  ::raise(g_how);
}

const ResultFilesStep kSteps[] = {
    ResultFilesStep::kResultTemp, ResultFilesStep::kReportTemp,
    ResultFilesStep::kJournal, ResultFilesStep::kResultRenamed,
    ResultFilesStep::kReportRenamed, ResultFilesStep::kDone};

// After the journal the pair is committed: the new one.
bool Committed(ResultFilesStep step) {
  return step != ResultFilesStep::kResultTemp &&
         step != ResultFilesStep::kReportTemp;
}

class ResultFilesInterrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("result_files_interrupt_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes the old pair, then runs a child that writes the new one and
  // stops at `step` as `how` says; returns the child's wait status.
  int InterruptAt(ResultFilesStep step, int how) {
    fs::remove_all(dir_);
    std::string error;
    EXPECT_TRUE(WriteResultFiles(old_, dir_.string(), nullptr, nullptr,
                                 &error))
        << error;
    const pid_t pid = ::fork();
    if (pid == 0) {
      g_stop_at = step;
      g_how = how;
      internal::SetResultFilesStepHook(&StopHere);
      std::string child_error;
      const bool ok = WriteResultFiles(new_, dir_.string(), nullptr, nullptr,
                                       &child_error);
      ::_exit(ok ? 0 : 1);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    return status;
  }

  // The directory holds exactly the old pair, or exactly the new one.
  void ExpectPair(bool expect_new, const std::string& what) {
    const CalibrationResult& r = expect_new ? new_ : old_;
    EXPECT_EQ(Names(dir_), (std::vector<std::string>{"report.html",
                                                     "result.yaml"}))
        << what;
    EXPECT_EQ(ReadAll(dir_ / "result.yaml"), ResultToYaml(r)) << what;
    EXPECT_EQ(ReadAll(dir_ / "report.html"), RenderReportHtml(r)) << what;
  }

  fs::path dir_;
  const CalibrationResult old_ = SomeResult(0.01);
  const CalibrationResult new_ = SomeResult(0.02);
};

TEST_F(ResultFilesInterrupt, ASignalAtAnyStepLeavesTheOldOrTheNewPair) {
  for (const int signal_number : {SIGTERM, SIGINT}) {
    for (const ResultFilesStep step : kSteps) {
      const std::string what = "signal " + std::to_string(signal_number) +
                               " at step " +
                               std::to_string(static_cast<int>(step));
      const int status = InterruptAt(step, signal_number);
      // The signal ends the child (held back to the end of the renames
      // when it arrives during them), never a normal exit.
      ASSERT_TRUE(WIFSIGNALED(status)) << what;
      EXPECT_EQ(WTERMSIG(status), signal_number) << what;
      ExpectPair(Committed(step), what);
    }
  }
}

TEST_F(ResultFilesInterrupt, AKillAtAnyStepIsRecoveredToTheOldOrTheNewPair) {
  for (const ResultFilesStep step : kSteps) {
    const std::string what =
        "killed at step " + std::to_string(static_cast<int>(step));
    const int status = InterruptAt(step, 0);
    ASSERT_TRUE(WIFEXITED(status)) << what;
    ASSERT_EQ(WEXITSTATUS(status), 7) << what;
    RecoverResultFiles(dir_.string());
    ExpectPair(Committed(step), what);
  }
}

// The next write does the recovery itself: a kill between the two renames,
// then a third pair written over whatever was left.
TEST_F(ResultFilesInterrupt, TheNextWriteRecoversAndReplacesThePair) {
  InterruptAt(ResultFilesStep::kResultRenamed, 0);
  EXPECT_TRUE(fs::exists(dir_ / ".result-pair.journal"));
  const CalibrationResult third = SomeResult(0.03);
  std::string error;
  ASSERT_TRUE(WriteResultFiles(third, dir_.string(), nullptr, nullptr,
                               &error))
      << error;
  EXPECT_EQ(Names(dir_), (std::vector<std::string>{"report.html",
                                                   "result.yaml"}));
  EXPECT_EQ(ReadAll(dir_ / "report.html"), RenderReportHtml(third));
}

}  // namespace
}  // namespace handeye
