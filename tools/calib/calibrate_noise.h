// The noise model and the parameter table of a calibration, as the console
// shows them and as result.yaml records them (formats.md: `noise:`,
// `uncertainty.parameters[].jackknife_std`).
#ifndef HANDEYE_TOOLS_CALIB_CALIBRATE_NOISE_H_
#define HANDEYE_TOOLS_CALIB_CALIBRATE_NOISE_H_

#include <optional>
#include <string>
#include <vector>

#include "io/formats/result_io.h"
#include "refine/covariance.h"
#include "refine/refinement.h"

namespace handeye {

// formats.md's name of a refine/noise_model.h component: robot_rotation ->
// robot.rotation, pose_rotation -> target_pose.rotation, ...; pixel stays.
// (robot_joint becomes one row per joint, see ToNoiseModelInfo.)
std::string ResultComponentName(const std::string& name);

// result.yaml's `noise:` section. `chosen_by_flag`: --robot_noise named the
// model or a sigma flag fixed it ("flag"); else the summary's reason (the
// likelihood-ratio test, or why there was no robot candidate). The joint
// component (one sigma shared by every joint, radians or metres for a
// prismatic joint) is written as robot.joint1 .. robot.jointN, N and the
// joint types from `robot` (the refined or the dataset's model; without one
// N is the joints of the first sample that has them): deg for a revolute
// joint, mm for a prismatic one.
NoiseModelInfo ToNoiseModelInfo(const RefineSummary& summary,
                                bool chosen_by_flag, const Dataset& dataset,
                                const RobotModel* robot);

// The components of ToNoiseModelInfo alone (formats.md's names and units),
// for any run's components (a camera rig's too).
std::vector<ResultNoiseComponent> ToResultComponents(
    const std::vector<NoiseComponent>& noise, const Dataset& dataset,
    const RobotModel* robot);

// Console text, lines ending in '\n': the model and why, then every
// component's sigma-hat with its standard deviation in its own unit.
std::string NoiseModelText(const RefineSummary& summary);

// Console text: the parameter table (value, std, and where leave-one-out
// gave it the jackknife scatter and std / jackknife), then the target
// origin's 3-sigma semi-axes.
std::string ParameterTableText(const CovarianceReport& covariance,
                               const std::optional<Uncertainty>& uncertainty);

// The camera-model check: an unmodelled lens distortion is the same in
// every view, so the per-view robot corrections absorb part of it and it
// looks like robot error. It runs when the noise model has an estimated
// robot component and the corners went through intrinsics without lens
// distortion (pinhole, or every term zero) that this run did not calibrate
// from the views: the refinement again from `refined`, with the
// intrinsics and a five-term OpenCV distortion free and the same robot
// model. `suspect` when every estimated robot component is at most half
// its size there. On the ROS-Industrial ChArUco set (pinhole intrinsics):
// 0.56 deg / 4.6 mm -> 0.048 deg / 0.54 mm, suspect; on the ViSP set
// (pinhole too): 0.285 deg / 3.07 mm -> 0.273 deg / 3.16 mm, the robot's.
struct DistortionCheck {
  bool performed = false;
  bool suspect = false;
  std::string text;  // what the refit gave, one line
};
DistortionCheck CheckCameraDistortion(const Dataset& used,
                                      const RefineOptions& options,
                                      const RefineResult& refined,
                                      const RefineSummary& summary);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_CALIBRATE_NOISE_H_
