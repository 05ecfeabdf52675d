// The simulated scenes and the import -> detect -> calibrate chain the
// importers' end-to-end tests share (import_chain_test.cc,
// import_layouts_test.cc): a known truth, its robot poses and rendered
// views, and the check of a calibration against the truth within five of
// the standard deviations it reports.
#ifndef HANDEYE_TESTS_TOOLS_CLI_IMPORT_SCENE_H_
#define HANDEYE_TESTS_TOOLS_CLI_IMPORT_SCENE_H_

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/rotation.h"
#include "io/formats/dataset_io.h"
#include "io/formats/result_io.h"
#include "io/vision/image_file.h"
#include "io/vision/render.h"
#include "tests/tools/cli/cli_test_util.h"

namespace handeye {
namespace import_scene {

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

inline CameraModel PinholeCamera() {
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

inline Rigid3d Pose(const Eigen::Vector3d& rotvec, const Eigen::Vector3d& t) {
  return Rigid3d::FromRotationTranslation(ExpSO3(rotvec), t);
}

// `views` views of the target's centre from 0.40..0.50 m, tilted by up to
// `max_tilt` rad about in-plane axes spread around the circle and rolled
// about the optical axis, so that the robot's rotations are diverse.
inline Scene MakeScene(Setup setup, const TargetSpec& target, int views,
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

inline void WriteText(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Renders view `i` (a little blur and sensor noise) as a PNG.
inline void WriteImage(const Scene& s, int i, const std::string& path) {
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

inline std::string Number(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

// ---- The chain -----------------------------------------------------------

class ImportChainFixture : public testing::CliTest {
 protected:
  explicit ImportChainFixture(std::string suite) : CliTest(std::move(suite)) {}

  // import -> detect -> calibrate; returns the result (test failure and an
  // empty result when a step fails).
  CalibrationResult Chain(const std::string& import_args) {
    CalibrationResult result;
    const testing::RunResult import =
        Run("import " + import_args + " --out=" + Path("imported"));
    import_run = import;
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

  // The import step of the last Chain (its notes are on stdout).
  testing::RunResult import_run;
};

inline double StdOf(const CalibrationResult& result, const std::string& name) {
  for (const ResultParameter& p : result.uncertainty->parameters) {
    if (p.name == name) return p.stddev;
  }
  ADD_FAILURE() << "no uncertainty row " << name;
  return 0.0;
}

// Each component of the error (right-perturbation rotation vector, deg;
// translation, mm) within 5 reported standard deviations plus the floors.
inline void ExpectTruth(const CalibrationResult& result, const std::string& name,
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

inline void ExpectScene(const CalibrationResult& result, const Scene& s,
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

inline TargetSpec Chessboard() {
  TargetSpec target;
  target.type = TargetType::kChessboard;
  target.cols = 9;
  target.rows = 6;
  target.square = 0.025;
  return target;
}

}  // namespace import_scene
}  // namespace handeye

#endif  // HANDEYE_TESTS_TOOLS_CLI_IMPORT_SCENE_H_
