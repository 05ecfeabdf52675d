// README.md "Bring your own data": every fenced block tagged `byod:NAME` is
// extracted from the README (its path is a compile definition) and read as
// a user would use it: the dataset blocks by the dataset reader, the
// detections and FileStorage blocks by their importers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/formats/dataset_io.h"
#include "io/import/importers.h"
#include "tests/io/import/import_test_util.h"

#ifndef HANDEYE_README
#error "HANDEYE_README (the path of README.md) must be defined"
#endif

namespace handeye {
namespace {

using import_test::TempDir;
using import_test::WriteFile;
using import_test::WritePng;

// Tag -> the text of its block.
std::map<std::string, std::string> TaggedBlocks() {
  std::ifstream in(HANDEYE_README);
  std::map<std::string, std::string> blocks;
  std::string line, tag, text;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside && line.rfind("```", 0) == 0) {
      const size_t at = line.find(" byod:");
      inside = true;
      tag = at == std::string::npos ? "" : line.substr(at + 6);
      text.clear();
    } else if (inside && line.rfind("```", 0) == 0) {
      inside = false;
      if (!tag.empty()) blocks[tag] = text;
    } else if (inside) {
      text += line + "\n";
    }
  }
  return blocks;
}

class ReadmeSnippetsTest : public ::testing::Test {
 protected:
  void SetUp() override { blocks_ = TaggedBlocks(); }

  const std::string& Block(const std::string& tag) {
    static const std::string kEmpty;
    auto it = blocks_.find(tag);
    EXPECT_NE(it, blocks_.end()) << "README.md has no block byod:" << tag;
    return it == blocks_.end() ? kEmpty : it->second;
  }

  bool ReadBlock(const std::string& tag, Dataset* d) {
    WriteFile(tmp_.Sub(tag + "/dataset.yaml"), Block(tag));
    std::vector<std::string> warnings;
    std::string error;
    const bool ok =
        ReadDataset(tmp_.Sub(tag + "/dataset.yaml"), d, &warnings, &error);
    EXPECT_TRUE(ok) << tag << ": " << error;
    return ok;
  }

  TempDir tmp_;
  std::map<std::string, std::string> blocks_;
};

TEST_F(ReadmeSnippetsTest, Images) {
  WritePng(tmp_.Sub("images/images/000.png"), 8, 8);
  WritePng(tmp_.Sub("images/images/001.png"), 8, 8);
  Dataset d;
  ASSERT_TRUE(ReadBlock("images", &d));
  EXPECT_EQ(d.samples.size(), 2u);
  EXPECT_FALSE(d.camera->HasIntrinsics());
  EXPECT_EQ(d.target->type, TargetType::kChessboard);
}

TEST_F(ReadmeSnippetsTest, CornersWithDistortion) {
  Dataset d;
  ASSERT_TRUE(ReadBlock("corners", &d));
  EXPECT_EQ(d.camera->distortion.size(), 5u);
  EXPECT_EQ(d.samples[0].corners.size(), 4u);
}

TEST_F(ReadmeSnippetsTest, DetectionsFileImports) {
  WriteFile(tmp_.Sub("detections.yaml"), Block("detections"));
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportAndWrite("detections", tmp_.Sub("detections.yaml"),
                             tmp_.Sub("detections_out"), &notes, &error))
      << error;
  Dataset d;
  std::vector<std::string> warnings;
  ASSERT_TRUE(ReadDataset(tmp_.Sub("detections_out/dataset.yaml"), &d,
                          &warnings, &error))
      << error;
  EXPECT_EQ(d.target->type, TargetType::kPoints);
  ASSERT_EQ(d.samples.size(), 1u);
  EXPECT_EQ(d.samples[0].corners.size(), 4u);
  EXPECT_EQ(d.camera->distortion.size(), 5u);
}

TEST_F(ReadmeSnippetsTest, PosePairsBothSetups) {
  Dataset d;
  ASSERT_TRUE(ReadBlock("pairs_eye_in_hand", &d));
  EXPECT_EQ(d.setup, Setup::kEyeInHand);
  EXPECT_TRUE(d.samples[1].camera_from_target.has_value());
  ASSERT_TRUE(ReadBlock("pairs_eye_to_hand", &d));
  EXPECT_EQ(d.setup, Setup::kEyeToHand);
}

TEST_F(ReadmeSnippetsTest, OpenCvPairsImport) {
  WriteFile(tmp_.Sub("pairs.yml"), Block("opencv_pairs"));
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("opencv_pairs", tmp_.Sub("pairs.yml"), &d, &notes,
                            &error))
      << error;
  ASSERT_EQ(d.samples.size(), 1u);
  EXPECT_DOUBLE_EQ(d.samples[0].base_from_flange->translation.z(), 0.4);
  EXPECT_DOUBLE_EQ(d.samples[0].camera_from_target->translation.z(), 0.5);
}

TEST_F(ReadmeSnippetsTest, StreamsDatasetCarriesTheOffset) {
  Dataset d;
  ASSERT_TRUE(ReadBlock("streams", &d));
  ASSERT_TRUE(d.time_offset.has_value());
  EXPECT_EQ(d.time_offset->value_s, 0.037);
  EXPECT_EQ(d.time_offset->std_s, 0.0004);
}

}  // namespace
}  // namespace handeye
