// Replays the fuzzers' seeds (tests/fuzz/seeds/<target>/) through the same
// readers (and the image decoder) and the same file layout as the
// libFuzzer targets (tests/fuzz/), so the normal suite checks that each seed still reaches the reader's
// accepting path and that the harness's folder layout still matches what
// the importers look for.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/formats/dataset_io.h"
#include "io/formats/result_io.h"
#include "io/formats/urdf_chain.h"
#include "io/import/import_streams.h"
#include "io/import/importers.h"
#include "io/vision/image_file.h"
#include "tests/fuzz/fuzz_files.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;

const fs::path kSeeds = fs::path(HANDEYE_SOURCE_DIR) / "tests/fuzz/seeds";

std::map<std::string, std::string> Seeds(const std::string& target) {
  std::map<std::string, std::string> out;
  for (const auto& entry : fs::directory_iterator(kSeeds / target)) {
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    out[entry.path().filename().string()] = text.str();
  }
  return out;
}

TEST(FuzzSeeds, SplitPartsKeepsEmptyAndTrailingParts) {
  using fuzz::SplitParts;
  EXPECT_EQ(SplitParts("a"), std::vector<std::string>({"a"}));
  EXPECT_EQ(SplitParts("a\n--8<--\n\n--8<--\nc"),
            std::vector<std::string>({"a", "", "c"}));
  EXPECT_EQ(SplitParts("\n--8<--\n"), std::vector<std::string>({"", ""}));
}

TEST(FuzzSeeds, DatasetSeedsAreValidDatasets) {
  // The fuzzer resolves images against a folder that does not exist: a seed
  // whose only observation is an image stops there, every other is valid.
  const auto seeds = Seeds("dataset");
  ASSERT_GE(seeds.size(), 3u);
  int valid = 0;
  for (const auto& [name, text] : seeds) {
    Dataset dataset;
    std::string error;
    if (ParseDataset(text, "/nonexistent-fuzz-dir/dataset.yaml", &dataset,
                     nullptr, &error)) {
      ++valid;
      EXPECT_FALSE(dataset.samples.empty()) << name;
    } else {
      EXPECT_THAT(error, ::testing::HasSubstr("key 'image': file '"))
          << name;
    }
  }
  EXPECT_GE(valid, 2);
}

TEST(FuzzSeeds, ResultSeedsAreValidResults) {
  const auto seeds = Seeds("result");
  ASSERT_GE(seeds.size(), 2u);
  for (const auto& [name, text] : seeds) {
    CalibrationResult result;
    std::string error;
    EXPECT_TRUE(ParseResult(text, "/nonexistent-fuzz-dir/result.yaml",
                            &result, nullptr, &error))
        << name << ": " << error;
  }
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(ParseResult(Seeds("result").at("refined.yaml"), "r.yaml",
                          &result, nullptr, &error))
      << error;
  EXPECT_EQ(result.setup, Setup::kEyeInHand);
  EXPECT_NEAR(result.closed_form.robot_side.translation.z(), 0.08, 1e-12);
}

// The importers, through the folder layouts of tests/fuzz/*_fuzzer.cc.
struct Layout {
  std::string kind;
  std::vector<std::string> names;
  std::vector<std::string> empty_files;
  std::string in_name;
};

const std::map<std::string, Layout>& Layouts() {
  static const auto* layouts = new std::map<std::string, Layout>{
      {"visp",
       {"visp",
        {"camera.xml", "pose_rPe_1.yaml", "pose_rPe_2.yaml", "pose_cPo_1.yaml",
         "chessboard-data.txt"},
        {"image-1.png", "image-2.png"},
        ""}},
      {"industrial",
       {"industrial_calibration",
        {"cal_data.yaml", "poses/0.yaml", "poses/1.yaml", "camera_intr.yaml",
         "target.yaml"},
        {"images/0.png", "images/1.png"},
        ""}},
      {"csv", {"csv", {"poses.csv"}, {"images/1.png", "images/2.png"},
               "poses.csv"}},
      {"opencv_pairs",
       {"opencv_pairs", {"pairs.yml"}, {}, "pairs.yml"}},
  };
  return *layouts;
}

class ImporterSeedsTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ImporterSeedsTest, EverySeedImportsTwoSamples) {
  const Layout& layout = Layouts().at(GetParam());
  const auto seeds = Seeds(GetParam());
  ASSERT_GE(seeds.size(), 2u);
  fuzz::ScratchDir dir;
  for (const auto& [name, text] : seeds) {
    dir.Reset(text, layout.names, layout.empty_files);
    const std::string in_path = layout.in_name.empty()
                                    ? dir.path().string()
                                    : (dir.path() / layout.in_name).string();
    Dataset dataset;
    std::vector<std::string> notes;
    std::string error;
    EXPECT_TRUE(
        ImportDataset(layout.kind, in_path, &dataset, &notes, &error))
        << name << ": " << error;
    EXPECT_EQ(dataset.samples.size(), 2u) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Importers, ImporterSeedsTest,
                         ::testing::Values("visp", "industrial", "csv",
                                           "opencv_pairs"));

// The streams seeds, through the streams fuzzer's layout (robot.csv and
// camera.csv in one input), with the clock offset fixed at zero (the
// fuzzer's second path): a seed pairs into a pose-only dataset, or (a seed
// too short to pair, kept for the refusal path) is refused naming the
// camera file; at least two seeds pair.
TEST(FuzzSeeds, StreamSeedsPairWithTheOffsetFixed) {
  const auto seeds = Seeds("streams");
  ASSERT_GE(seeds.size(), 2u);
  fuzz::ScratchDir dir;
  int paired = 0;
  for (const auto& [name, text] : seeds) {
    dir.Reset(text, {"robot.csv", "camera.csv"}, {});
    StreamImportOptions options;
    options.max_samples = 20;
    options.time_offset_s = 0.0;
    Dataset dataset;
    StreamImportSummary summary;
    std::vector<std::string> notes;
    std::string error;
    if (ImportStreams((dir.path() / "robot.csv").string(),
                      (dir.path() / "camera.csv").string(), options, &dataset,
                      &summary, &notes, &error)) {
      ++paired;
      EXPECT_GE(dataset.samples.size(), 3u) << name;
      for (const Sample& sample : dataset.samples) {
        EXPECT_TRUE(sample.camera_from_target.has_value()) << name;
      }
    } else {
      EXPECT_THAT(error, ::testing::HasSubstr("camera.csv")) << name;
    }
  }
  EXPECT_GE(paired, 2);
}

// The image decoder's seeds: every file decodes, to grey and to BGR, at
// the size its writer gave it (16 x 16 JPEGs, 8 x 8 PNGs but the 4 x 4
// 16-bit RGBA one, 8 x 8 TIFF, WebP, BMP and PNM files).
TEST(FuzzSeeds, ImageSeedsDecode) {
  const auto seeds = Seeds("image");
  ASSERT_GE(seeds.size(), 10u);
  for (const auto& [name, bytes] : seeds) {
    const bool jpeg = name.size() > 4 && name.substr(name.size() - 4) == ".jpg";
    const int side = jpeg ? 16 : (name == "rgba16.png" ? 4 : 8);
    for (const ImageChannels channels :
         {ImageChannels::kGray, ImageChannels::kBgr}) {
      cv::Mat image;
      std::string error;
      ASSERT_TRUE(DecodeImage(bytes, channels, &image, &error))
          << name << ": " << error;
      EXPECT_EQ(image.cols, side) << name;
      EXPECT_EQ(image.rows, side) << name;
      EXPECT_EQ(image.channels(), channels == ImageChannels::kGray ? 1 : 3)
          << name;
    }
  }
}

// The URDF fuzzer's seeds are chains from `base` to `tool0` (two movable
// joints; one continuous joint between fixed ones).
TEST(FuzzSeeds, UrdfSeedsAreValidChains) {
  const auto seeds = Seeds("urdf");
  ASSERT_GE(seeds.size(), 2u);
  for (const auto& [name, text] : seeds) {
    const fs::path file = fs::temp_directory_path() /
                          ("handeye_fuzz_seed_" + name);
    std::ofstream(file, std::ios::binary) << text;
    RobotModel model;
    std::string error;
    EXPECT_TRUE(LoadUrdfChain(file.string(), "base", "tool0", &model, &error))
        << name << ": " << error;
    EXPECT_GE(model.NumJoints(), 1) << name;
    fs::remove(file);
  }
}

// The per-format image targets' seeds (tiff, webp, bmp, pnm): every file
// decodes, to grey and to BGR, at its 8 x 8.
TEST(FuzzSeeds, ImageFormatSeedsDecode) {
  for (const char* target : {"tiff", "webp", "bmp", "pnm"}) {
    const auto seeds = Seeds(target);
    EXPECT_GE(seeds.size(), 2u) << target;
    for (const auto& [name, bytes] : seeds) {
      for (const ImageChannels channels :
           {ImageChannels::kGray, ImageChannels::kBgr}) {
        cv::Mat image;
        std::string error;
        ASSERT_TRUE(DecodeImage(bytes, channels, &image, &error))
            << target << "/" << name << ": " << error;
        EXPECT_EQ(image.size(), cv::Size(8, 8)) << target << "/" << name;
        EXPECT_EQ(image.channels(), channels == ImageChannels::kGray ? 1 : 3)
            << target << "/" << name;
      }
    }
  }
}

}  // namespace
}  // namespace handeye
