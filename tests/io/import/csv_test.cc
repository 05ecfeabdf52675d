// `--from=csv` on id,x,y,z,qx,qy,qz,qw files written here from known poses.
#include "io/import/importers.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/io/import/import_test_util.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::Rigid3Near;
using namespace import_test;  // NOLINT: the fixture helpers

// ---- CSV
// ------------------------------------------------------------------------


TEST(ImportCsvTest, HeaderAndImagesById) {
  TempDir tmp;
  const std::vector<Rigid3d> poses = RandomPoses(3);
  std::string csv = "# robot log\nid,x,y,z,qx,qy,qz,qw\n";
  for (int i = 0; i < 3; ++i) csv += CsvRow("00" + std::to_string(i), poses[i]);
  WriteFile(tmp.Sub("poses.csv"), csv);
  WritePng(tmp.Sub("images/000.png"), 5, 4);
  WritePng(tmp.Sub("images/002.png"), 5, 4);
  WritePng(tmp.Sub("images/999.png"), 5, 4);
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("csv", tmp.Sub("poses.csv"), &d, &notes, &error))
      << error;
  ASSERT_EQ(d.samples.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(d.samples[i].id, "00" + std::to_string(i));
    EXPECT_THAT(*d.samples[i].base_from_flange,
                Rigid3Near(poses[i], kTight, kTight));
  }
  EXPECT_THAT(d.samples[0].image, HasSubstr("images/000.png"));
  EXPECT_TRUE(fs::path(d.samples[0].image).is_absolute());
  EXPECT_TRUE(d.samples[1].image.empty());
  EXPECT_TRUE(AnyNoteHas(notes, "without an image: 001"));
  EXPECT_TRUE(AnyNoteHas(notes, "999.png"));
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera->width, 5);
}

TEST(ImportCsvTest, NoHeaderAndReorderedHeader) {
  TempDir tmp;
  const Rigid3d pose = RandomRigid(0.5);
  WriteFile(tmp.Sub("a.csv"), CsvRow("7", pose));
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("csv", tmp.Sub("a.csv"), &d, &notes, &error))
      << error;
  ASSERT_EQ(d.samples.size(), 1u);
  EXPECT_THAT(*d.samples[0].base_from_flange, Rigid3Near(pose, kTight, kTight));

  const Eigen::Quaterniond& q = pose.rotation;
  WriteFile(tmp.Sub("a.csv"),
            "qw,qx,qy,qz,id,tx,ty,tz,stamp\n" + Number(q.w()) + "," +
                Number(q.x()) + "," + Number(q.y()) + "," + Number(q.z()) +
                ",7," + Number(pose.translation.x() * 1000) + "," +
                Number(pose.translation.y() * 1000) + "," +
                Number(pose.translation.z() * 1000) + ",123\n");
  ImportOptions mm;
  mm.metres_per_unit = 1e-3;
  // The folder holding exactly one .csv is accepted too.
  ASSERT_TRUE(ImportDataset("csv", tmp.Path(), mm, &d, &notes, &error))
      << error;
  EXPECT_THAT(*d.samples[0].base_from_flange, Rigid3Near(pose, 1e-12, 1e-12));
  EXPECT_TRUE(AnyNoteHas(notes, "stamp"));
}

TEST(ImportCsvTest, MalformedLinesNameFileAndLine) {
  TempDir tmp;
  const Rigid3d pose = RandomRigid(0.5);
  WriteFile(tmp.Sub("p.csv"),
            "id,x,y,z,qx,qy,qz,qw\n" + CsvRow("1", pose) + "2,0,0,0,0,0,1\n");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  EXPECT_FALSE(ImportDataset("csv", tmp.Sub("p.csv"), &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("p.csv:3"));
  EXPECT_THAT(error, HasSubstr("got 7"));

  WriteFile(tmp.Sub("p.csv"), CsvRow("1", pose) + "2,0,0,zero,0,0,0,1\n");
  EXPECT_FALSE(ImportDataset("csv", tmp.Sub("p.csv"), &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("p.csv:2"));
  EXPECT_THAT(error, HasSubstr("z 'zero'"));

  WriteFile(tmp.Sub("p.csv"), CsvRow("1", pose) + CsvRow("1", pose));
  EXPECT_FALSE(ImportDataset("csv", tmp.Sub("p.csv"), &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("p.csv:2"));
  EXPECT_THAT(error, HasSubstr("repeats"));

  WriteFile(tmp.Sub("p.csv"), "1,0,0,0,0,0,0,0\n");
  EXPECT_FALSE(ImportDataset("csv", tmp.Sub("p.csv"), &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("p.csv:1"));
  EXPECT_THAT(error, HasSubstr("zero"));

  WriteFile(tmp.Sub("p.csv"), "id,x,y,z,qx,qy,qz\n");
  EXPECT_FALSE(ImportDataset("csv", tmp.Sub("p.csv"), &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("p.csv:1"));
  EXPECT_THAT(error, HasSubstr("'qw'"));
}

TEST(ImportCsvTest, SeveralCsvsInAFolderAreListed) {
  TempDir tmp;
  WriteFile(tmp.Sub("robot.csv"), CsvRow("1", RandomRigid(0.5)));
  WriteFile(tmp.Sub("camera.csv"), CsvRow("1", RandomRigid(0.5)));
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  EXPECT_FALSE(ImportDataset("csv", tmp.Path(), &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("camera.csv, robot.csv"));
  EXPECT_THAT(error, HasSubstr("--from=streams"));
}

// A conversion that does not validate (images, but a CSV has no target)
// names the input row, never the dataset.yaml that is not written.
TEST(ImportCsvTest, AConversionErrorNamesTheInputLine) {
  TempDir tmp;
  WriteFile(tmp.Sub("poses.csv"), "id,x,y,z,qx,qy,qz,qw\n" +
                                      CsvRow("000", RandomRigid(0.5)) +
                                      CsvRow("001", RandomRigid(0.5)));
  WritePng(tmp.Sub("images/000.png"), 5, 4);
  WritePng(tmp.Sub("images/001.png"), 5, 4);
  std::vector<std::string> notes;
  std::string error;
  EXPECT_FALSE(ImportAndWrite("csv", tmp.Sub("poses.csv"), tmp.Sub("out"),
                              &notes, &error));
  EXPECT_THAT(error, HasSubstr("poses.csv:2: "));
  EXPECT_THAT(error, HasSubstr("an image needs a 'camera' and a 'target'"));
  EXPECT_THAT(error, HasSubstr("nothing written"));
  EXPECT_THAT(error, ::testing::Not(HasSubstr("dataset.yaml")));
  EXPECT_FALSE(fs::exists(tmp.Sub("out/dataset.yaml")));
}

}  // namespace
}  // namespace handeye
