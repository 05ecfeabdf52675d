// Each importer end to end, as a user runs it: a fixture is written in the
// importer's layout from a simulated scene with a known truth (robot poses,
// the camera's intrinsics, images rendered by io/vision/render.h), then
// `handeye import` -> `handeye detect` -> `handeye calibrate` run on it, and
// the calibrated X and Y must be the truth within five of the standard
// deviations calibrate reports (plus a floor for the renderer's few
// hundredths of a pixel of corner bias). A wrong pose direction, unit or
// target frame in an importer moves the answer by centimetres or degrees.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/rotation.h"
#include "io/formats/dataset_io.h"
#include "io/formats/result_io.h"
#include "io/vision/image_file.h"
#include "io/vision/render.h"
#include "tests/tools/cli/cli_test_util.h"
#include "tests/tools/cli/import_scene.h"

namespace handeye {
namespace {

namespace fs = std::filesystem;
using namespace import_scene;  // NOLINT: the shared scene helpers

// ---- Layouts -----------------------------------------------------------

// vpPoseVector::saveYAML of `pose`: [tx ty tz tux tuy tuz].
std::string VispPose(const Rigid3d& pose) {
  const Eigen::Vector3d tu = LogSO3(pose.RotationMatrix());
  std::string text = "rows: 6\ncols: 1\ndata:\n";
  for (double v : {pose.translation.x(), pose.translation.y(),
                   pose.translation.z(), tu.x(), tu.y(), tu.z()}) {
    text += "  - [" + Number(v) + "]\n";
  }
  return text;
}

std::string VispCameraXml(const CameraModel& c) {
  return "<?xml version=\"1.0\"?>\n<root>\n  <camera>\n"
         "    <name>Camera</name>\n"
         "    <image_width>" + std::to_string(c.width) + "</image_width>\n"
         "    <image_height>" + std::to_string(c.height) + "</image_height>\n"
         "    <model>\n"
         "      <type>perspectiveProjWithoutDistortion</type>\n"
         "      <px>" + Number(c.fx) + "</px>\n"
         "      <py>" + Number(c.fy) + "</py>\n"
         "      <u0>" + Number(c.cx) + "</u0>\n"
         "      <v0>" + Number(c.cy) + "</v0>\n"
         "    </model>\n  </camera>\n</root>\n";
}

// ViSP's data folder: franka_pose_rPe_N.yaml (rMe = base_from_flange),
// franka_image-N.png, franka_camera.xml and the target description.
void WriteVisp(const Scene& s, const std::string& dir,
               const std::string& target_text) {
  for (size_t i = 0; i < s.base_from_flange.size(); ++i) {
    const std::string n = std::to_string(i + 1);
    WriteText(dir + "/franka_pose_rPe_" + n + ".yaml",
              VispPose(s.base_from_flange[i]));
    WriteImage(s, static_cast<int>(i), dir + "/franka_image-" + n + ".png");
  }
  WriteText(dir + "/franka_camera.xml", VispCameraXml(s.camera));
  WriteText(dir + "/" +
                (s.target.type == TargetType::kMarker ? "apriltag-data.txt"
                                                      : "chessboard-data.txt"),
            target_text);
}

// RWHE-Calib: robot_cali.txt holds flange_from_base 4x4 blocks in
// millimetres; calibration_object.txt the chessboard (inner corners, mm);
// images/camera0/imageN.png. No intrinsics: calibrate estimates them.
void WriteTabb(const Scene& s, const std::string& dir) {
  std::string cali = std::to_string(s.base_from_flange.size()) + "\n";
  for (size_t i = 0; i < s.base_from_flange.size(); ++i) {
    Eigen::Matrix4d m = s.base_from_flange[i].Inverse().Matrix();
    m.block<3, 1>(0, 3) *= 1000.0;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) cali += Number(m(r, c)) + (c < 3 ? " " : "\n");
    }
    cali += "\n";
    char name[32];
    std::snprintf(name, sizeof(name), "image%02zu.png", i);
    WriteImage(s, static_cast<int>(i), dir + "/images/camera0/" + name);
  }
  WriteText(dir + "/robot_cali.txt", cali);
  WriteText(dir + "/calibration_object.txt",
            "chess_mm_height " + Number(1e3 * s.target.square) +
                "\nchess_mm_width " + Number(1e3 * s.target.square) +
                "\nchess_height " + std::to_string(s.target.rows) +
                "\nchess_width " + std::to_string(s.target.cols) + "\n");
}

// ROS-Industrial industrial_calibration: cal_data.yaml lists {pose, image};
// each pose file is {x, y, z, qx, qy, qz, qw} of base_from_flange (tool0 in
// the base); the intrinsics and a ChArUco target_finder (dictionary 10 is
// DICT_6X6_250) in the same file; static_camera for eye-to-hand.
void WriteIndustrial(const Scene& s, const std::string& dir) {
  std::string cal = "data:\n";
  for (size_t i = 0; i < s.base_from_flange.size(); ++i) {
    const std::string n = std::to_string(i);
    const Rigid3d& p = s.base_from_flange[i];
    const Eigen::Quaterniond q(p.RotationMatrix());
    WriteText(dir + "/poses/" + n + ".yaml",
              "x: " + Number(p.translation.x()) + "\ny: " +
                  Number(p.translation.y()) + "\nz: " +
                  Number(p.translation.z()) + "\nqx: " + Number(q.x()) +
                  "\nqy: " + Number(q.y()) + "\nqz: " + Number(q.z()) +
                  "\nqw: " + Number(q.w()) + "\n");
    WriteImage(s, static_cast<int>(i), dir + "/images/" + n + ".png");
    cal += "  - pose: poses/" + n + ".yaml\n    image: images/" + n + ".png\n";
  }
  cal += "target_finder:\n  type: CharucoGridTargetFinder\n  rows: " +
         std::to_string(s.target.rows) + "\n  cols: " +
         std::to_string(s.target.cols) + "\n  chessboard_dim: " +
         Number(s.target.square) + "\n  aruco_marker_dim: " +
         Number(s.target.marker) + "\n  dictionary: 10\n";
  cal += "intrinsics:\n  fx: " + Number(s.camera.fx) + "\n  fy: " +
         Number(s.camera.fy) + "\n  cx: " + Number(s.camera.cx) +
         "\n  cy: " + Number(s.camera.cy) + "\n";
  cal += std::string("static_camera: ") +
         (s.setup == Setup::kEyeToHand ? "true" : "false") + "\n";
  WriteText(dir + "/cal_data.yaml", cal);
}

// A CSV of base_from_flange rows (id,x,y,z,qx,qy,qz,qw, metres, w last;
// the columns shuffled under a header) and images/<id>.png beside it. The
// target and camera come from the command line: a CSV has neither.
void WriteCsv(const Scene& s, const std::string& dir) {
  std::string csv = "# robot poses\nqw,id,x,y,z,qx,qy,qz\n";
  for (size_t i = 0; i < s.base_from_flange.size(); ++i) {
    char id[16];
    std::snprintf(id, sizeof(id), "view%02zu", i);
    const Rigid3d& p = s.base_from_flange[i];
    const Eigen::Quaterniond q(p.RotationMatrix());
    csv += Number(q.w()) + "," + id + "," + Number(p.translation.x()) + "," +
           Number(p.translation.y()) + "," + Number(p.translation.z()) + "," +
           Number(q.x()) + "," + Number(q.y()) + "," + Number(q.z()) + "\n";
    WriteImage(s, static_cast<int>(i), dir + "/images/" + id + ".png");
  }
  WriteText(dir + "/poses.csv", csv);
}

// ---- The chain -----------------------------------------------------------

class ImportChainTest : public ImportChainFixture {
 protected:
  ImportChainTest() : ImportChainFixture("import_chain") {}
};

TEST_F(ImportChainTest, VispEyeInHandChessboard) {
  const Scene s = MakeScene(Setup::kEyeInHand, Chessboard(), 10, 0.5);
  const std::string in = Path("data-eye-in-hand");
  WriteVisp(s, in, "Chessboard\n9 x 6\nsquare size: 0.025 m\n");
  ExpectScene(Chain("--from=visp --in=" + in), s, 0.005, 0.05);
}

// The AprilTag of ViSP's eye-to-hand folders: a `marker` target, its id
// given on the command line (ViSP's files do not record it).
TEST_F(ImportChainTest, VispEyeToHandAprilTag) {
  TargetSpec tag;
  tag.type = TargetType::kMarker;
  tag.dictionary = "DICT_APRILTAG_36h11";
  tag.marker = 0.08;
  tag.marker_id = 10;
  const Scene s = MakeScene(Setup::kEyeToHand, tag, 12, 0.5);
  const std::string in = Path("data-eye-to-hand");
  WriteVisp(s, in, "36h11 Apriltag\nsize: 0.08 m\n");
  ExpectScene(Chain("--from=visp --marker_id=10 --in=" + in), s, 0.02, 0.2);
}

TargetSpec AprilTag(int id) {
  TargetSpec tag;
  tag.type = TargetType::kMarker;
  tag.dictionary = "DICT_APRILTAG_36h11";
  tag.marker = 0.08;
  tag.marker_id = id;
  return tag;
}

// Without --marker_id the importer takes the one tag id the first image
// shows, and says so.
TEST_F(ImportChainTest, VispEyeToHandAprilTagIdFromTheImages) {
  const Scene s = MakeScene(Setup::kEyeToHand, AprilTag(10), 12, 0.5);
  const std::string in = Path("data-eye-to-hand");
  WriteVisp(s, in, "36h11 Apriltag\nsize: 0.08 m\n");
  ExpectScene(Chain("--from=visp --in=" + in), s, 0.02, 0.2);
  EXPECT_THAT(import_run.out,
              ::testing::HasSubstr("id 10 (the only tag of "
                                   "DICT_APRILTAG_36h11 seen in "
                                   "franka_image-1.png"));
}

// Two tags in the images: which one is the target is not guessed.
TEST_F(ImportChainTest, VispAprilTagSeveralIdsRefused) {
  const Scene s = MakeScene(Setup::kEyeToHand, AprilTag(10), 3, 0.3);
  const std::string in = Path("data-eye-to-hand");
  WriteVisp(s, in, "36h11 Apriltag\nsize: 0.08 m\n");
  // Image 1 shows tag 3 too, beside tag 10 (the render's background is
  // white, so the darker of the two renders shows both).
  cv::Mat first, second;
  std::string error;
  RenderOptions options;
  ASSERT_TRUE(RenderTarget(s.camera, s.target, s.camera_from_target[0],
                           options, &first, &error))
      << error;
  const Rigid3d beside =
      s.camera_from_target[0] *
      Pose({0.0, 0.0, 0.0}, {0.12, 0.0, 0.0});
  ASSERT_TRUE(RenderTarget(s.camera, AprilTag(3), beside, options, &second,
                           &error))
      << error;
  ASSERT_TRUE(WritePngFile(in + "/franka_image-1.png", cv::min(first, second),
                           &error))
      << error;
  const testing::RunResult r =
      Run("import --from=visp --in=" + in + " --out=" + Path("out"));
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.err, ::testing::HasSubstr(
                         "franka_image-1.png shows several tags of "
                         "DICT_APRILTAG_36h11 (ids 3, 10)"));
  EXPECT_THAT(r.err, ::testing::HasSubstr("--marker_id=N"));
  EXPECT_FALSE(fs::exists(Path("out/dataset.yaml")));
}

// Every view set aside (the wrong tag id): calibrate names the cause, not
// what the closed form makes of no views.
TEST_F(ImportChainTest, VispWrongTagIdSaysWhyTheViewsWereSetAside) {
  const Scene s = MakeScene(Setup::kEyeToHand, AprilTag(10), 4, 0.5);
  const std::string in = Path("data-eye-to-hand");
  WriteVisp(s, in, "36h11 Apriltag\nsize: 0.08 m\n");
  ASSERT_EQ(Run("import --from=visp --marker_id=3 --in=" + in +
                " --out=" + Path("imported"))
                .exit_code,
            0);
  const testing::RunResult r =
      Run("calibrate --dataset=" + Path("imported/dataset.yaml") +
          " --out=" + Path("calibrated") + " --noloo");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("0 of 4 views usable"));
  EXPECT_THAT(r.err, ::testing::HasSubstr(
                         "marker 3 of DICT_APRILTAG_36h11 not found "
                         "(markers seen: 10)"));
  EXPECT_THAT(r.err, ::testing::Not(::testing::HasSubstr("degenerate")));
}

TEST_F(ImportChainTest, TabbChessboardWithoutIntrinsics) {
  const Scene s = MakeScene(Setup::kEyeInHand, Chessboard(), 12, 0.6);
  const std::string in = Path("tabb");
  WriteTabb(s, in);
  ExpectScene(Chain("--from=tabb --in=" + in), s, 0.01, 0.1);
}

TEST_F(ImportChainTest, IndustrialCalibrationCharucoStaticCamera) {
  TargetSpec charuco;
  charuco.type = TargetType::kCharuco;
  charuco.cols = 5;
  charuco.rows = 7;
  charuco.square = 0.03;
  charuco.marker = 0.022;
  charuco.dictionary = "DICT_6X6_250";
  const Scene s = MakeScene(Setup::kEyeToHand, charuco, 10, 0.5);
  const std::string in = Path("rct");
  WriteIndustrial(s, in);
  ExpectScene(Chain("--from=industrial_calibration --in=" + in), s, 0.01,
              0.1);
}

// A CSV of images becomes a dataset with the target and the intrinsics of
// the command line.
TEST_F(ImportChainTest, CsvEyeInHandTargetAndIntrinsicsByFlags) {
  const Scene s = MakeScene(Setup::kEyeInHand, Chessboard(), 10, 0.5);
  const std::string in = Path("csv");
  WriteCsv(s, in);
  ExpectScene(Chain("--from=csv --in=" + in + "/poses.csv --board=chessboard"
                    " --board_cols=9 --board_rows=6 --square_mm=25"
                    " --intrinsics=600,602,321.5,238.25"),
              s, 0.005, 0.05);
  Dataset imported;
  std::string error;
  ASSERT_TRUE(ReadDataset(Path("imported/dataset.yaml"), &imported, nullptr,
                          &error))
      << error;
  ASSERT_TRUE(imported.camera.has_value());
  EXPECT_EQ(imported.camera->width, 640);  // from the images
  EXPECT_EQ(imported.camera->height, 480);
  EXPECT_EQ(imported.camera->fy, 602.0);
  ASSERT_TRUE(imported.target.has_value());
  EXPECT_EQ(imported.target->square, 0.025);
}

// Eye-to-hand by --setup, the intrinsics left to calibrate.
TEST_F(ImportChainTest, CsvEyeToHandTargetByFlagsIntrinsicsCalibrated) {
  const Scene s = MakeScene(Setup::kEyeToHand, Chessboard(), 12, 0.6);
  const std::string in = Path("csv");
  WriteCsv(s, in);
  ExpectScene(Chain("--from=csv --setup=eye_to_hand --in=" + in +
                    "/poses.csv --board_cols=9 --board_rows=6"
                    " --square_mm=25"),
              s, 0.01, 0.1);
}

// The flags' refusals name the flag (exit 2, nothing written).
TEST_F(ImportChainTest, CsvTargetAndCameraFlagsRefused) {
  const std::string in = Path("csv");
  WriteText(in + "/poses.csv", "001,0.4,0.1,0.5,0,0,0,1\n");
  const struct {
    const char* flags;
    const char* message;
  } cases[] = {
      {"--board=charuco", "flag --board: 'charuco' cannot be given by flags"},
      {"--board_cols=1", "flags --board_cols and --board_rows: must be in [2, 1000]"},
      {"--square_mm=0", "flag --square_mm: must be > 0"},
      {"--intrinsics=600,600,320", "flag --intrinsics: expected fx,fy,cx,cy"},
      {"--intrinsics=-1,600,320,240",
       "flag --intrinsics: expected fx,fy,cx,cy"},
      {"--intrinsics=600,600,320,240 --distortion_coeffs=0.1,0.2",
       "flag --distortion_coeffs: expected 4, 5 or 8 numbers"},
      {"--distortion_coeffs=0,0,0,0", "goes with --intrinsics"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.flags);
    const testing::RunResult r =
        Run(std::string("import --from=csv --in=") + in + "/poses.csv " +
            c.flags + " --out=" + Path("refused"));
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_THAT(r.err, ::testing::HasSubstr(c.message));
    EXPECT_FALSE(fs::exists(Path("refused/dataset.yaml")));
  }
}

}  // namespace
}  // namespace handeye
