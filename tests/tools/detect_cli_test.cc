// handeye detect on a rendered dataset (handeye simulate --render), run as a
// user runs it: corners written, image paths still valid, a view without a
// board kept and reported by id, intrinsics calibrated when missing, and a
// corrupt image refused with its path and nothing written.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "io/dataset_io.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class DetectCli : public ::testing::Test {
 protected:
  static fs::path Root() {
    return fs::temp_directory_path() /
           ("handeye_detect_cli_" + std::to_string(::getpid()));
  }
  // One rendered dataset for the suite; each test works on a copy.
  static void SetUpTestSuite() {
    fs::remove_all(Root());
    fs::create_directories(Root());
    const RunResult r = Run("simulate --out=" + (Root() / "rendered").string() +
                            " --render --views=8 --camera_width=640 "
                            "--camera_height=480 --focal_px=600 --seed=3");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(Root()); }

  void SetUp() override {
    dir_ = Root() / ::testing::UnitTest::GetInstance()
                        ->current_test_info()
                        ->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy(Root() / "rendered", dir_ / "in", fs::copy_options::recursive);
  }

  static RunResult Run(const std::string& args) {
    const fs::path out = Root() / "stdout.txt", err = Root() / "stderr.txt";
    const std::string command = std::string(HANDEYE_BINARY) + " " + args +
                                " >" + out.string() + " 2>" + err.string();
    const int status = std::system(command.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = ReadAll(out);
    r.err = ReadAll(err);
    return r;
  }

  RunResult Detect() {
    return Run("detect --dataset=" + (dir_ / "in" / "dataset.yaml").string() +
               " --out=" + (dir_ / "out").string());
  }

  fs::path dir_;
};

TEST_F(DetectCli, WritesCornersWithImagePathsValidFromTheNewPlace) {
  const RunResult r = Detect();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("target found in 8 of 8 images, 432 corners"));
  Dataset dataset;
  std::string error;
  // The reader checks that every image exists relative to the new file.
  ASSERT_TRUE(ReadDataset((dir_ / "out" / "dataset.yaml").string(), &dataset,
                          nullptr, &error))
      << error;
  ASSERT_EQ(dataset.samples.size(), 8u);
  for (const Sample& s : dataset.samples) {
    EXPECT_EQ(s.corners.size(), 54u) << s.id;
    EXPECT_FALSE(s.image.empty());
    EXPECT_TRUE(fs::exists(ResolveDatasetPath(
        (dir_ / "out" / "dataset.yaml").string(), s.image)));
  }
}

TEST_F(DetectCli, ViewWithoutABoardIsKeptAndReportedById) {
  ASSERT_TRUE(cv::imwrite((dir_ / "in" / "images" / "003.png").string(),
                          cv::Mat(480, 640, CV_8UC1, cv::Scalar(90))));
  const RunResult r = Detect();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("target found in 7 of 8 images"));
  EXPECT_THAT(r.out, HasSubstr("no target in \"003\": no chessboard found in "
                               "images/003.png"));
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(ReadDataset((dir_ / "out" / "dataset.yaml").string(), &dataset,
                          nullptr, &error))
      << error;
  ASSERT_EQ(dataset.samples.size(), 8u);
  EXPECT_EQ(dataset.samples[2].id, "003");
  EXPECT_TRUE(dataset.samples[2].corners.empty());
  EXPECT_EQ(dataset.samples[3].corners.size(), 54u);
}

TEST_F(DetectCli, CalibratesMissingIntrinsics) {
  const fs::path file = dir_ / "in" / "dataset.yaml";
  std::string text = ReadAll(file);
  const size_t at = text.find("  intrinsics: [");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, text.find('\n', at) + 1 - at);
  std::ofstream(file) << text;
  const RunResult r = Detect();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("intrinsics calibrated from the views"));
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(ReadDataset((dir_ / "out" / "dataset.yaml").string(), &dataset,
                          nullptr, &error))
      << error;
  ASSERT_TRUE(dataset.camera.has_value());
  ASSERT_TRUE(dataset.camera->HasIntrinsics());
  EXPECT_NEAR(dataset.camera->fx, 600.0, 6.0);
  EXPECT_NEAR(dataset.camera->cx, 319.5, 5.0);
}

TEST_F(DetectCli, CorruptImageIsRefusedWithItsPathAndNothingIsWritten) {
  const fs::path image = dir_ / "in" / "images" / "002.png";
  std::ofstream(image, std::ios::binary | std::ios::trunc) << "\x89PNG\r\n garbage";
  const RunResult r = Detect();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("sample \"002\""));
  EXPECT_THAT(r.err, HasSubstr("002.png"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "dataset.yaml"));
}

TEST_F(DetectCli, RequiresItsFlags) {
  const RunResult r = Run("detect --out=" + (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--dataset"));
}

}  // namespace
}  // namespace handeye
