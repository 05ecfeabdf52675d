#include "tools/calib/camera_or_robot.h"

#include <cmath>

namespace handeye {
namespace {

// Residual rows (two per kept corner) and their ML per-axis variance.
bool PixelFit(const RefineSummary& s, double* rows, double* variance) {
  int corners = 0;
  for (const SampleResidual& r : s.samples) {
    if (r.used && !r.pose) corners += r.corners;
  }
  *rows = 2.0 * corners;
  *variance = 0.5 * s.final_rms_px * s.final_rms_px;
  return corners > 0 && *variance > 0.0;
}

}  // namespace

CameraOrRobotTest TestCameraOrRobot(const Dataset& used,
                                    const RefineOptions& options,
                                    const RefineResult& refined,
                                    const RefineSummary& summary) {
  CameraOrRobotTest test;
  bool corners = false;
  for (const Sample& s : used.samples) corners |= !s.corners.empty();
  if (summary.noise_model == RobotNoise::kNone ||
      options.robot_noise != RobotNoise::kAuto ||
      options.joint_correction_sigma_rad > 0.0 ||
      options.pose_correction_sigma_rad > 0.0 ||
      !(summary.robot_noise_lr > 0.0) || !corners ||
      !used.camera.has_value() || !used.camera->HasIntrinsics() ||
      options.refine_intrinsics || options.refine_robot) {
    return test;
  }
  const RefineInput start{refined.robot_side, refined.world_side};
  RefineOptions held = options;
  held.robot_noise = RobotNoise::kNone;
  held.compute_covariance = false;
  held.leave_one_out_steps = false;
  RefineResult held_result;
  RefineSummary held_summary;
  if (!Refine(used, start, held, &held_result, &held_summary)) return test;

  test.camera_dataset = used;
  CameraModel& camera = *test.camera_dataset.camera;
  if (camera.model == CameraModelType::kPinhole || camera.distortion.empty()) {
    camera.model = CameraModelType::kOpenCv;
    camera.distortion.assign(5, 0.0);
  }
  test.camera_options = held;
  test.camera_options.refine_intrinsics = true;
  test.camera_options.compute_covariance = options.compute_covariance;
  test.camera_options.leave_one_out_steps = options.leave_one_out_steps;
  if (!Refine(test.camera_dataset, start, test.camera_options,
              &test.camera_result, &test.camera_summary)) {
    return test;
  }
  double rows0 = 0.0, var0 = 0.0, rows1 = 0.0, var1 = 0.0;
  if (!PixelFit(held_summary, &rows0, &var0) ||
      !PixelFit(test.camera_summary, &rows1, &var1)) {
    return test;
  }
  int free = 4 + static_cast<int>(camera.distortion.size());
  for (const FixedParameter& f : test.camera_summary.fixed) {
    if (f.name.rfind("camera.", 0) == 0) --free;
  }
  test.performed = true;
  test.camera_dof = free;
  // Both on the held fit's rows: -2 log L = n log s^2 + n at the ML sigma.
  test.lr_camera = std::max(0.0, rows0 * std::log(var0 / var1));
  test.lr_robot = summary.robot_noise_lr;
  test.cause = ChooseNoiseCause(test.lr_robot, test.lr_camera, free);
  test.reason = CameraOrRobotReason(test.cause, summary.noise_model,
                                    test.lr_robot, test.lr_camera, free);
  (void)rows1;
  return test;
}

}  // namespace handeye
