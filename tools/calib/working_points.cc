#include "tools/calib/working_points.h"

#include "core/rotation.h"
#include "refine/covariance.h"

namespace handeye {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

const Sample* FindSample(const Dataset& dataset, const std::string& id,
                         Rigid3d* base_from_flange) {
  for (const Sample& s : dataset.samples) {
    if ((id.empty() || s.id == id) &&
        SampleBaseFromFlange(dataset, s, base_from_flange)) {
      return &s;
    }
    if (!id.empty() && s.id == id) return nullptr;
  }
  return nullptr;
}

// The robot's share: the covariance of B Exp(e) p_flange under the robot
// component, p_flange = B^-1 p_base.
Eigen::Matrix3d RobotShare(const StoredCalibration& c, const Dataset& dataset,
                           const Sample& sample, const Rigid3d& b,
                           const Eigen::Vector3d& in_base) {
  const Eigen::Vector3d in_flange = b.Inverse() * in_base;
  if (c.robot_noise == RobotNoise::kPose) {
    const Eigen::Matrix3d jw = -b.RotationMatrix() * Skew(in_flange);
    return c.robot_rotation_rad * c.robot_rotation_rad * jw * jw.transpose() +
           c.robot_translation_m * c.robot_translation_m *
               Eigen::Matrix3d::Identity();
  }
  if (c.robot_noise == RobotNoise::kJoints && sample.joints.has_value() &&
      dataset.robot.has_value()) {
    // Central differences of FK(q) * p_flange, one joint at a time.
    const double h = 1e-6;
    Eigen::Matrix3d share = Eigen::Matrix3d::Zero();
    for (size_t j = 0; j < sample.joints->size(); ++j) {
      std::vector<double> plus = *sample.joints, minus = *sample.joints;
      plus[j] += h;
      minus[j] -= h;
      const Eigen::Vector3d d =
          (ForwardKinematics(*dataset.robot, plus) * in_flange -
           ForwardKinematics(*dataset.robot, minus) * in_flange) /
          (2.0 * h);
      share += c.robot_joint_rad * c.robot_joint_rad * d * d.transpose();
    }
    return share;
  }
  return Eigen::Matrix3d::Zero();
}

}  // namespace

Eigen::Matrix<double, 3, 12> WorkingPointJacobian(
    Setup setup, const Rigid3d& robot_side, const Rigid3d& world_side,
    const Rigid3d& base_from_flange, const Eigen::Vector3d& in_camera,
    Eigen::Vector3d* in_base) {
  Eigen::Matrix<double, 3, 12> j = Eigen::Matrix<double, 3, 12>::Zero();
  // R <- R Exp(w): d(R p)/dw = -R [p]x; t <- t + dt: identity.
  if (setup == Setup::kEyeInHand) {
    const Eigen::Matrix3d rb = base_from_flange.RotationMatrix();
    *in_base = base_from_flange * (robot_side * in_camera);
    j.block<3, 3>(0, 0) = -rb * robot_side.RotationMatrix() * Skew(in_camera);
    j.block<3, 3>(0, 3) = rb;
  } else {
    *in_base = world_side * in_camera;
    j.block<3, 3>(0, 6) = -world_side.RotationMatrix() * Skew(in_camera);
    j.block<3, 3>(0, 9) = Eigen::Matrix3d::Identity();
  }
  return j;
}

bool ComputeWorkingPoints(const StoredCalibration& calibration,
                          const Dataset& dataset,
                          const std::vector<WorkingPointSpec>& specs,
                          std::vector<WorkingPoint>* points,
                          std::string* error) {
  points->clear();
  for (size_t i = 0; i < specs.size(); ++i) {
    const WorkingPointSpec& spec = specs[i];
    Rigid3d b;
    const Sample* sample = FindSample(dataset, spec.sample, &b);
    if (sample == nullptr) {
      *error = spec.sample.empty()
                   ? "working points: no sample of the dataset has a robot "
                     "pose"
                   : "working point: sample \"" + spec.sample +
                         "\" is not in the dataset or has no robot pose";
      return false;
    }
    WorkingPoint p;
    p.name = spec.name.empty() ? "p" + std::to_string(i + 1) : spec.name;
    p.in_camera = spec.in_camera;
    p.sample = sample->id;
    const Eigen::Matrix<double, 3, 12> j = WorkingPointJacobian(
        calibration.setup, calibration.robot_side, calibration.world_side, b,
        spec.in_camera, &p.in_base);
    p.calibration_covariance = j * calibration.covariance * j.transpose();
    p.robot_covariance = RobotShare(calibration, dataset, *sample, b,
                                    p.in_base);
    p.calibration_semi_axes_mm =
        ThreeSigmaSemiAxesMm(p.calibration_covariance, &p.calibration_axes);
    p.robot_semi_axes_mm = ThreeSigmaSemiAxesMm(p.robot_covariance);
    p.total_semi_axes_mm =
        ThreeSigmaSemiAxesMm(p.calibration_covariance + p.robot_covariance);
    points->push_back(p);
  }
  return true;
}

void AddPointDisplacements(const StoredCalibration& stored,
                           const Rigid3d& new_robot_side,
                           const Rigid3d& new_world_side,
                           const Matrix12d& displacement_covariance,
                           const Dataset& dataset,
                           std::vector<WorkingPoint>* points) {
  for (WorkingPoint& p : *points) {
    Rigid3d b;
    if (FindSample(dataset, p.sample, &b) == nullptr) continue;
    Eigen::Vector3d stored_base, new_base;
    const Eigen::Matrix<double, 3, 12> j = WorkingPointJacobian(
        stored.setup, stored.robot_side, stored.world_side, b, p.in_camera,
        &stored_base);
    WorkingPointJacobian(stored.setup, new_robot_side, new_world_side, b,
                         p.in_camera, &new_base);
    const Eigen::Vector3d d = new_base - stored_base;
    const Eigen::Matrix3d c = j * displacement_covariance * j.transpose();
    const Eigen::Vector3d u = d.norm() > 0.0 ? Eigen::Vector3d(d.normalized())
                                             : Eigen::Vector3d::UnitX();
    p.displacement_mm = d * 1e3;
    p.displacement_std_mm = std::sqrt(u.dot(c * u)) * 1e3;
  }
}

}  // namespace handeye
