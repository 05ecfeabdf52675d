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

namespace handeye {
namespace {

namespace fs = std::filesystem;

// One simulated setup: the truth and, per view, the robot pose and the
// camera_from_target the image is rendered at.
struct Scene {
  Setup setup = Setup::kEyeInHand;
  CameraModel camera;
  TargetSpec target;
  Rigid3d robot_side;  // flange_from_camera | flange_from_target
  Rigid3d world_side;  // base_from_target | base_from_camera
  std::vector<Rigid3d> base_from_flange;
  std::vector<Rigid3d> camera_from_target;
};

CameraModel PinholeCamera() {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.model = CameraModelType::kPinhole;
  camera.fx = 600.0;
  camera.fy = 602.0;
  camera.cx = 321.5;
  camera.cy = 238.25;
  return camera;
}

Rigid3d Pose(const Eigen::Vector3d& rotvec, const Eigen::Vector3d& t) {
  return Rigid3d::FromRotationTranslation(ExpSO3(rotvec), t);
}

// `views` views of the target's centre from 0.40..0.50 m, tilted by up to
// `max_tilt` rad about in-plane axes spread around the circle and rolled
// about the optical axis, so that the robot's rotations are diverse.
Scene MakeScene(Setup setup, const TargetSpec& target, int views,
                double max_tilt) {
  Scene s;
  s.setup = setup;
  s.camera = PinholeCamera();
  s.target = target;
  if (setup == Setup::kEyeInHand) {
    s.robot_side = Pose({0.02, -0.03, 1.55}, {0.05, -0.03, 0.04});
    s.world_side = Pose({2.2, -2.2, 0.02}, {0.55, 0.12, 0.09});
  } else {
    s.robot_side = Pose({0.01, 1.57, 0.02}, {0.02, -0.005, 0.06});
    s.world_side = Pose({1.2, -1.2, 1.2}, {0.95, -0.05, 0.48});
  }
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  const std::vector<Eigen::Vector3d> corners = CornersInTarget(target);
  for (const Eigen::Vector3d& p : corners) centre += p / corners.size();
  for (int i = 0; i < views; ++i) {
    const double a = 2.0 * M_PI * i / views;
    const double tilt = max_tilt * (0.5 + 0.5 * ((i % 3) / 2.0));
    const double roll = 0.4 * std::sin(1.7 * i);
    const Eigen::Matrix3d r =
        (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(a), std::sin(a), 0)))
            .toRotationMatrix();
    const Eigen::Vector3d at(0.01 * std::cos(3.0 * a), 0.01 * std::sin(2.0 * a),
                             0.40 + 0.1 * (i % 4) / 3.0);
    const Rigid3d camera_from_target =
        Rigid3d::FromRotationTranslation(r, at - r * centre);
    s.camera_from_target.push_back(camera_from_target);
    if (setup == Setup::kEyeInHand) {
      // base_from_target = base_from_flange * flange_from_camera * cTt.
      s.base_from_flange.push_back(s.world_side * camera_from_target.Inverse() *
                                   s.robot_side.Inverse());
    } else {
      // base_from_camera * cTt = base_from_flange * flange_from_target.
      s.base_from_flange.push_back(s.world_side * camera_from_target *
                                   s.robot_side.Inverse());
    }
  }
  return s;
}

void WriteText(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Renders view `i` (a little blur and sensor noise) as a PNG.
void WriteImage(const Scene& s, int i, const std::string& path) {
  RenderOptions options;
  options.blur_sigma_px = 0.6;
  options.noise_sigma = 2.0;
  options.seed = 100 + i;
  cv::Mat image;
  std::string error;
  ASSERT_TRUE(RenderTarget(s.camera, s.target, s.camera_from_target[i],
                           options, &image, &error))
      << error;
  fs::create_directories(fs::path(path).parent_path());
  ASSERT_TRUE(WritePngFile(path, image, &error)) << error;
}

std::string Number(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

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

class ImportChainTest : public testing::CliTest {
 protected:
  ImportChainTest() : CliTest("import_chain") {}

  // import -> detect -> calibrate; returns the result (test failure and an
  // empty result when a step fails).
  CalibrationResult Chain(const std::string& import_args) {
    CalibrationResult result;
    const testing::RunResult import =
        Run("import " + import_args + " --out=" + Path("imported"));
    EXPECT_EQ(import.exit_code, 0) << import.err << import.out;
    if (import.exit_code != 0) return result;
    const testing::RunResult detect =
        Run("detect --dataset=" + Path("imported/dataset.yaml") +
            " --out=" + Path("detected"));
    EXPECT_EQ(detect.exit_code, 0) << detect.err << detect.out;
    if (detect.exit_code != 0) return result;
    const testing::RunResult calibrate =
        Run("calibrate --dataset=" + Path("detected/dataset.yaml") +
            " --out=" + Path("calibrated") + " --noloo");
    EXPECT_EQ(calibrate.exit_code, 0) << calibrate.err << calibrate.out;
    if (calibrate.exit_code != 0) return result;
    std::string error;
    EXPECT_TRUE(ReadResult(Path("calibrated/result.yaml"), &result, nullptr,
                           &error))
        << error;
    return result;
  }
};

double StdOf(const CalibrationResult& result, const std::string& name) {
  for (const ResultParameter& p : result.uncertainty->parameters) {
    if (p.name == name) return p.stddev;
  }
  ADD_FAILURE() << "no uncertainty row " << name;
  return 0.0;
}

// Each component of the error (right-perturbation rotation vector, deg;
// translation, mm) within 5 reported standard deviations plus the floors.
void ExpectTruth(const CalibrationResult& result, const std::string& name,
                 const Rigid3d& estimate, const Rigid3d& truth,
                 double floor_deg, double floor_mm) {
  SCOPED_TRACE(name);
  const Eigen::Vector3d rotation_error_deg =
      LogSO3(estimate.RotationMatrix().transpose() * truth.RotationMatrix()) *
      180.0 / M_PI;
  const Eigen::Vector3d translation_error_mm =
      1e3 * (truth.translation - estimate.translation);
  const char* const axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const double rotation_std = StdOf(result, name + ".r" + axes[i]);
    const double translation_std = StdOf(result, name + ".t" + axes[i]);
    EXPECT_LE(std::abs(rotation_error_deg[i]), 5.0 * rotation_std + floor_deg)
        << "r" << axes[i] << " error " << rotation_error_deg[i] << " deg, std "
        << rotation_std;
    EXPECT_LE(std::abs(translation_error_mm[i]),
              5.0 * translation_std + floor_mm)
        << "t" << axes[i] << " error " << translation_error_mm[i] << " mm, std "
        << translation_std;
  }
}

void ExpectScene(const CalibrationResult& result, const Scene& s,
                 double floor_deg, double floor_mm) {
  ASSERT_TRUE(result.refined.has_value());
  ASSERT_TRUE(result.uncertainty.has_value());
  EXPECT_EQ(result.setup, s.setup);
  int used = 0;
  std::string set_aside;
  for (const ResultSampleResidual& r : result.residuals.samples) {
    used += r.status == "used";
    if (r.status != "used") set_aside += r.id + ": " + r.reason + "; ";
  }
  EXPECT_EQ(used, static_cast<int>(s.base_from_flange.size())) << set_aside;
  EXPECT_LT(result.residuals.rms_px, 0.5);
  const bool in_hand = s.setup == Setup::kEyeInHand;
  ExpectTruth(result, in_hand ? "flange_from_camera" : "flange_from_target",
              result.RobotSide(), s.robot_side, floor_deg, floor_mm);
  ExpectTruth(result, in_hand ? "base_from_target" : "base_from_camera",
              result.WorldSide(), s.world_side, floor_deg, floor_mm);
}

TargetSpec Chessboard() {
  TargetSpec target;
  target.type = TargetType::kChessboard;
  target.cols = 9;
  target.rows = 6;
  target.square = 0.025;
  return target;
}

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
      {"--distortion_coeffs=0,0,0,0", "go with --intrinsics"},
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
