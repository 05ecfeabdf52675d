#include "core/dataset.h"

namespace handeye {

const char* SetupName(Setup setup) {
  return setup == Setup::kEyeInHand ? "eye_in_hand" : "eye_to_hand";
}

bool ParseSetup(const std::string& name, Setup* setup) {
  if (name == "eye_in_hand") {
    *setup = Setup::kEyeInHand;
    return true;
  }
  if (name == "eye_to_hand") {
    *setup = Setup::kEyeToHand;
    return true;
  }
  return false;
}

const char* RobotSideName(Setup setup) {
  return setup == Setup::kEyeInHand ? "flange_from_camera"
                                    : "flange_from_target";
}

const char* WorldSideName(Setup setup) {
  return setup == Setup::kEyeInHand ? "base_from_target" : "base_from_camera";
}

bool SampleBaseFromFlange(const Dataset& dataset, const Sample& sample,
                          Rigid3d* base_from_flange) {
  if (sample.base_from_flange.has_value()) {
    *base_from_flange = *sample.base_from_flange;
    return true;
  }
  if (sample.joints.has_value() && dataset.robot.has_value() &&
      static_cast<int>(sample.joints->size()) == dataset.robot->NumJoints()) {
    *base_from_flange = ForwardKinematics(*dataset.robot, *sample.joints);
    return true;
  }
  return false;
}

}  // namespace handeye
