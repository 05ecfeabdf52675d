// `--from=industrial_calibration` on ROS-Industrial cal_data.yaml layouts
// written here from known poses.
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

}  // namespace
}  // namespace handeye
