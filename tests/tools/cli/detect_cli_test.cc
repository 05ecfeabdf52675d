// handeye detect on a rendered dataset (handeye simulate --render), run as a
// user runs it: corners written, image paths still valid, a view without a
// board kept and reported by id, intrinsics calibrated when missing, and a
// corrupt image refused with its path and nothing written.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/formats/dataset_io.h"
#include "io/vision/image_file.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::ReadAll;
using testing::RunHandeye;
using testing::RunResult;

class DetectCli : public testing::CliTest {
 protected:
  DetectCli() : CliTest("detect_cli") {}

  static fs::path Root() {
    return fs::temp_directory_path() /
           ("handeye_detect_cli_" + std::to_string(::getpid()));
  }
  // One rendered dataset for the suite; each test works on a copy in dir().
  static void SetUpTestSuite() {
    fs::remove_all(Root());
    fs::create_directories(Root());
    const RunResult r =
        RunHandeye(Root(), "simulate --out=" + (Root() / "rendered").string() +
                               " --render --views=8 --camera_width=640 "
                               "--camera_height=480 --focal_px=600 --seed=3");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(Root()); }

  void SetUp() override {
    CliTest::SetUp();
    fs::copy(Root() / "rendered", dir() / "in", fs::copy_options::recursive);
  }

  RunResult Detect() const {
    return Run("detect --dataset=" + Path("in/dataset.yaml") +
               " --out=" + Path("out"));
  }

  // Reads the dataset detect wrote; the reader checks that every image
  // exists relative to it.
  ::testing::AssertionResult ReadOutput(Dataset* dataset) const {
    std::string error;
    if (ReadDataset(Path("out/dataset.yaml"), dataset, nullptr, &error)) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << error;
  }
};

TEST_F(DetectCli, WritesCornersWithImagePathsValidFromTheNewPlace) {
  const RunResult r = Detect();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("target found in 8 of 8 images, 432 corners"));
  Dataset dataset;
  // The reader checks that every image exists relative to the new file.
  ASSERT_TRUE(ReadOutput(&dataset));
  ASSERT_EQ(dataset.samples.size(), 8u);
  for (const Sample& s : dataset.samples) {
    EXPECT_EQ(s.corners.size(), 54u) << s.id;
    EXPECT_FALSE(s.image.empty());
    EXPECT_TRUE(
        fs::exists(ResolveDatasetPath(Path("out/dataset.yaml"), s.image)));
  }
}

TEST_F(DetectCli, ViewWithoutABoardIsKeptAndReportedById) {
  std::string error;
  ASSERT_TRUE(WritePngFile(Path("in/images/003.png"),
                           cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)), &error))
      << error;
  const RunResult r = Detect();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("target found in 7 of 8 images"));
  EXPECT_THAT(r.out, HasSubstr("no target in \"003\": no chessboard found in "
                               "images/003.png"));
  Dataset dataset;
  ASSERT_TRUE(ReadOutput(&dataset));
  ASSERT_EQ(dataset.samples.size(), 8u);
  EXPECT_EQ(dataset.samples[2].id, "003");
  EXPECT_TRUE(dataset.samples[2].corners.empty());
  EXPECT_EQ(dataset.samples[3].corners.size(), 54u);
}

TEST_F(DetectCli, CalibratesMissingIntrinsics) {
  const fs::path file = dir() / "in" / "dataset.yaml";
  std::string text = ReadAll(file);
  const size_t at = text.find("  intrinsics: [");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, text.find('\n', at) + 1 - at);
  std::ofstream(file) << text;
  const RunResult r = Detect();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("intrinsics calibrated from the views"));
  Dataset dataset;
  ASSERT_TRUE(ReadOutput(&dataset));
  ASSERT_TRUE(dataset.camera.has_value());
  ASSERT_TRUE(dataset.camera->HasIntrinsics());
  EXPECT_NEAR(dataset.camera->fx, 600.0, 6.0);
  EXPECT_NEAR(dataset.camera->cx, 319.5, 5.0);
}

TEST_F(DetectCli, CorruptImageIsRefusedWithItsPathAndNothingIsWritten) {
  const fs::path image = dir() / "in" / "images" / "002.png";
  std::ofstream(image, std::ios::binary | std::ios::trunc) << "\x89PNG\r\n garbage";
  const RunResult r = Detect();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("sample \"002\""));
  EXPECT_THAT(r.err, HasSubstr("002.png"));
  EXPECT_FALSE(fs::exists(Path("out/dataset.yaml")));
}

// Broken image files, as a user meets them: detect (and calibrate, which
// detects first, on the first of them: the same loader) stop with exit
// code 2, the line naming the sample, the file and what is wrong, and write
// nothing.
TEST_F(DetectCli, BrokenImagesStopDetectAndCalibrateAndNothingIsWritten) {
  const fs::path image = dir() / "in" / "images" / "002.png";
  const std::string png = ReadAll(image);
  struct Case {
    const char* name;
    std::string bytes;
    const char* says;
  };
  const Case cases[] = {
      {"truncated PNG", png.substr(0, png.size() / 2), "PNG: file truncated"},
      {"truncated JPEG", std::string("\xff\xd8\xff\xe0\x00\x10JFIF\x00", 11),
       "JPEG: Premature end of JPEG file"},
      {"BMP without its header",
       std::string("BM\x36\x10\0\0", 6) + std::string(58, '\0'),
       "BMP: an unknown header of 0 bytes"},
      {"GIF", std::string("GIF89a\x01\0\x01\0", 10) + std::string(58, '\0'),
       "a GIF file; the formats read are PNG, JPEG, TIFF, WebP, BMP and PNM"},
      {"empty", "", "empty file"},
  };
  int n = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    std::ofstream(image, std::ios::binary | std::ios::trunc) << c.bytes;
    const std::string out = Path("out" + std::to_string(++n));
    std::vector<std::string> commands = {"detect"};
    if (n == 1) commands.push_back("calibrate --loo=false");
    for (const std::string& command : commands) {
      const RunResult r = Run(command + " --dataset=" +
                              Path("in/dataset.yaml") + " --out=" + out);
      EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
      EXPECT_THAT(r.err, HasSubstr("sample \"002\": cannot decode image '"));
      EXPECT_THAT(r.err, HasSubstr("002.png': " + std::string(c.says)));
      EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out)) << command;
    }
  }
}

TEST_F(DetectCli, RequiresItsFlags) {
  const RunResult r = Run("detect --out=" + Path("out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--dataset"));
}

}  // namespace
}  // namespace handeye
