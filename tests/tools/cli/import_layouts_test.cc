// The layouts without a project of their own, end to end as a user runs
// them: a folder of images and a pose file (or one per image), MoveIt
// Calibration's and easy_handeye2's saved samples, and ROS-Industrial's
// kinematic-calibration measurements. Each fixture is written here from a
// simulated truth; `handeye import` (one command) then `calibrate` must
// give that truth within five reported standard deviations.
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/rotation.h"
#include "io/formats/result_io.h"
#include "tests/tools/cli/cli_test_util.h"
#include "tests/tools/cli/import_scene.h"

namespace handeye {
namespace {

using ::testing::HasSubstr;
using namespace import_scene;  // NOLINT: the shared scene helpers

std::string Join(const std::vector<double>& v, const std::string& sep) {
  std::string s;
  for (size_t k = 0; k < v.size(); ++k) s += (k ? sep : "") + Number(v[k]);
  return s;
}

std::vector<double> RowMajor(const Rigid3d& p, double scale) {
  Eigen::Matrix4d m = p.Matrix();
  m.block<3, 1>(0, 3) *= scale;
  std::vector<double> v;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) v.push_back(m(r, c));
  }
  return v;
}

// The measured camera_from_target of view i, off the truth by a known
// small error (0.05 deg, 0.3 mm scale), so that the pose-only noise
// components have something to estimate.
Rigid3d Measured(const Rigid3d& truth, int i) {
  std::mt19937 rng(40 + i);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d w(n(rng), n(rng), n(rng));
  const Eigen::Vector3d t(n(rng), n(rng), n(rng));
  return Rigid3d::FromRotationTranslation(
             ExpSO3(w * 0.05 * M_PI / 180.0), 3e-4 * t) *
         truth;
}

class ImportLayoutsTest : public ImportChainFixture {
 protected:
  ImportLayoutsTest() : ImportChainFixture("import_layouts") {}

  // import (pose-only samples) -> calibrate.
  CalibrationResult PoseOnly(const std::string& import_args) {
    CalibrationResult result;
    import_run = Run("import " + import_args + " --out=" + Path("imported"));
    EXPECT_EQ(import_run.exit_code, 0) << import_run.err << import_run.out;
    if (import_run.exit_code != 0) return result;
    calibrate_run = Run("calibrate --dataset=" + Path("imported/dataset.yaml") +
                        " --out=" + Path("calibrated") + " --noloo");
    EXPECT_EQ(calibrate_run.exit_code, 0)
        << calibrate_run.err << calibrate_run.out;
    if (calibrate_run.exit_code != 0) return result;
    std::string error;
    EXPECT_TRUE(ReadResult(Path("calibrated/result.yaml"), &result, nullptr,
                           &error))
        << error;
    return result;
  }

  testing::RunResult calibrate_run;
};

// Pose-only results: the truth within 5 sigma; at most one pair set aside.
void ExpectPoseOnly(const CalibrationResult& result, Setup setup,
                    const Rigid3d& robot_side, const Rigid3d& world_side,
                    int views) {
  ASSERT_TRUE(result.refined.has_value());
  ASSERT_TRUE(result.uncertainty.has_value());
  EXPECT_EQ(result.setup, setup);
  int used = 0;
  for (const ResultSampleResidual& r : result.residuals.samples) {
    used += r.status == "used";
  }
  EXPECT_GE(used, views - 1);
  const bool in_hand = setup == Setup::kEyeInHand;
  ExpectTruth(result, in_hand ? "flange_from_camera" : "flange_from_target",
              result.RobotSide(), robot_side, 0.0, 0.0);
  ExpectTruth(result, in_hand ? "base_from_target" : "base_from_camera",
              result.WorldSide(), world_side, 0.0, 0.0);
}

// A paper's layout: view1.png .. view12.png and one text file of
// flange_from_base 4x4 matrices in millimetres, one per line: units and
// direction are both told from the numbers.
TEST_F(ImportLayoutsTest, FolderPoseFileMillimetresInverse) {
  const Scene s = MakeScene(Setup::kEyeInHand, Chessboard(), 12, 0.5);
  const std::string in = Path("paper");
  std::string poses = "# robot poses, one 4x4 per line\n";
  for (size_t i = 0; i < s.base_from_flange.size(); ++i) {
    WriteImage(s, static_cast<int>(i),
               in + "/view" + std::to_string(i + 1) + ".png");
    poses += Join(RowMajor(s.base_from_flange[i].Inverse(), 1000.0), " ") +
             "\n";
  }
  WriteText(in + "/robot_poses.txt", poses);
  ExpectScene(Chain("--from=folder --in=" + in +
                    " --board_cols=9 --board_rows=6 --square_mm=25"
                    " --intrinsics=600,602,321.5,238.25"),
              s, 0.005, 0.05);
  EXPECT_THAT(import_run.out, HasSubstr("choice: lengths in millimetres"));
  EXPECT_THAT(import_run.out, HasSubstr("flange_from_base, inverted here"));
  EXPECT_THAT(import_run.out, HasSubstr("--robot_pose=base_from_flange"));
}

// Eye-to-hand, images in images/ and one pose file per image in poses/
// (x y z qw qx qy qz in metres, said with --quaternion_order), the
// intrinsics calibrated from the views.
TEST_F(ImportLayoutsTest, FolderPoseFilePerImageEyeToHand) {
  const Scene s = MakeScene(Setup::kEyeToHand, Chessboard(), 12, 0.6);
  const std::string in = Path("per_image");
  for (size_t i = 0; i < s.base_from_flange.size(); ++i) {
    const std::string stem = "frame_" + std::to_string(i);
    WriteImage(s, static_cast<int>(i), in + "/images/" + stem + ".png");
    const Rigid3d& p = s.base_from_flange[i];
    const Eigen::Quaterniond q(p.RotationMatrix());
    WriteText(in + "/poses/" + stem + ".txt",
              Join({p.translation.x(), p.translation.y(), p.translation.z(),
                    q.w(), q.x(), q.y(), q.z()},
                   ", ") +
                  "\n");
  }
  ExpectScene(Chain("--from=folder --in=" + in +
                    " --setup=eye_to_hand --quaternion_order=wxyz"
                    " --robot_pose=base_from_flange"
                    " --board_cols=9 --board_rows=6 --square_mm=25"),
              s, 0.01, 0.1);
  EXPECT_THAT(import_run.out, HasSubstr("one file per image"));
  EXPECT_THAT(import_run.out, HasSubstr("choice: quaternion order wxyz (given)"));
}

TEST_F(ImportLayoutsTest, FolderRefusalsExitTwo) {
  const std::string in = Path("bad");
  WriteText(in + "/a1.png", "not read");
  WriteText(in + "/a2.png", "not read");
  WriteText(in + "/poses.txt", "0.1 0.2 0.3 0 0 0 1\n0.1 0.2\n");
  testing::RunResult r = Run("import --from=folder --in=" + in +
                             " --board_cols=9 --board_rows=6 --square_mm=25"
                             " --out=" + Path("out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("poses.txt:2: 2 numbers, the poses before have 7"));
  r = Run("import --from=csv --in=" + in + "/poses.txt --rotation=rotvec --out=" +
          Path("out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("go with --from=folder"));
  EXPECT_FALSE(std::filesystem::exists(Path("out/dataset.yaml")));
}

// MoveIt Calibration's "Save samples": effector_wrt_world (base -> tool0)
// and object_wrt_sensor (camera -> board), row-major 4x4 each.
TEST_F(ImportLayoutsTest, MoveitSamples) {
  const Scene s = MakeScene(Setup::kEyeInHand, Chessboard(), 12, 0.5);
  std::string yaml;
  for (size_t i = 0; i < s.base_from_flange.size(); ++i) {
    yaml += "- effector_wrt_world: [" +
            Join(RowMajor(s.base_from_flange[i], 1.0), ", ") +
            "]\n  object_wrt_sensor: [" +
            Join(RowMajor(Measured(s.camera_from_target[i], int(i)), 1.0),
                 ", ") +
            "]\n";
  }
  WriteText(Path("moveit/samples.yaml"), yaml);
  ExpectPoseOnly(PoseOnly("--from=moveit --in=" + Path("moveit/samples.yaml")),
                 Setup::kEyeInHand, s.robot_side, s.world_side, 12);
  EXPECT_THAT(import_run.out, HasSubstr("base_from_flange, taken as is"));
  EXPECT_THAT(import_run.out, HasSubstr("--setup=eye_to_hand"));
  // Pose-only: the residuals in degrees and millimetres, no pixels.
  EXPECT_THAT(calibrate_run.out, HasSubstr("pose residual RMS: closed form"));
  EXPECT_THAT(calibrate_run.out, ::testing::Not(HasSubstr(" px")));
  const std::string report = testing::ReadAll(Path("calibrated/report.html"));
  EXPECT_THAT(report, ::testing::Not(HasSubstr("0.000 px")));
  EXPECT_THAT(report, ::testing::Not(HasSubstr("0 × 0 px")));
  EXPECT_THAT(report, HasSubstr("pose residual RMS of the"));
}

// A dataset of rotations written with five digits: the reader's warning
// is printed once with the count of the others, not once per pose.
TEST_F(ImportLayoutsTest, OneWarningPerCause) {
  const Scene s = MakeScene(Setup::kEyeInHand, Chessboard(), 8, 0.5);
  std::string yaml = "format: handeye-dataset/1\nsetup: eye_in_hand\nsamples:\n";
  auto matrix = [](const Rigid3d& p, int digits) {
    const Eigen::Matrix4d m = p.Matrix();
    std::ostringstream out;
    out << std::setprecision(digits) << "{matrix: [";
    for (int r = 0; r < 4; ++r) {
      out << (r ? ", [" : "[");
      for (int c = 0; c < 4; ++c) out << (c ? ", " : "") << m(r, c);
      out << "]";
    }
    out << "]}";
    return out.str();
  };
  for (size_t i = 0; i < s.base_from_flange.size(); ++i) {
    yaml += "  - {id: \"" + std::to_string(i) + "\", base_from_flange: " +
            matrix(s.base_from_flange[i], 17) + ", camera_from_target: " +
            matrix(Measured(s.camera_from_target[i], int(i)), 5) + "}\n";
  }
  WriteText(Path("d/dataset.yaml"), yaml);
  const testing::RunResult r = Run("calibrate --dataset=" +
                                   Path("d/dataset.yaml") + " --out=" +
                                   Path("c") + " --noloo");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const size_t first = r.err.find("rotation re-orthonormalised");
  ASSERT_NE(first, std::string::npos) << r.err;
  EXPECT_EQ(first, r.err.rfind("rotation re-orthonormalised")) << r.err;
  EXPECT_THAT(r.err, HasSubstr("(and 7 more like it)"));
}

// --help prints a double's default as the source writes it.
TEST_F(ImportLayoutsTest, HelpDefaultsAsWritten) {
  const testing::RunResult r = Run("calibrate --help");
  const std::string text = r.out + r.err;
  EXPECT_THAT(text, HasSubstr("--qa_max_rotation_std_deg (default: 0.1)"));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("0.10000000000000001")));
}

// easy_handeye2's .samples of an eye_on_base calibration: its sampler
// stores the robot as effector -> base (flange_from_base).
TEST_F(ImportLayoutsTest, EasyHandeye2EyeOnBaseSamples) {
  const Scene s = MakeScene(Setup::kEyeToHand, Chessboard(), 12, 0.6);
  auto transform = [](const Rigid3d& p, const std::string& indent) {
    const Eigen::Quaterniond q(p.RotationMatrix());
    return indent + "translation:\n" + indent + "  x: " +
           Number(p.translation.x()) + "\n" + indent + "  y: " +
           Number(p.translation.y()) + "\n" + indent + "  z: " +
           Number(p.translation.z()) + "\n" + indent + "rotation:\n" + indent +
           "  x: " + Number(q.x()) + "\n" + indent + "  y: " + Number(q.y()) +
           "\n" + indent + "  z: " + Number(q.z()) + "\n" + indent +
           "  w: " + Number(q.w()) + "\n";
  };
  std::string text =
      "parameters:\n  name: cell\n  calibration_type: eye_on_base\n"
      "  robot_base_frame: base_link\n  robot_effector_frame: tool0\n"
      "  tracking_base_frame: camera_color_optical_frame\n"
      "  tracking_marker_frame: board\n  freehand_robot_movement: true\n"
      "  move_group_namespace: /\n  move_group: manipulator\nsamples:\n";
  for (size_t i = 0; i < s.base_from_flange.size(); ++i) {
    text += "- robot:\n" + transform(s.base_from_flange[i].Inverse(), "    ") +
            "  tracking:\n" +
            transform(Measured(s.camera_from_target[i], int(i)), "    ");
  }
  WriteText(Path("eh2/cell.samples"), text);
  ExpectPoseOnly(PoseOnly("--from=easy_handeye --in=" + Path("eh2")),
                 Setup::kEyeToHand, s.robot_side, s.world_side, 12);
  EXPECT_THAT(import_run.out, HasSubstr("tool0 -> base_link"));
  EXPECT_THAT(import_run.out, HasSubstr("calibration_type eye_on_base"));
}

// ROS-Industrial's kinematic calibration: a fixed camera measures a target
// on a two-axis positioner. The positioner's forward kinematics is written
// out here from industrial_calibration's definition (classical DH
// Trans_z(d) Rot_z(theta + q) Trans_x(r) Rot_x(alpha), the example's table
// and base offset), independently of the importer's robot model.
TEST_F(ImportLayoutsTest, IndustrialKinematicMeasurements) {
  auto dh = [](double d, double theta, double r, double alpha) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translate(Eigen::Vector3d(0, 0, d));
    t.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
    t.translate(Eigen::Vector3d(r, 0, 0));
    t.rotate(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
    return t;
  };
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translate(Eigen::Vector3d(2.2, 0.0, 1.6));
  base.rotate(Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitX()));
  const Rigid3d base_from_camera = Rigid3d::FromRotationTranslation(
      ExpSO3(Eigen::Vector3d(0.02, -0.01, 0.3)), Eigen::Vector3d(2.2, 0.6, 1.0));
  const Rigid3d flange_from_target = Rigid3d::FromRotationTranslation(
      ExpSO3(Eigen::Vector3d(1.2, -1.1, -0.9)),
      Eigen::Vector3d(0.17, -0.64, 0.51));
  std::string yaml;
  const int n = 30;
  for (int i = 0; i < n; ++i) {
    const double q1 = -0.9 + 1.8 * (i % 6) / 5.0;
    const double q2 = -2.5 + 5.0 * (i / 6) / 4.0 + 0.1 * i;
    const Eigen::Isometry3d fk = base * dh(0, 0 + q1, 0, -M_PI / 2) *
                                 dh(-0.475, -M_PI / 2 + q2, 0, 0);
    const Rigid3d world_from_flange = Rigid3d::FromMatrix(fk.matrix());
    const Rigid3d camera_from_target = Measured(
        base_from_camera.Inverse() * world_from_flange * flange_from_target, i);
    const Eigen::Quaterniond q(camera_from_target.RotationMatrix());
    yaml += "'" + std::to_string(1593701755 + 40 * i) +
            "':\n  camera_joints: []\n  pose:\n    qw: " + Number(q.w()) +
            "\n    qx: " + Number(q.x()) + "\n    qy: " + Number(q.y()) +
            "\n    qz: " + Number(q.z()) +
            "\n    x: " + Number(camera_from_target.translation.x()) +
            "\n    y: " + Number(camera_from_target.translation.y()) +
            "\n    z: " + Number(camera_from_target.translation.z()) +
            "\n  target_joints:\n  - " + Number(q1) + "\n  - " + Number(q2) +
            "\n";
  }
  WriteText(Path("kin/measurements.yaml"), yaml);
  WriteText(Path("kin/pose_initial_guesses.yaml"),
            "camera_mount_to_camera_guess:\n  x: 2.2\n  y: 0.7\n  z: 1.075\n"
            "  qw: 1.0\n  qx: 0.0\n  qy: 0.0\n  qz: 0.0\n"
            "target_mount_to_target_guess:\n  x: 0.17\n  y: -0.65\n  z: 0.5\n"
            "  qw: 0.547419\n  qx: 0.447585\n  qy: -0.547419\n"
            "  qz: -0.447585\n");
  ExpectPoseOnly(PoseOnly("--from=industrial_calibration --in=" + Path("kin")),
                 Setup::kEyeToHand, flange_from_target, base_from_camera, n);
  EXPECT_THAT(import_run.out, HasSubstr("two-axis positioner"));
  EXPECT_THAT(import_run.out, HasSubstr("not mapped: the initial guesses"));
}

}  // namespace
}  // namespace handeye
