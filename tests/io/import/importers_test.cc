// Tests of io/import/importers.h on fixture folders written here, in each public
// layout, from known poses: each importer must give back the same
// base_from_flange after its format's convention (rMe, B_i inverse, ...),
// and name the file and line of a malformed entry.
#include "io/import/importers.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "core/rotation.h"
#include "io/formats/dataset_io.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::RandomRigid;
using testing::Rigid3Near;

// ---- Fixture helpers
// ---------------------------------------------------------

class TempDir {
 public:
  TempDir() {
    const ::testing::TestInfo* info =
        ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::path(::testing::TempDir()) /
            (std::string("handeye_importers_") + info->test_suite_name() + "_" +
             info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string Sub(const std::string& relative) const {
    return (path_ / relative).string();
  }
  std::string Path() const { return path_.string(); }

 private:
  fs::path path_;
};

void WriteFile(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

uint32_t Crc32(const std::string& bytes) {
  uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char c : bytes) {
    crc ^= c;
    for (int k = 0; k < 8; ++k)
      crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::string BigEndian(uint32_t v) {
  std::string s(4, '\0');
  for (int i = 0; i < 4; ++i) s[i] = char((v >> (24 - 8 * i)) & 0xFF);
  return s;
}

// A valid width x height 8-bit grey PNG (zlib "stored" block, no compressor
// needed).
void WritePng(const std::string& path, int width, int height) {
  std::string raw;
  for (int r = 0; r < height; ++r) {
    raw += '\0';  // filter: none
    for (int c = 0; c < width; ++c) raw += char((r * 16 + c * 8) & 0xFF);
  }
  uint32_t a = 1, b = 0;
  for (unsigned char c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  std::string zlib = "\x78\x01";
  zlib += '\x01';  // final stored block
  const uint16_t len = uint16_t(raw.size());
  zlib += char(len & 0xFF);
  zlib += char(len >> 8);
  zlib += char(~len & 0xFF);
  zlib += char((~len >> 8) & 0xFF);
  zlib += raw;
  zlib += BigEndian((b << 16) | a);
  auto chunk = [](const std::string& type, const std::string& data) {
    return BigEndian(uint32_t(data.size())) + type + data +
           BigEndian(Crc32(type + data));
  };
  std::string ihdr = BigEndian(uint32_t(width)) + BigEndian(uint32_t(height));
  ihdr += std::string("\x08\x00\x00\x00\x00", 5);
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) +
                          chunk("IHDR", ihdr) + chunk("IDAT", zlib) +
                          chunk("IEND", "");
  WriteFile(path, png);
}

std::string Number(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

// vpPoseVector::saveYAML's layout.
std::string VispPoseYaml(const Rigid3d& pose) {
  const Eigen::Vector3d tu = LogSO3(pose.RotationMatrix());
  std::ostringstream s;
  s << "rows: 6\ncols: 1\ndata:\n";
  for (int i = 0; i < 3; ++i)
    s << "  - [" << Number(pose.translation[i]) << "]\n";
  for (int i = 0; i < 3; ++i) s << "  - [" << Number(tu[i]) << "]\n";
  return s.str();
}

std::string RctPoseYaml(const Rigid3d& pose, double scale = 1.0) {
  const Eigen::Quaterniond& q = pose.rotation;
  std::ostringstream s;
  s << "x: " << Number(pose.translation.x()) << "\n"
    << "y: " << Number(pose.translation.y()) << "\n"
    << "z: " << Number(pose.translation.z()) << "\n"
    << "qx: " << Number(scale * q.x()) << "\n"
    << "qy: " << Number(scale * q.y()) << "\n"
    << "qz: " << Number(scale * q.z()) << "\n"
    << "qw: " << Number(scale * q.w()) << "\n";
  return s.str();
}

bool AnyNoteHas(const std::vector<std::string>& notes,
                const std::string& text) {
  for (const std::string& n : notes) {
    if (n.find(text) != std::string::npos) return true;
  }
  return false;
}

std::vector<Rigid3d> RandomPoses(int n) {
  std::vector<Rigid3d> poses;
  for (int i = 0; i < n; ++i) poses.push_back(RandomRigid(0.5));
  return poses;
}

constexpr double kTight = 1e-12;

// ---- Dispatch -------------------------------------------------------------

TEST(ImportDatasetTest, UnknownKindIsRefused) {
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  EXPECT_FALSE(ImportDataset("kalibr", "/nonexistent", &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("kalibr"));
  EXPECT_THAT(error, HasSubstr("visp"));
  EXPECT_EQ(ImportKinds().size(), 4u);
}

TEST(ImportDatasetTest, BadOptionsAreRefused) {
  ImportOptions options;
  options.metres_per_unit = -1.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("metres_per_unit"));
}

// ---- ViSP -------------------------------------------------------------------

const char kVispCameraXml[] = R"(<?xml version="1.0"?>
<root>
  <!--This file stores intrinsic camera parameters-->
  <camera>
    <name>Camera</name>
    <image_width>8</image_width>
    <image_height>6</image_height>
    <model>
      <type>perspectiveProjWithoutDistortion</type>
      <px>600</px>
      <py>601</py>
      <u0>320</u0>
      <v0>240</v0>
    </model>
    <model>
      <!--Projection model type-->
      <type>perspectiveProjWithDistortion</type>
      <px>605.5</px>
      <py>606.25</py>
      <u0>321.5</u0>
      <v0>241.75</v0>
      <kud>-0.125</kud>
      <kdu>0.13</kdu>
    </model>
  </camera>
</root>
)";

void WriteVispFolder(const std::string& dir,
                     const std::vector<Rigid3d>& poses,
                     const std::string& prefix) {
  for (size_t i = 0; i < poses.size(); ++i) {
    const std::string n = std::to_string(i + 1);
    WriteFile(dir + "/" + prefix + "pose_rPe_" + n + ".yaml",
              VispPoseYaml(poses[i]));
    WritePng(dir + "/" + prefix + "image-" + n + ".png", 8, 6);
  }
  WriteFile(dir + "/" + prefix + "camera.xml", kVispCameraXml);
}

TEST(ImportVispTest, ChessboardEyeInHand) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data");
  const std::vector<Rigid3d> poses = RandomPoses(3);
  WriteVispFolder(dir, poses, "franka_");
  WriteFile(dir + "/chessboard-data.txt",
            "Chessboard\n9 x 6\nsquare size: 0.0236 m\n");
  const Rigid3d camera_from_target = RandomRigid(0.3);
  WriteFile(dir + "/pose_cPo_2.yaml", VispPoseYaml(camera_from_target));

  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("visp", dir, &d, &notes, &error)) << error;
  EXPECT_EQ(d.setup, Setup::kEyeInHand);
  ASSERT_EQ(d.samples.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const Sample& s = d.samples[i];
    EXPECT_EQ(s.id, std::to_string(i + 1));
    ASSERT_TRUE(s.base_from_flange.has_value());
    EXPECT_THAT(*s.base_from_flange, Rigid3Near(poses[i], kTight, kTight));
    EXPECT_TRUE(fs::path(s.image).is_absolute()) << s.image;
    EXPECT_TRUE(fs::exists(s.image)) << s.image;
    EXPECT_THAT(s.image, HasSubstr("franka_image-" + std::to_string(i + 1)));
  }
  EXPECT_FALSE(d.samples[0].camera_from_target.has_value());
  ASSERT_TRUE(d.samples[1].camera_from_target.has_value());
  EXPECT_THAT(*d.samples[1].camera_from_target,
              Rigid3Near(camera_from_target, kTight, kTight));

  // perspectiveProjWithDistortion wins; kud is OpenCV's k1.
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera->model, CameraModelType::kOpenCv);
  EXPECT_EQ(d.camera->fx, 605.5);
  EXPECT_EQ(d.camera->fy, 606.25);
  EXPECT_EQ(d.camera->cx, 321.5);
  EXPECT_EQ(d.camera->cy, 241.75);
  EXPECT_THAT(d.camera->distortion, ::testing::ElementsAre(-0.125, 0, 0, 0));
  EXPECT_EQ(d.camera->width, 8);
  EXPECT_EQ(d.camera->height, 6);

  ASSERT_TRUE(d.target.has_value());
  EXPECT_EQ(d.target->type, TargetType::kChessboard);
  EXPECT_EQ(d.target->cols, 9);
  EXPECT_EQ(d.target->rows, 6);
  EXPECT_DOUBLE_EQ(d.target->square, 0.0236);

  EXPECT_TRUE(AnyNoteHas(notes, "base_from_flange"));
  EXPECT_TRUE(AnyNoteHas(notes, "kdu"));
  EXPECT_TRUE(AnyNoteHas(notes, "metres"));
}

TEST(ImportVispTest, ProjectionWithDistortionMatchesOpenCvK1) {
  // ViSP: u = u0 + px * x * (1 + kud * r^2); our opencv model with
  // k1 = kud must project identically.
  CameraModel c;
  c.model = CameraModelType::kOpenCv;
  c.fx = 605.5;
  c.fy = 606.25;
  c.cx = 321.5;
  c.cy = 241.75;
  c.distortion = {-0.125, 0, 0, 0};
  const Eigen::Vector3d p(0.12, -0.07, 0.5);
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double factor = 1.0 + c.distortion[0] * (x * x + y * y);
  Eigen::Vector2d uv;
  ASSERT_TRUE(Project(c, p, &uv));
  EXPECT_NEAR(uv.x(), c.cx + c.fx * x * factor, 1e-9);
  EXPECT_NEAR(uv.y(), c.cy + c.fy * y * factor, 1e-9);
}

TEST(ImportVispTest, WithoutDistortionModelIsPinhole) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data");
  WriteFile(dir + "/pose_fPe_4.yaml", VispPoseYaml(Rigid3d::Identity()));
  WriteFile(dir + "/camera.xml", R"(<root><camera><name>Camera</name>
    <model><type>perspectiveProjWithoutDistortion</type>
    <px>500</px><py>501</py><u0>300</u0><v0>200</v0></model>
    </camera></root>)");
  WriteFile(dir + "/board.cfg",
            "BoardSize_Width: 7\nBoardSize_Height: 5\nSquare_Size: 0.03\n"
            "Calibrate_Pattern: CHESSBOARD\n");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("visp", dir, &d, &notes, &error)) << error;
  ASSERT_EQ(d.samples.size(), 1u);
  EXPECT_EQ(d.samples[0].id, "4");
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera->model, CameraModelType::kPinhole);
  EXPECT_TRUE(d.camera->distortion.empty());
  EXPECT_EQ(d.camera->fx, 500);
  ASSERT_TRUE(d.target.has_value());
  EXPECT_EQ(d.target->cols, 7);
  EXPECT_EQ(d.target->rows, 5);
  EXPECT_DOUBLE_EQ(d.target->square, 0.03);
  EXPECT_TRUE(AnyNoteHas(notes, "neither an image"));
}

TEST(ImportVispTest, AprilTagFolderIsEyeToHandWithFourPoints) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data-eye-to-hand");
  WriteVispFolder(dir, RandomPoses(2), "");
  WriteFile(dir + "/apriltag-data.txt", "36h11 Apriltag\nsize: 48 mm\n");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("visp", dir, &d, &notes, &error)) << error;
  EXPECT_EQ(d.setup, Setup::kEyeToHand);
  ASSERT_TRUE(d.target.has_value());
  EXPECT_EQ(d.target->type, TargetType::kPoints);
  EXPECT_EQ(d.target->dictionary, "DICT_APRILTAG_36h11");
  ASSERT_EQ(d.target->points.size(), 4u);
  // OpenCV's top-left corner (-h, h) turned 180 deg about z.
  EXPECT_TRUE(d.target->points[0].isApprox(Eigen::Vector3d(0.024, -0.024, 0)));
  EXPECT_TRUE(d.target->points[2].isApprox(Eigen::Vector3d(-0.024, 0.024, 0)));
}

TEST(ImportVispTest, SetupOverride) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data");
  WriteVispFolder(dir, RandomPoses(1), "");
  ImportOptions options;
  options.setup = Setup::kEyeToHand;
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("visp", dir, options, &d, &notes, &error)) << error;
  EXPECT_EQ(d.setup, Setup::kEyeToHand);
}

TEST(ImportVispTest, MalformedPoseNamesFileAndLine) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data");
  WriteVispFolder(dir, RandomPoses(2), "");
  WriteFile(dir + "/pose_rPe_2.yaml",
            "rows: 6\ncols: 1\ndata:\n  - [0.1]\n  - [0.2]\n  - [abc]\n"
            "  - [0]\n  - [0]\n  - [0]\n");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  EXPECT_FALSE(ImportDataset("visp", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("pose_rPe_2.yaml:6"));
  EXPECT_THAT(error, HasSubstr("abc"));
}

TEST(ImportVispTest, WrongNumberOfValuesAndBadXml) {
  TempDir tmp;
  const std::string dir = tmp.Sub("data");
  WriteFile(dir + "/pose_rPe_1.yaml", "rows: 6\ncols: 1\ndata:\n  - [0.1]\n");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  EXPECT_FALSE(ImportDataset("visp", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("pose_rPe_1.yaml"));
  EXPECT_THAT(error, HasSubstr("6 values"));

  WriteFile(dir + "/pose_rPe_1.yaml", VispPoseYaml(Rigid3d::Identity()));
  WriteFile(dir + "/camera.xml",
            "<root>\n<camera>\n<model><px>1</py></model>\n</camera></root>");
  EXPECT_FALSE(ImportDataset("visp", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("camera.xml"));
  EXPECT_THAT(error, HasSubstr("line 3"));
}

TEST(ImportVispTest, EmptyFolderIsRefused) {
  TempDir tmp;
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  EXPECT_FALSE(ImportDataset("visp", tmp.Path(), &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("pose_rPe"));
}

// ---- industrial_calibration
// ---------------------------------------------------

void WriteRctFolder(const std::string& dir,
                    const std::vector<Rigid3d>& poses,
                    const std::string& extra) {
  std::string cal = "data:\n";
  for (size_t i = 0; i < poses.size(); ++i) {
    const std::string n = std::to_string(i);
    cal += "  - pose: poses/" + n + ".yaml\n    image: images/" + n + ".png\n";
    WriteFile(dir + "/poses/" + n + ".yaml",
              RctPoseYaml(poses[i], i == 0 ? 1.001 : 1.0));
    WritePng(dir + "/images/" + n + ".png", 16, 12);
  }
  cal += extra;
  WriteFile(dir + "/cal_data.yaml", cal);
}

TEST(ImportIndustrialTest, CharucoStaticCamera) {
  TempDir tmp;
  const std::string dir = tmp.Sub("set");
  const std::vector<Rigid3d> poses = RandomPoses(3);
  WriteRctFolder(dir, poses, R"(
target_finder:
  type: CharucoGridTargetFinder
  rows: 7
  cols: 5
  chessboard_dim: 0.036195
  aruco_marker_dim: 0.018256
  dictionary: 10  # DICT_6X6_250
homography_threshold: 2.0
intrinsics:
  fx: 1352.0
  fy: 1356.0
  cx: 789.5
  cy: 627.25
camera_mount_to_camera_guess:
  x: -0.02
  y: 1.27
  z: 0.28
  qx: 0.0
  qy: 0.0
  qz: 0.0
  qw: 1.0
static_camera: true
)");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  // The file itself or its folder.
  ASSERT_TRUE(ImportDataset(
      "industrial_calibration", dir + "/cal_data.yaml", &d, &notes, &error))
      << error;
  EXPECT_EQ(d.setup, Setup::kEyeToHand);
  ASSERT_EQ(d.samples.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(d.samples[i].id, std::to_string(i));
    EXPECT_THAT(*d.samples[i].base_from_flange,
                Rigid3Near(poses[i], 1e-12, 1e-12));
    EXPECT_TRUE(fs::exists(d.samples[i].image));
  }
  ASSERT_TRUE(d.target.has_value());
  EXPECT_EQ(d.target->type, TargetType::kCharuco);
  EXPECT_EQ(d.target->cols, 5);
  EXPECT_EQ(d.target->rows, 7);
  EXPECT_DOUBLE_EQ(d.target->square, 0.036195);
  EXPECT_DOUBLE_EQ(d.target->marker, 0.018256);
  EXPECT_EQ(d.target->dictionary, "DICT_6X6_250");
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera->model, CameraModelType::kPinhole);
  EXPECT_EQ(d.camera->fx, 1352.0);
  EXPECT_EQ(d.camera->cy, 627.25);
  EXPECT_EQ(d.camera->width, 16);
  EXPECT_EQ(d.camera->height, 12);
  EXPECT_TRUE(AnyNoteHas(notes, "base_from_camera"));  // the guess
  EXPECT_TRUE(AnyNoteHas(notes, "normalised 1 quaternion"));
  EXPECT_TRUE(AnyNoteHas(notes, "homography_threshold"));

  Dataset from_folder;
  ASSERT_TRUE(ImportDataset(
      "industrial_calibration", dir, &from_folder, &notes, &error))
      << error;
  EXPECT_EQ(from_folder.samples.size(), 3u);
}

TEST(ImportIndustrialTest, CircleGridInSeparateFilesMovingCamera) {
  TempDir tmp;
  const std::string dir = tmp.Sub("set");
  WriteRctFolder(dir, RandomPoses(2), "static_camera: false\n");
  WriteFile(dir + "/target.yaml", R"(target_finder:
  type: rct_ros_tools::ModifiedCircleGridTargetFinderPlugin
  rows: 10
  cols: 9
  spacing: 0.0254
)");
  WriteFile(
      dir + "/camera_intr.yaml",
      "intrinsics:\n  fx: 550.0\n  fy: 551.0\n  cx: 320.0\n  cy: 240.0\n");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  ASSERT_TRUE(ImportDataset("industrial_calibration", dir, &d, &notes, &error))
      << error;
  EXPECT_EQ(d.setup, Setup::kEyeInHand);
  ASSERT_TRUE(d.target.has_value());
  EXPECT_EQ(d.target->type, TargetType::kCircles);
  EXPECT_EQ(d.target->cols, 9);
  EXPECT_EQ(d.target->rows, 10);
  EXPECT_DOUBLE_EQ(d.target->square, 0.0254);
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_EQ(d.camera->fy, 551.0);
  EXPECT_TRUE(AnyNoteHas(notes, "large origin dot"));
}

TEST(ImportIndustrialTest, MalformedPoseNamesFileAndLine) {
  TempDir tmp;
  const std::string dir = tmp.Sub("set");
  WriteRctFolder(dir, RandomPoses(2), "static_camera: true\n");
  WriteFile(dir + "/poses/1.yaml",
            "x: 0.1\ny: 0.2\nz: 0.3\nqx: 0\nqy: 0\nqz: oops\nqw: 1\n");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  EXPECT_FALSE(
      ImportDataset("industrial_calibration", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("poses/1.yaml:6"));
  EXPECT_THAT(error, HasSubstr("qz"));

  WriteFile(dir + "/poses/1.yaml", "x: 0.1\ny: 0.2\nz: 0.3\nqx: 0\nqy: 0\n");
  EXPECT_FALSE(
      ImportDataset("industrial_calibration", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("poses/1.yaml"));
  EXPECT_THAT(error, HasSubstr("'qz'"));

  WriteFile(dir + "/poses/1.yaml",
            "x: 0\ny: 0\nz: 0\nqx: 0\nqy: 0\nqz: 0\nqw: 0\n");
  EXPECT_FALSE(
      ImportDataset("industrial_calibration", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("zero"));
}

TEST(ImportIndustrialTest, MissingImageIsRefused) {
  TempDir tmp;
  const std::string dir = tmp.Sub("set");
  WriteRctFolder(dir, RandomPoses(2), "static_camera: true\n");
  fs::remove(dir + "/images/1.png");
  Dataset d;
  std::vector<std::string> notes;
  std::string error;
  EXPECT_FALSE(
      ImportDataset("industrial_calibration", dir, &d, &notes, &error));
  EXPECT_THAT(error, HasSubstr("cal_data.yaml:5"));
  EXPECT_THAT(error, HasSubstr("images/1.png"));
}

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

// ---- CSV
// ------------------------------------------------------------------------

std::string CsvRow(const std::string& id, const Rigid3d& p) {
  const Eigen::Quaterniond& q = p.rotation;
  return id + "," + Number(p.translation.x()) + "," +
         Number(p.translation.y()) + "," + Number(p.translation.z()) + "," +
         Number(q.x()) + "," + Number(q.y()) + "," + Number(q.z()) + "," +
         Number(q.w()) + "\n";
}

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
  EXPECT_THAT(error, HasSubstr("does not validate"));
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
