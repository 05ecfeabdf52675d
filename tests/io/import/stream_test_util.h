// Simulated time-stamped pose streams for the tests of
// io/import/import_streams.h and `handeye import --from=streams`: a smooth
// robot trajectory sampled exactly at the robot rate, and the camera's view
// of a fixed target at the camera rate, stamped by a clock `offset_s` behind
// the robot's (a camera stamp t shows the robot at robot time t + offset_s),
// with Gaussian pose noise.
#ifndef HANDEYE_TESTS_IO_IMPORT_STREAM_TEST_UTIL_H_
#define HANDEYE_TESTS_IO_IMPORT_STREAM_TEST_UTIL_H_

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/rigid3.h"
#include "core/rotation.h"
#include "tests/test_util.h"

namespace handeye {
namespace stream_test {

struct StreamScene {
  Rigid3d flange_from_camera;
  Rigid3d base_from_target;
  double duration_s = 30.0;
  double robot_hz = 100.0;
  double camera_hz = 30.0;
  double offset_s = 0.0;
  double rotation_noise_deg = 0.05;    // per axis, camera poses
  double translation_noise_mm = 0.3;   // per axis, camera poses
  // Robot rows in [gap_begin_s, gap_end_s) are left out.
  double gap_begin_s = -1.0, gap_end_s = -1.0;
  double camera_start_s = 0.3;         // camera stamps start here
};

inline StreamScene DefaultScene(double offset_s) {
  StreamScene scene;
  scene.flange_from_camera =
      Rigid3d(Eigen::Quaterniond(ExpSO3(Eigen::Vector3d(0.3, -0.2, 1.4))),
              Eigen::Vector3d(0.05, -0.03, 0.08));
  scene.base_from_target =
      Rigid3d(Eigen::Quaterniond(ExpSO3(Eigen::Vector3d(3.0, 0.1, 0.0))),
              Eigen::Vector3d(0.6, 0.1, 0.0));
  scene.offset_s = offset_s;
  return scene;
}

// The robot's smooth motion: base_from_flange at robot time `t`, the camera
// looking down at the target from about 0.5 m.
inline Rigid3d RobotPose(double t) {
  const double w = 2.0 * M_PI;
  const Eigen::Vector3d rotvec(0.45 * std::sin(w * 0.13 * t + 0.3),
                               0.40 * std::sin(w * 0.21 * t + 1.1),
                               0.60 * std::sin(w * 0.08 * t + 2.0));
  const Eigen::Vector3d p(0.55 + 0.15 * std::sin(w * 0.11 * t),
                          0.10 + 0.12 * std::sin(w * 0.17 * t + 0.5),
                          0.55 + 0.10 * std::sin(w * 0.07 * t + 1.0));
  return Rigid3d(Eigen::Quaterniond(ExpSO3(rotvec)), p);
}

inline std::string Row(double t, const Rigid3d& pose) {
  char buffer[256];
  const Eigen::Quaterniond& q = pose.rotation;
  std::snprintf(buffer, sizeof(buffer),
                "%.9f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t,
                pose.translation.x(), pose.translation.y(),
                pose.translation.z(), q.x(), q.y(), q.z(), q.w());
  return buffer;
}

inline std::string RobotCsv(const StreamScene& scene) {
  std::string csv = "t,x,y,z,qx,qy,qz,qw\n";
  const int n = int(scene.duration_s * scene.robot_hz) + 1;
  for (int k = 0; k < n; ++k) {
    const double t = k / scene.robot_hz;
    if (t >= scene.gap_begin_s && t < scene.gap_end_s) continue;
    csv += Row(t, RobotPose(t));
  }
  return csv;
}

// camera_from_target rows (no header) stamped by the camera's clock.
inline std::string CameraCsv(const StreamScene& scene) {
  std::string csv;
  const double end = scene.duration_s - 0.3;
  for (int j = 0;; ++j) {
    const double t = scene.camera_start_s + j / scene.camera_hz;
    if (t > end) break;
    const Rigid3d truth = scene.flange_from_camera.Inverse() *
                          RobotPose(t + scene.offset_s).Inverse() *
                          scene.base_from_target;
    const Rigid3d noise(
        Eigen::Quaterniond(ExpSO3(testing::GaussianVector(
            scene.rotation_noise_deg * M_PI / 180.0))),
        testing::GaussianVector(scene.translation_noise_mm * 1e-3));
    csv += Row(t, noise * truth);
  }
  return csv;
}

}  // namespace stream_test
}  // namespace handeye

#endif  // HANDEYE_TESTS_IO_IMPORT_STREAM_TEST_UTIL_H_
