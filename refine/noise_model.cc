// The noise model's names and the reasons of its choice (refine/noise_model.h).
#include "refine/noise_model.h"

#include <cstdio>

#include <glog/logging.h>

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
