#include "core/kinematics.h"

#include <glog/logging.h>

namespace handeye {

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr double kMm = 1e-3;
}  // namespace

RobotModel PaperRobot() {
  RobotModel model;
  model.name = "paper";
  model.convention = DhConvention::kModified;
  // {a_{i-1}, alpha_{i-1}, d_i, theta_offset}
  model.joints = {
      {0.0 * kMm, 0.0 * kDeg, 0.0 * kMm, 0.0},
      {155.0 * kMm, -90.0 * kDeg, 0.0 * kMm, 0.0},
      {360.0 * kMm, 0.0 * kDeg, 0.0 * kMm, 0.0},
      {100.0 * kMm, -90.0 * kDeg, 365.0 * kMm, 0.0},
      {0.0 * kMm, 90.0 * kDeg, 0.0 * kMm, 0.0},
      {0.0 * kMm, -90.0 * kDeg, 116.0 * kMm, 0.0},
  };
  return model;
}

bool BuiltinRobot(const std::string& name, RobotModel* model) {
  CHECK(model != nullptr);
  if (name == "paper") {
    *model = PaperRobot();
    return true;
  }
  return false;
}

Rigid3d ForwardKinematics(const RobotModel& model,
                          const std::vector<double>& joints,
                          const std::vector<double>* dh_offsets) {
  CHECK_EQ(static_cast<int>(joints.size()), model.NumJoints());
  if (dh_offsets != nullptr) {
    CHECK_EQ(static_cast<int>(dh_offsets->size()),
             kDhParametersPerJoint * model.NumJoints());
  }
  const Eigen::Matrix4d m = ForwardKinematicsMatrix<double>(
      model, joints.data(),
      dh_offsets != nullptr ? dh_offsets->data() : nullptr);
  return Rigid3d::FromMatrix(m);
}

}  // namespace handeye
