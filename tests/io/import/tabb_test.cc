// `--from=tabb` on RWHE-Calib layouts written here from known poses: the
// millimetre flange_from_base matrices inverted, file:line errors.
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

// ---- Tabb (RWHE-Calib)
// ---------------------------------------------------------

std::string TabbBlock(const Rigid3d& base_from_flange, int precision) {
  // Tabb's B_i: flange_from_base, millimetres.
  Eigen::Matrix4d m = base_from_flange.Inverse().Matrix();
  m.block<3, 1>(0, 3) *= 1000.0;
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision);
  for (int r = 0; r < 4; ++r) {
    s << m(r, 0) << " " << m(r, 1) << " " << m(r, 2) << " " << m(r, 3) << "\n";
  }
  return s.str();
}

TEST(ImportTabbTest, BlocksInMillimetresAreInverted) {
  TempDir tmp;
  const std::string dir = tmp.Sub("ds1");
  const int n = 11;  // image10 must sort after image9
  const std::vector<Rigid3d> poses = RandomPoses(n);
  std::string cali = std::to_string(n) + "\n";
  for (int i = 0; i < n; ++i) {
    cali += TabbBlock(poses[i], 6) + "\n";
    WritePng(dir + "/images/camera0/image" + std::to_string(i) + ".png", 4, 3);
  }
  WriteFile(dir + "/robot_cali.txt", cali);
  WriteFile(dir + "/calibration_object.txt",
            "chess_mm_height 28.5\nchess_mm_width 28.5\nchess_height 6\n"
            "chess_width 8\n");
  fs::create_directories(dir + "/internal_images/camera0");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("tabb", dir, &d, &notes, &error)) << error;
  EXPECT_EQ(d.setup, Setup::kEyeInHand);
  ASSERT_EQ(d.samples.size(), size_t(n));
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(d.samples[i].id, "image" + std::to_string(i));
    // 6 decimals as in Tabb's files: 1e-6 in rotation, 1e-9 m after scaling.
    EXPECT_THAT(*d.samples[i].base_from_flange,
                Rigid3Near(poses[i], 1e-5, 1e-5));
  }
  ASSERT_TRUE(d.target.has_value());
  EXPECT_EQ(d.target->type, TargetType::kChessboard);
  EXPECT_EQ(d.target->cols, 8);
  EXPECT_EQ(d.target->rows, 6);
  EXPECT_DOUBLE_EQ(d.target->square, 0.0285);
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_FALSE(d.camera->HasIntrinsics());
  EXPECT_EQ(d.camera->width, 4);
  EXPECT_TRUE(AnyNoteHas(notes, "re-orthonormalised"));
  EXPECT_TRUE(AnyNoteHas(notes, "inverted"));
  EXPECT_TRUE(AnyNoteHas(notes, "internal_images"));
}

TEST(ImportTabbTest, SixteenNumbersPerLineWithoutCount) {
  TempDir tmp;
  const std::string dir = tmp.Sub("ds");
  const std::vector<Rigid3d> poses = RandomPoses(2);
  std::string cali;
  for (const Rigid3d& p : poses) {
    Eigen::Matrix4d m = p.Inverse().Matrix();
    m.block<3, 1>(0, 3) *= 1000.0;
    for (int k = 0; k < 16; ++k) cali += Number(m(k / 4, k % 4)) + " ";
    cali += "\n";
  }
  WriteFile(dir + "/robot_cali.txt", cali);
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("tabb", dir, &d, &notes, &error)) << error;
  ASSERT_EQ(d.samples.size(), 2u);
  EXPECT_EQ(d.samples[1].id, "1");
  EXPECT_THAT(*d.samples[1].base_from_flange,
              Rigid3Near(poses[1], 1e-12, 1e-12));
  EXPECT_FALSE(d.target.has_value());

  ImportOptions metres;
  metres.metres_per_unit = 1.0;
  ASSERT_TRUE(ImportDataset("tabb", dir, metres, &d, &notes, &error));
  EXPECT_NEAR((d.samples[1].base_from_flange->translation -
               1000.0 * poses[1].translation)
                  .norm(),
              0.0,
              1e-9);
}

TEST(ImportTabbTest, MalformedLinesNameFileAndLine) {
  TempDir tmp;
  const std::string dir = tmp.Sub("ds");
  const Rigid3d pose = RandomRigid(0.5);
  WriteFile(dir + "/robot_cali.txt",
            "2\n" + TabbBlock(pose, 9) + "\n1 0 0\n0 1 0 0\n");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  EXPECT_FALSE(ImportDataset("tabb", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("robot_cali.txt:7"));

  WriteFile(dir + "/robot_cali.txt", "1\n1 0 0 0\n0 1 0 0\n0 0 1 x\n0 0 0 1\n");
  EXPECT_FALSE(ImportDataset("tabb", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("robot_cali.txt:4"));
  EXPECT_THAT(error, HasSubstr("'x'"));

  WriteFile(dir + "/robot_cali.txt", "1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 1 1\n");
  EXPECT_FALSE(ImportDataset("tabb", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("robot_cali.txt:2"));
  EXPECT_THAT(error, HasSubstr("0 0 0 1"));

  WriteFile(dir + "/robot_cali.txt", "1\n2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  EXPECT_FALSE(ImportDataset("tabb", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("robot_cali.txt:2"));
  EXPECT_THAT(error, HasSubstr("orthonormal"));

  WriteFile(dir + "/robot_cali.txt", "3\n" + TabbBlock(pose, 9));
  EXPECT_FALSE(ImportDataset("tabb", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("declares 3"));

  WriteFile(dir + "/robot_cali.txt", "1\n" + TabbBlock(pose, 9));
  WritePng(dir + "/images/camera0/a.png", 2, 2);
  WritePng(dir + "/images/camera0/b.png", 2, 2);
  EXPECT_FALSE(ImportDataset("tabb", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("2 images for the 1 poses"));
}

}  // namespace
}  // namespace handeye
