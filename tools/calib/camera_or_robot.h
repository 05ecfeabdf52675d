// Camera or robot? (refine/noise_model.h NoiseCause.) When robot_noise
// auto has chosen a robot component on intrinsics given from elsewhere and
// held fixed, the camera is tested as the other candidate cause: the
// pixel-only model with the intrinsics and the camera model's distortion
// free (a pinhole camera gets OpenCV's five terms), against the pixel-only
// model with them held, by the likelihood ratio of refine/noise_model.h;
// the robot's statistic is the one robot_noise auto formed. The cause with
// the larger margin over its threshold wins (ChooseNoiseCause).
#ifndef HANDEYE_TOOLS_CALIB_CAMERA_OR_ROBOT_H_
#define HANDEYE_TOOLS_CALIB_CAMERA_OR_ROBOT_H_

#include <string>

#include "core/dataset.h"
#include "refine/noise_model.h"
#include "refine/refinement.h"

namespace handeye {

struct CameraOrRobotTest {
  bool performed = false;
  NoiseCause cause = NoiseCause::kRobot;
  double lr_camera = 0.0;
  double lr_robot = 0.0;
  int camera_dof = 0;
  std::string reason;  // CameraOrRobotReason
  // The camera model's dataset (the camera with its distortion terms), its
  // fit, and the options it used; the answer when `cause` is kCamera.
  Dataset camera_dataset;
  RefineOptions camera_options;
  RefineResult camera_result;
  RefineSummary camera_summary;
};

// Runs when `summary` (the final fit on `used` with `options`) has a robot
// component chosen by the likelihood ratio of robot_noise auto, the
// samples carry corners and the intrinsics were held (neither
// refine_intrinsics nor refine_robot); otherwise `performed` is false.
// Two more refinements from `refined`: the pixel-only model held and freed.
CameraOrRobotTest TestCameraOrRobot(const Dataset& used,
                                    const RefineOptions& options,
                                    const RefineResult& refined,
                                    const RefineSummary& summary);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_CAMERA_OR_ROBOT_H_
