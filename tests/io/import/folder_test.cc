// `--from=folder`: images and robot poses as plain numbers, written here
// from known base_from_flange poses in every layout the importer reads; the
// poses read back must be the truth, each choice noted with its flag, each
// refusal naming the file and line.
#include "io/import/importers.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "io/import/internal/import_util.h"
#include "tests/io/import/import_test_util.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using testing::Rigid3Near;
using namespace import_test;  // NOLINT: the fixture helpers

// Calibration-like robot poses: the flange within +-8 cm of a point 0.64 m
// from the base, turned by up to ~0.5 rad about a downward orientation.
std::vector<Rigid3d> FlangePoses(int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Matrix3d down = ExpSO3(Eigen::Vector3d(M_PI, 0.0, 0.0));
  std::vector<Rigid3d> poses;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d w(0.5 * u(rng), 0.5 * u(rng), 0.6 * u(rng));
    const Eigen::Vector3d t =
        Eigen::Vector3d(0.5, 0.0, 0.4) +
        0.08 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    poses.push_back(Rigid3d::FromRotationTranslation(down * ExpSO3(w), t));
  }
  return poses;
}

std::string Join(const std::vector<double>& v, const std::string& sep) {
  std::string s;
  for (size_t k = 0; k < v.size(); ++k) s += (k ? sep : "") + Number(v[k]);
  return s;
}

std::vector<double> RowMajor(const Rigid3d& p, int rows, double scale) {
  Eigen::Matrix4d m = p.Matrix();
  m.block<3, 1>(0, 3) *= scale;
  std::vector<double> v;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < 4; ++c) v.push_back(m(r, c));
  }
  return v;
}

// Folder `dir` with images img1.png .. imgN.png (written out of order).
void WriteImages(const TempDir& tmp, int n, const std::string& sub = "") {
  for (int i = n; i >= 1; --i) {
    WritePng(tmp.Sub(sub + "img" + std::to_string(i) + ".png"), 8, 6);
  }
}

struct Imported {
  bool ok = false;
  Dataset dataset;
  std::vector<std::string> notes;
  std::string error;
};

Imported Import(const TempDir& tmp, const ImportOptions& options = {}) {
  Imported r;
  r.ok = ImportDataset("folder", tmp.Path(), options, &r.dataset,
                       &r.notes, &r.error);
  return r;
}

void ExpectPoses(const Imported& r, const std::vector<Rigid3d>& truth) {
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.dataset.samples.size(), truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(r.dataset.samples[i].id, "img" + std::to_string(i + 1));
    ASSERT_TRUE(r.dataset.samples[i].base_from_flange.has_value());
    EXPECT_THAT(*r.dataset.samples[i].base_from_flange,
                Rigid3Near(truth[i], 1e-9, 1e-9));
  }
}

TEST(ImportFolderTest, RowMajor4x4PerLineInNaturalOrder) {
  TempDir tmp;
  const std::vector<Rigid3d> poses = FlangePoses(11);
  WriteImages(tmp, 11);
  std::string text = "# one 4x4 per line\n";
  for (const Rigid3d& p : poses) text += Join(RowMajor(p, 4, 1.0), " ") + "\n";
  WriteFile(tmp.Sub("poses.txt"), text);
  const Imported r = Import(tmp);
  ExpectPoses(r, poses);  // img1, img2, ..., img10, img11
  EXPECT_TRUE(AnyNoteHas(r.notes, "4x4 matrices, row-major"));
  EXPECT_TRUE(AnyNoteHas(r.notes, "choice: lengths in metres"));
  EXPECT_TRUE(AnyNoteHas(r.notes, "--metres_per_unit=0.001"));
  EXPECT_TRUE(AnyNoteHas(r.notes, "base_from_flange, taken as is"));
  EXPECT_TRUE(AnyNoteHas(r.notes, "--robot_pose=flange_from_base"));
  EXPECT_TRUE(AnyNoteHas(r.notes, "handeye diagnose"));
}

// Millimetres and the inverse direction, told from the numbers; commas,
// a header and comments.
TEST(ImportFolderTest, Millimetres3x4FlangeFromBaseDecided) {
  TempDir tmp;
  const std::vector<Rigid3d> poses = FlangePoses(8);
  WriteImages(tmp, 8);
  std::string text = "r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz\n";
  for (const Rigid3d& p : poses) {
    text += "% pose\n" + Join(RowMajor(p.Inverse(), 3, 1000.0), ", ") + "\n";
  }
  WriteFile(tmp.Sub("robot.csv"), text);
  const Imported r = Import(tmp);
  ExpectPoses(r, poses);
  EXPECT_TRUE(AnyNoteHas(r.notes, "3x4 [R | t]"));
  EXPECT_TRUE(AnyNoteHas(r.notes, "header skipped"));
  EXPECT_TRUE(AnyNoteHas(r.notes, "choice: lengths in millimetres"));
  EXPECT_TRUE(AnyNoteHas(r.notes, "--metres_per_unit=1"));
  EXPECT_TRUE(AnyNoteHas(r.notes, "flange_from_base, inverted here"));
  EXPECT_TRUE(AnyNoteHas(r.notes, "--robot_pose=base_from_flange"));
}

TEST(ImportFolderTest, OverridesWin) {
  TempDir tmp;
  const std::vector<Rigid3d> poses = FlangePoses(6);
  WriteImages(tmp, 6);
  // Written as base_from_flange in decimetres: the numbers would say
  // metres and base_from_flange.
  std::string text;
  for (const Rigid3d& p : poses) {
    text += Join(RowMajor(p.Inverse(), 4, 10.0), " ") + "\n";
  }
  WriteFile(tmp.Sub("poses.txt"), text);
  ImportOptions options;
  options.metres_per_unit = 0.1;
  options.robot_pose = "flange_from_base";
  const Imported r = Import(tmp, options);
  ExpectPoses(r, poses);
  EXPECT_TRUE(AnyNoteHas(r.notes, "0.1 m per unit (given)"));
  EXPECT_TRUE(AnyNoteHas(r.notes, "flange_from_base, inverted here (given)"));
}

TEST(ImportFolderTest, ColumnMajor4x4AndRowsOfFour) {
  for (const bool column_major : {true, false}) {
    SCOPED_TRACE(column_major);
    TempDir tmp;
    const std::vector<Rigid3d> poses = FlangePoses(5);
    WriteImages(tmp, 5);
    std::string text;
    for (const Rigid3d& p : poses) {
      const Eigen::Matrix4d m = p.Matrix();
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
          text += Number(column_major ? m(c, r) : m(r, c)) + " ";
          // Row-major as four lines of four (Tabb's layout).
          if (!column_major && c == 3) text += "\n";
        }
      }
      text += "\n";
    }
    WriteFile(tmp.Sub("poses.txt"), text);
    const Imported r = Import(tmp);
    ExpectPoses(r, poses);
    EXPECT_TRUE(AnyNoteHas(r.notes, column_major ? "column-major"
                                                 : "4x4 matrices, row-major"));
  }
}

TEST(ImportFolderTest, QuaternionEitherOrder) {
  for (const bool position_first : {true, false}) {
    SCOPED_TRACE(position_first);
    TempDir tmp;
    const std::vector<Rigid3d> poses = FlangePoses(6);
    WriteImages(tmp, 6);
    std::string text;
    for (const Rigid3d& p : poses) {
      const Eigen::Quaterniond q(p.RotationMatrix());
      const Eigen::Vector3d& t = p.translation;
      text += position_first
                  ? Join({t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}, " ")
                  : Join({q.w(), q.x(), q.y(), q.z(), t.x(), t.y(), t.z()},
                         "; ");
      text += "\n";
    }
    WriteFile(tmp.Sub("poses.txt"), text);
    const Imported r = Import(tmp);
    ExpectPoses(r, poses);
    EXPECT_TRUE(AnyNoteHas(r.notes, position_first
                                        ? "choice: quaternion order xyzw"
                                        : "choice: quaternion order wxyz"));
    EXPECT_TRUE(AnyNoteHas(r.notes, "--quaternion_order="));
  }
}

TEST(ImportFolderTest, QuaternionOrderGiven) {
  TempDir tmp;
  const std::vector<Rigid3d> poses = FlangePoses(6);
  WriteImages(tmp, 6);
  std::string text;
  for (const Rigid3d& p : poses) {
    const Eigen::Quaterniond q(p.RotationMatrix());
    const Eigen::Vector3d& t = p.translation;
    text += Join({t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()}, ",") + "\n";
  }
  WriteFile(tmp.Sub("poses.txt"), text);
  ImportOptions options;
  options.quaternion_order = "wxyz";
  ExpectPoses(Import(tmp, options), poses);
}

// One pose file per image (same stem), 6 numbers: a UR pose (metres, a
// rotation vector in radians).
TEST(ImportFolderTest, RotationVectorFilePerImage) {
  TempDir tmp;
  const std::vector<Rigid3d> poses = FlangePoses(7);
  WriteImages(tmp, 7, "images/");
  for (int i = 0; i < 7; ++i) {
    const Eigen::Vector3d w = LogSO3(poses[i].RotationMatrix());
    const Eigen::Vector3d& t = poses[i].translation;
    WriteFile(tmp.Sub("poses/img" + std::to_string(i + 1) + ".txt"),
              "# x y z rx ry rz\n" + Join({t.x(), t.y(), t.z()}, " ") + "\n" +
                  Join({w.x(), w.y(), w.z()}, " ") + "\n");
  }
  const Imported r = Import(tmp);
  ExpectPoses(r, poses);
  EXPECT_TRUE(AnyNoteHas(r.notes, "one file per image"));
  EXPECT_TRUE(AnyNoteHas(r.notes, "choice: angle unit rad"));
  EXPECT_TRUE(AnyNoteHas(r.notes, "choice: rotation rotvec"));
  EXPECT_TRUE(AnyNoteHas(r.notes, "--rotation="));
}

// A controller's X Y Z + Euler angles in degrees and millimetres: roll,
// pitch, yaw about the fixed axes (decided), or given as intrinsic Z Y X.
TEST(ImportFolderTest, EulerDegreesMillimetres) {
  for (const std::string& rotation : {std::string(""), std::string("euler_ZYX")}) {
    SCOPED_TRACE(rotation);
    TempDir tmp;
    const std::vector<Rigid3d> poses = FlangePoses(6);
    WriteImages(tmp, 6);
    std::string text;
    for (const Rigid3d& p : poses) {
      // R = Rz(yaw) Ry(pitch) Rx(roll).
      const Eigen::Vector3d ypr =
          p.RotationMatrix().eulerAngles(2, 1, 0) * 180.0 / M_PI;
      const Eigen::Vector3d t = 1000.0 * p.translation;
      text += rotation.empty()
                  ? Join({t.x(), t.y(), t.z(), ypr[2], ypr[1], ypr[0]}, " ")
                  : Join({t.x(), t.y(), t.z(), ypr[0], ypr[1], ypr[2]}, " ");
      text += "\n";
    }
    WriteFile(tmp.Sub("poses.txt"), text);
    ImportOptions options;
    options.rotation = rotation;
    const Imported r = Import(tmp, options);
    ExpectPoses(r, poses);
    EXPECT_TRUE(AnyNoteHas(r.notes, "choice: angle unit deg"));
    EXPECT_TRUE(AnyNoteHas(r.notes, rotation.empty()
                                        ? "choice: rotation euler_xyz ("
                                        : "choice: rotation euler_ZYX (given"));
    EXPECT_TRUE(AnyNoteHas(r.notes, "choice: lengths in millimetres"));
  }
}

TEST(ImportFolderTest, ImagesByGlob) {
  TempDir tmp;
  const std::vector<Rigid3d> poses = FlangePoses(3);
  WriteImages(tmp, 3, "cam0/");
  WritePng(tmp.Sub("cam1/img1.png"), 8, 6);
  std::string text;
  for (const Rigid3d& p : poses) text += Join(RowMajor(p, 4, 1.0), " ") + "\n";
  WriteFile(tmp.Sub("meta/robot.txt"), text);
  ImportOptions options;
  options.images = "cam0/*.png";
  options.poses = "meta/robot.txt";
  ExpectPoses(Import(tmp, options), poses);
}

TEST(ImportFolderTest, RefusalsNameFileAndLine) {
  const std::vector<Rigid3d> poses = FlangePoses(3);
  const std::string m0 = Join(RowMajor(poses[0], 4, 1.0), " ");
  const std::string m1 = Join(RowMajor(poses[1], 4, 1.0), " ");
  Eigen::Matrix4d skewed = poses[2].Matrix();
  skewed(0, 0) += 0.05;
  std::string bad_rotation;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) bad_rotation += Number(skewed(r, c)) + " ";
  }
  const struct {
    std::string text;
    int images;
    std::string message;
  } cases[] = {
      {"# c\n1 2 3 4 5 6 7 8\n", 1, "poses.txt:2: 8 numbers; a pose has 16 or 12"},
      {m0 + "\n" + m1 + "\n0.1 0.2 0.3 0 0 0 1\n", 3,
       "poses.txt:3: 7 numbers, the poses before have 16"},
      {m0 + "\n\n" + m1 + " abc\n", 2, "poses.txt:3: 'abc' is not a number"},
      {m0 + "\n" + bad_rotation + "\n", 2,
       "poses.txt:2: the rotation block is not a rotation"},
      {m0 + "\n" + m1 + "\n", 3, "2 poses but 3 images"},
      {"0.1 0.2 0.3 0.5 0.5 0.5 0.4\n", 1,
       "poses.txt:1: 7 numbers (position + quaternion) but neither"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.message);
    TempDir tmp;
    WriteImages(tmp, c.images);
    WriteFile(tmp.Sub("poses.txt"), c.text);
    const Imported r = Import(tmp);
    EXPECT_FALSE(r.ok);
    EXPECT_THAT(r.error, HasSubstr(c.message));
  }
}

TEST(ImportFolderTest, MissingOrAmbiguousPoseFilesRefused) {
  TempDir tmp;
  WriteImages(tmp, 2);
  WriteFile(tmp.Sub("a.txt"), "1\n");
  WriteFile(tmp.Sub("b.txt"), "1\n");
  Imported r = Import(tmp);
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.error, HasSubstr("2 candidate pose files: a.txt b.txt"));
  EXPECT_THAT(r.error, HasSubstr("--poses=FILE"));
  TempDir empty;
  r = Import(empty);
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.error, HasSubstr("no images"));
  ImportOptions bad;
  bad.rotation = "euler_xxy";
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("--rotation"));
}

// The image size from the headers of the formats a folder may hold beyond
// PNG and JPEG: TIFF in both byte orders (SHORT and LONG fields) and WebP's
// three chunk kinds, bytes laid out here from the formats' specifications.
TEST(ImportFolderTest, ImageSizeFromTiffAndWebpHeaders) {
  TempDir tmp;
  auto le16 = [](int v) { return std::string{char(v & 255), char(v >> 8)}; };
  auto le32 = [&](uint32_t v) { return le16(v & 0xFFFF) + le16(v >> 16); };
  auto be16 = [](int v) { return std::string{char(v >> 8), char(v & 255)}; };
  auto be32 = [&](uint32_t v) { return be16(v >> 16) + be16(v & 0xFFFF); };
  // II*: IFD at 8 with 3 entries: 254 (skipped), 256 SHORT 640, 257 LONG 480.
  std::string tiff_le = std::string("II") + le16(42) + le32(8) + le16(3) +
                        le16(254) + le16(4) + le32(1) + le32(0) + le16(256) +
                        le16(3) + le32(1) + le16(640) + le16(0) + le16(257) +
                        le16(4) + le32(1) + le32(480) + le32(0);
  std::string tiff_be = std::string("MM") + be16(42) + be32(8) + be16(2) +
                        be16(256) + be16(4) + be32(1) + be32(1600) +
                        be16(257) + be16(3) + be32(1) + be16(1200) + be16(0) +
                        be32(0);
  const std::string riff = "RIFF" + le32(100) + "WEBP";
  // VP8L: signature 0x2f, then 14 bits width - 1, 14 bits height - 1.
  const uint32_t bits = (320 - 1) | ((240 - 1) << 14);
  std::string lossless = riff + "VP8L" + le32(50) + char(0x2F) + le32(bits) +
                         std::string(8, '\0');
  // VP8: 3-byte frame tag, start code 9d 01 2a, 14-bit width and height.
  std::string lossy = riff + "VP8 " + le32(50) + std::string(3, '\0') +
                      "\x9d\x01\x2a" + le16(1280) + le16(720) +
                      std::string(4, '\0');
  // VP8X: flags and 3 reserved bytes, then 24-bit width - 1, height - 1.
  std::string extended = riff + "VP8X" + le32(10) + std::string(4, '\0') +
                         le16(2047) + char(0) + le16(1023) + char(0) +
                         std::string(4, '\0');
  const struct {
    std::string name, bytes;
    int width, height;
  } cases[] = {{"le.tif", tiff_le, 640, 480},
               {"be.tiff", tiff_be, 1600, 1200},
               {"lossless.webp", lossless, 320, 240},
               {"lossy.webp", lossy, 1280, 720},
               {"extended.webp", extended, 2048, 1024}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    WriteFile(tmp.Sub(c.name), c.bytes);
    int w = 0, h = 0;
    EXPECT_TRUE(internal::ReadImageSize(tmp.Sub(c.name), &w, &h));
    EXPECT_EQ(w, c.width);
    EXPECT_EQ(h, c.height);
  }
  WriteFile(tmp.Sub("short.tif"), tiff_le.substr(0, 14));
  int w = 0, h = 0;
  EXPECT_FALSE(internal::ReadImageSize(tmp.Sub("short.tif"), &w, &h));
}

}  // namespace
}  // namespace handeye
