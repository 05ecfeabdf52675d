// Harness for the tests that run the handeye command as a user runs it: its
// exit code, stdout and stderr, and a scratch directory per test.
// HANDEYE_BINARY, the path of the built command, is a compile definition of
// each test target that includes this header.
#ifndef HANDEYE_TESTS_TOOLS_CLI_CLI_TEST_UTIL_H_
#define HANDEYE_TESTS_TOOLS_CLI_CLI_TEST_UTIL_H_

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#ifndef HANDEYE_BINARY
#error "HANDEYE_BINARY (the path of the handeye command) must be defined"
#endif

namespace handeye {
namespace testing {

struct RunResult {
  int exit_code = -1;  // -1 when the command did not exit normally
  std::string out;
  std::string err;
};

// The whole file, byte for byte; empty when it cannot be read.
inline std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `HANDEYE_BINARY args` through the shell, its stdout and stderr
// captured in files in `dir` (which must exist).
inline RunResult RunHandeye(const std::filesystem::path& dir,
                            const std::string& args) {
  const std::string out = (dir / "stdout.txt").string();
  const std::string err = (dir / "stderr.txt").string();
  const std::string command =
      std::string(HANDEYE_BINARY) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadAll(out);
  r.err = ReadAll(err);
  return r;
}

// A fixture with a fresh directory per test,
// temp_directory_path()/handeye_<suite>_<pid>_<test name>, removed after
// the test, and the command run with its output captured there.
class CliTest : public ::testing::Test {
 protected:
  explicit CliTest(std::string suite) : suite_(std::move(suite)) {}

  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("handeye_" + suite_ + "_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  const std::filesystem::path& dir() const { return dir_; }
  std::string Path(const std::string& name) const {
    return (dir_ / name).string();
  }
  RunResult Run(const std::string& args) const {
    return RunHandeye(dir_, args);
  }

 private:
  std::string suite_;
  std::filesystem::path dir_;
};

}  // namespace testing
}  // namespace handeye

#endif  // HANDEYE_TESTS_TOOLS_CLI_CLI_TEST_UTIL_H_
