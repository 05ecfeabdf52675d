// result.yaml and report.html as one unit (tools/calib/result_files.h):
// both written, or neither changed, at every step that can fail.
#include "tools/calib/result_files.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/formats/result_io.h"
#include "io/report/report_html.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using internal::ResultFilesFault;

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

class ResultFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("result_files_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ResultFiles, WritesBothFilesInANewDirectory) {
  const CalibrationResult result = SomeResult(0.01);
  std::string yaml, html, error;
  ASSERT_TRUE(WriteResultFiles(result, dir_.string(), &yaml, &html, &error))
      << error;
  EXPECT_EQ(yaml, (dir_ / "result.yaml").string());
  EXPECT_EQ(html, (dir_ / "report.html").string());
  EXPECT_EQ(ReadAll(yaml), ResultToYaml(result));
  EXPECT_EQ(ReadAll(html), RenderReportHtml(result));
  EXPECT_EQ(Names(dir_), (std::vector<std::string>{"report.html",
                                                   "result.yaml"}));
}

TEST_F(ResultFiles, ReplacesAnExistingPair) {
  std::string error;
  ASSERT_TRUE(WriteResultFiles(SomeResult(0.01), dir_.string(), nullptr,
                               nullptr, &error));
  const CalibrationResult second = SomeResult(0.02);
  ASSERT_TRUE(WriteResultFiles(second, dir_.string(), nullptr, nullptr,
                               &error));
  EXPECT_EQ(ReadAll(dir_ / "result.yaml"), ResultToYaml(second));
  EXPECT_EQ(ReadAll(dir_ / "report.html"), RenderReportHtml(second));
  EXPECT_EQ(Names(dir_).size(), 2u);
}

const ResultFilesFault kFaults[] = {
    ResultFilesFault::kWriteResult, ResultFilesFault::kWriteReport,
    ResultFilesFault::kRenameResult, ResultFilesFault::kRenameReport};

TEST_F(ResultFiles, AFailureAtAnyStepLeavesNeitherFile) {
  for (const ResultFilesFault fault : kFaults) {
    fs::remove_all(dir_);
    std::string error;
    EXPECT_FALSE(internal::WriteResultFilesWithFault(
        SomeResult(0.01), dir_.string(), fault, nullptr, nullptr, &error))
        << static_cast<int>(fault);
    EXPECT_FALSE(error.empty());
    EXPECT_TRUE(Names(dir_).empty()) << static_cast<int>(fault);
  }
}

TEST_F(ResultFiles, AFailureAtAnyStepLeavesAnExistingPairUntouched) {
  std::string error;
  const CalibrationResult old_result = SomeResult(0.01);
  ASSERT_TRUE(WriteResultFiles(old_result, dir_.string(), nullptr, nullptr,
                               &error));
  for (const ResultFilesFault fault : kFaults) {
    EXPECT_FALSE(internal::WriteResultFilesWithFault(
        SomeResult(0.02), dir_.string(), fault, nullptr, nullptr, &error));
    EXPECT_EQ(ReadAll(dir_ / "result.yaml"), ResultToYaml(old_result))
        << static_cast<int>(fault);
    EXPECT_EQ(ReadAll(dir_ / "report.html"), RenderReportHtml(old_result))
        << static_cast<int>(fault);
    EXPECT_EQ(Names(dir_), (std::vector<std::string>{"report.html",
                                                     "result.yaml"}));
  }
}

// Real failures, not injected ones. Writing the second file fails: its
// temporary name is taken by a directory. Neither file appears, and the
// first one's temporary file is gone.
TEST_F(ResultFiles, ARealFailureWritingTheReportLeavesNoNewFile) {
  const std::string blocker =
      ".report.html.new." + std::to_string(::getpid());
  fs::create_directories(dir_ / blocker);
  std::ofstream(dir_ / blocker / "x") << "x";
  std::string error;
  EXPECT_FALSE(WriteResultFiles(SomeResult(0.01), dir_.string(), nullptr,
                                nullptr, &error));
  EXPECT_THAT(error, ::testing::HasSubstr("report.html"));
  EXPECT_EQ(Names(dir_), std::vector<std::string>{blocker});
}

// Moving the second file into place fails (report.html is a directory that
// is not empty): the result.yaml already moved is put back as it was, and
// no temporary or backup file is left.
TEST_F(ResultFiles, ARealFailureRenamingTheReportRestoresTheResult) {
  fs::create_directories(dir_ / "report.html");
  std::ofstream(dir_ / "report.html" / "x") << "x";
  std::ofstream(dir_ / "result.yaml") << "old";
  std::string error;
  EXPECT_FALSE(WriteResultFiles(SomeResult(0.01), dir_.string(), nullptr,
                                nullptr, &error));
  EXPECT_THAT(error, ::testing::HasSubstr("report.html"));
  EXPECT_EQ(ReadAll(dir_ / "result.yaml"), "old");
  EXPECT_EQ(Names(dir_), (std::vector<std::string>{"report.html",
                                                   "result.yaml"}));
  fs::remove(dir_ / "result.yaml");
  EXPECT_FALSE(WriteResultFiles(SomeResult(0.01), dir_.string(), nullptr,
                                nullptr, &error));
  EXPECT_EQ(Names(dir_), std::vector<std::string>{"report.html"});
}

TEST_F(ResultFiles, AnOutputPathThatIsAFileIsAnErrorNamingIt) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "file") << "x";
  std::string error;
  EXPECT_FALSE(WriteResultFiles(SomeResult(0.01), (dir_ / "file").string(),
                                nullptr, nullptr, &error));
  EXPECT_THAT(error, ::testing::HasSubstr((dir_ / "file").string()));
}

}  // namespace
}  // namespace handeye
