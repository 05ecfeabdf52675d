// Tests of io/import/importers.h's dispatch and ImportAndWrite. Each
// importer has its own test file (visp_test.cc, industrial_test.cc,
// tabb_test.cc, csv_test.cc); tests/tools/cli/import_chain_test.cc runs each
// through detect and calibrate.
#include "io/import/importers.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/formats/dataset_io.h"
#include "tests/io/import/import_test_util.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::Rigid3Near;
using namespace import_test;  // NOLINT: the fixture helpers

// ---- Dispatch -------------------------------------------------------------

TEST(ImportDatasetTest, UnknownKindIsRefused) {
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  EXPECT_FALSE(ImportDataset("kalibr", "/nonexistent", &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("kalibr"));
  EXPECT_THAT(error, HasSubstr("visp"));
  EXPECT_EQ(ImportKinds().size(), 9u);
}

TEST(ImportDatasetTest, BadOptionsAreRefused) {
  ImportOptions options;
  options.metres_per_unit = -1.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("metres_per_unit"));
}

// ---- ImportAndWrite
// ------------------------------------------------------------

TEST(ImportAndWriteTest, WritesRelativeImagesAndRoundTrips) {
  TempDir tmp;
  const std::vector<Rigid3d> poses = RandomPoses(2);
  WriteFile(tmp.Sub("in/poses.csv"),
            CsvRow("a", poses[0]) + CsvRow("b", poses[1]));
  WritePng(tmp.Sub("in/images/a.png"), 6, 4);
  WritePng(tmp.Sub("in/images/b.png"), 6, 4);
  std::vector<std::string> notes;
  std::string error;
  // Images but no target: refused before anything is written.
  EXPECT_FALSE(ImportAndWrite(
      "csv", tmp.Sub("in/poses.csv"), tmp.Sub("out"), &notes, &error));
  EXPECT_THAT(error, HasSubstr("poses.csv:1: "));
  EXPECT_THAT(error, HasSubstr("not a valid dataset, nothing written"));
  EXPECT_FALSE(fs::exists(tmp.Sub("out/dataset.yaml")));

  ImportOptions options;
  TargetSpec board;
  board.type = TargetType::kChessboard;
  board.cols = 9;
  board.rows = 6;
  board.square = 0.02;
  options.target = board;
  ASSERT_TRUE(ImportAndWrite(
      "csv", tmp.Sub("in/poses.csv"), options, tmp.Sub("out"), &notes, &error))
      << error;
  Dataset back;
  std::vector<std::string> warnings;
  ASSERT_TRUE(
      ReadDataset(tmp.Sub("out/dataset.yaml"), &back, &warnings, &error))
      << error;
  ASSERT_EQ(back.samples.size(), 2u);
  EXPECT_EQ(back.samples[0].image, "../in/images/a.png");
  EXPECT_THAT(*back.samples[1].base_from_flange,
              Rigid3Near(poses[1], 1e-12, 1e-12));
  ASSERT_TRUE(back.target.has_value());
  EXPECT_EQ(back.target->cols, 9);
}

}  // namespace
}  // namespace handeye
