#include "refine/view_information.h"

#include <cmath>
#include <memory>

#include <Eigen/Cholesky>
#include <ceres/cost_function.h>

#include "refine/internal/cost_functions.h"
#include "refine/pose_manifold.h"

namespace handeye {

namespace {

using PlusJacobian = Eigen::Matrix<double, kPoseParameterSize,
                                   kPoseTangentSize, Eigen::RowMajor>;
using CornerJacobian =
    Eigen::Matrix<double, 2, kPoseParameterSize, Eigen::RowMajor>;

bool Positive(double value) { return value > 0.0 && std::isfinite(value); }

// The right-perturbation tangent of base_from_flange (RigidRightManifold:
// rotation vee(R^T dR), translation dt) per joint reading: 6 x N.
Eigen::MatrixXd JointTangent(const RobotModel& robot,
                             const std::vector<double>& joints) {
  Eigen::Matrix4d pose;
  std::vector<Eigen::Matrix4d> d_joints;
  ForwardKinematicsWithJacobian(robot, joints.data(), nullptr, &pose, nullptr,
                                &d_joints);
  const Eigen::Matrix3d rotation_transpose =
      pose.block<3, 3>(0, 0).transpose();
  Eigen::MatrixXd tangent(6, d_joints.size());
  for (size_t j = 0; j < d_joints.size(); ++j) {
    const Eigen::Matrix3d s =
        rotation_transpose * d_joints[j].block<3, 3>(0, 0);
    const Eigen::Matrix3d skew = 0.5 * (s - s.transpose());
    tangent.col(j) << skew(2, 1), skew(0, 2), skew(1, 0),
        d_joints[j].block<3, 1>(0, 3);
  }
  return tangent;
}

}  // namespace

bool ViewNoise::IsValid(std::string* error) const {
  if (!Positive(pixel_sigma)) {
    *error = "view information: pixel_sigma must be positive and finite";
    return false;
  }
  switch (robot) {
    case RobotNoise::kNone:
      return true;
    case RobotNoise::kPose:
      if (Positive(rotation_sigma_rad) && Positive(translation_sigma_m)) {
        return true;
      }
      *error = "view information: the pose model needs positive rotation "
               "and translation sigmas";
      return false;
    case RobotNoise::kJoints:
      if (Positive(joint_sigma_rad)) return true;
      *error = "view information: the joints model needs a positive joint "
               "sigma";
      return false;
    case RobotNoise::kAuto:
      break;
  }
  *error = "view information: the noise model must be none, pose or joints";
  return false;
}

bool ViewInformation(Setup setup, const CameraModel& camera,
                     const Rigid3d& robot_side, const Rigid3d& world_side,
                     const std::vector<ViewCorners>& views,
                     const ViewNoise& noise, const RobotModel* robot,
                     std::vector<InformationMatrix>* information,
                     std::string* error) {
  if (!camera.HasIntrinsics()) {
    *error = "view information: the camera has no intrinsics";
    return false;
  }
  if (!noise.IsValid(error)) return false;
  const bool joints = noise.robot == RobotNoise::kJoints;
  const bool with_robot = noise.robot != RobotNoise::kNone;
  if (joints && robot == nullptr) {
    *error = "view information: the joints model needs the robot model";
    return false;
  }
  double robot_block[kPoseParameterSize], world_block[kPoseParameterSize];
  Rigid3ToParameters(robot_side, robot_block);
  Rigid3ToParameters(world_side, world_block);
  // Ambient (7) to tangent (6) of each unknown, at the estimate.
  const RigidRightManifold manifold;
  PlusJacobian plus_robot, plus_world;
  manifold.PlusJacobian(robot_block, plus_robot.data());
  manifold.PlusJacobian(world_block, plus_world.data());
  double intrinsics[kIntrinsicsSize] = {camera.fx, camera.fy, camera.cx,
                                        camera.cy};
  Eigen::Matrix<double, kDistortionSize, 1> distortion =
      PaddedDistortion(camera);

  information->assign(views.size(), InformationMatrix::Zero());
  for (size_t v = 0; v < views.size(); ++v) {
    const ViewCorners& view = views[v];
    const std::string name = "view information: view " + std::to_string(v + 1);
    if (joints && static_cast<int>(view.joints.size()) != robot->NumJoints()) {
      *error = name + " has no joint readings for the joints model";
      return false;
    }
    double flange[kPoseParameterSize];
    Rigid3ToParameters(view.base_from_flange, flange);
    PlusJacobian plus_flange;
    manifold.PlusJacobian(flange, plus_flange.data());
    const int rows = 2 * static_cast<int>(view.corners_in_target.size());
    Eigen::MatrixXd j_unknowns(rows, 12);
    Eigen::MatrixXd j_flange(rows, 6);
    int row = 0;
    for (const Eigen::Vector3d& corner : view.corners_in_target) {
      // The residual's value does not enter the information, only its
      // Jacobian: any observed position will do.
      double residuals[2];
      CornerJacobian j_robot, j_world, j_bf;
      bool ok = false;
      if (with_robot) {
        const std::unique_ptr<ceres::CostFunction> cost(
            PoseCornerCost::Create(setup, corner, Eigen::Vector2d::Zero(),
                                   noise.pixel_sigma, camera.model));
        const double* parameters[5] = {robot_block, world_block, flange,
                                       intrinsics, distortion.data()};
        double* jacobians[5] = {j_robot.data(), j_world.data(), j_bf.data(),
                                nullptr, nullptr};
        ok = cost->Evaluate(parameters, residuals, jacobians);
      } else {
        const std::unique_ptr<ceres::CostFunction> cost(
            FixedCameraCornerCost::Create(
                setup, view.base_from_flange, intrinsics, distortion.data(),
                corner, Eigen::Vector2d::Zero(), noise.pixel_sigma,
                camera.model));
        const double* parameters[2] = {robot_block, world_block};
        double* jacobians[2] = {j_robot.data(), j_world.data()};
        ok = cost->Evaluate(parameters, residuals, jacobians);
      }
      if (!ok) {
        *error = name + " has a target corner at or behind the camera";
        return false;
      }
      j_unknowns.block<2, 6>(row, 0) = j_robot * plus_robot;
      j_unknowns.block<2, 6>(row, 6) = j_world * plus_world;
      if (with_robot) j_flange.middleRows<2>(row) = j_bf * plus_flange;
      row += 2;
    }
    InformationMatrix& info = (*information)[v];
    info.noalias() = j_unknowns.transpose() * j_unknowns;
    if (!with_robot || rows == 0) continue;
    // The view's robot correction d and its prior precision.
    Eigen::MatrixXd j_correction;
    Eigen::VectorXd prior;
    if (joints) {
      j_correction = j_flange * JointTangent(*robot, view.joints);
      prior = Eigen::VectorXd::Constant(
          j_correction.cols(),
          1.0 / (noise.joint_sigma_rad * noise.joint_sigma_rad));
    } else {
      j_correction = j_flange;
      prior.resize(6);
      prior << Eigen::Vector3d::Constant(1.0 / (noise.rotation_sigma_rad *
                                                noise.rotation_sigma_rad)),
          Eigen::Vector3d::Constant(1.0 / (noise.translation_sigma_m *
                                           noise.translation_sigma_m));
    }
    Eigen::MatrixXd correction_block =
        j_correction.transpose() * j_correction;
    correction_block.diagonal() += prior;
    const Eigen::MatrixXd cross = j_correction.transpose() * j_unknowns;
    const Eigen::LLT<Eigen::MatrixXd> llt(correction_block);
    info.noalias() -= cross.transpose() * llt.solve(cross);
    info = 0.5 * (info + info.transpose()).eval();
  }
  return true;
}

bool ViewInformation(Setup setup, const CameraModel& camera,
                     const Rigid3d& robot_side, const Rigid3d& world_side,
                     const std::vector<ViewCorners>& views,
                     double pixel_sigma,
                     std::vector<InformationMatrix>* information,
                     std::string* error) {
  ViewNoise noise;
  noise.pixel_sigma = pixel_sigma;
  return ViewInformation(setup, camera, robot_side, world_side, views, noise,
                         nullptr, information, error);
}

}  // namespace handeye
