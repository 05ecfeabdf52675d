// The noise model's names and the reasons of its choice (refine/noise_model.h).
#include "refine/noise_model.h"

#include <algorithm>
#include <cstdio>

#include <glog/logging.h>

#include "core/chi_square.h"

namespace handeye {

const char* RobotNoiseName(RobotNoise noise) {
  switch (noise) {
    case RobotNoise::kAuto: return "auto";
    case RobotNoise::kNone: return "none";
    case RobotNoise::kJoints: return "joints";
    case RobotNoise::kPose: return "pose";
  }
  return "auto";
}

std::string ScoreScreenReason(RobotNoise model, double score) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "no robot noise detected: the score statistic of the %s "
                "component at zero is %.3g <= %.3g, the robot poses are "
                "taken as exact",
                RobotNoiseName(model), score, kRobotNoiseScoreThreshold);
  return buffer;
}

std::string LikelihoodRatioReason(RobotNoise model, double lr) {
  char buffer[256];
  if (lr > kRobotNoiseLrThreshold) {
    std::snprintf(buffer, sizeof(buffer),
                  "robot noise detected: -2 log(L_none / L_%s) = %.3g > "
                  "%.3g (false alarm 1e-3)",
                  RobotNoiseName(model), lr, kRobotNoiseLrThreshold);
  } else {
    std::snprintf(buffer, sizeof(buffer),
                  "no robot noise detected: -2 log(L_none / L_%s) = %.3g <= "
                  "%.3g, the robot poses are taken as exact",
                  RobotNoiseName(model), lr, kRobotNoiseLrThreshold);
  }
  return buffer;
}

std::string NotFittedReason(RobotNoise model, const std::string& why) {
  return std::string("the ") + RobotNoiseName(model) +
         " model could not be fitted (" + why +
         "); the robot poses are taken as exact";
}

double CameraLrThreshold(int dof) {
  // The chi2 quantile at 1 - 1e-3.
  return ChiSquareUpperQuantile(1e-3, std::max(dof, 1));
}

NoiseCause ChooseNoiseCause(double lr_robot, double lr_camera,
                            int camera_dof) {
  const double robot = lr_robot - kRobotNoiseLrThreshold;
  const double camera =
      camera_dof > 0 ? lr_camera - CameraLrThreshold(camera_dof) : -1.0;
  if (robot <= 0.0 && camera <= 0.0) return NoiseCause::kNone;
  return camera > robot ? NoiseCause::kCamera : NoiseCause::kRobot;
}

std::string CameraOrRobotReason(NoiseCause cause, RobotNoise robot,
                                double lr_robot, double lr_camera,
                                int camera_dof) {
  char buffer[384];
  const char* name = RobotNoiseName(robot);
  const char* lead = cause == NoiseCause::kCamera
                         ? "the camera: the intrinsics explain the data"
                     : cause == NoiseCause::kRobot
                         ? "the robot, not the camera, explains the data"
                         : "neither camera nor robot noise detected";
  std::snprintf(buffer, sizeof(buffer),
                "%s (camera-or-robot test: -2 log(L_none / L_camera) = %.3g "
                "vs %.3g, %d dof; -2 log(L_none / L_%s) = %.3g vs %.3g)",
                lead, lr_camera, CameraLrThreshold(camera_dof), camera_dof,
                name, lr_robot, kRobotNoiseLrThreshold);
  return buffer;
}

bool ParseRobotNoise(const std::string& name, RobotNoise* noise) {
  CHECK(noise != nullptr);
  for (RobotNoise n : {RobotNoise::kAuto, RobotNoise::kNone,
                       RobotNoise::kJoints, RobotNoise::kPose}) {
    if (name == RobotNoiseName(n)) {
      *noise = n;
      return true;
    }
  }
  return false;
}

}  // namespace handeye
