#include "refine/view_information.h"

#include <cmath>
#include <memory>

#include <ceres/cost_function.h>

#include "refine/cost_functions.h"
#include "refine/pose_manifold.h"

namespace handeye {

namespace {

using PlusJacobian = Eigen::Matrix<double, kPoseParameterSize,
                                   kPoseTangentSize, Eigen::RowMajor>;
using CornerJacobian =
    Eigen::Matrix<double, 2, kPoseParameterSize, Eigen::RowMajor>;

}  // namespace

bool ViewInformation(Setup setup, const CameraModel& camera,
                     const Rigid3d& robot_side, const Rigid3d& world_side,
                     const std::vector<ViewCorners>& views,
                     double pixel_sigma,
                     std::vector<InformationMatrix>* information,
                     std::string* error) {
  if (!camera.HasIntrinsics()) {
    *error = "view information: the camera has no intrinsics";
    return false;
  }
  if (!(pixel_sigma > 0.0) || !std::isfinite(pixel_sigma)) {
    *error = "view information: pixel_sigma must be positive and finite";
    return false;
  }
  double robot[kPoseParameterSize], world[kPoseParameterSize];
  Rigid3ToParameters(robot_side, robot);
  Rigid3ToParameters(world_side, world);
  // Ambient (7) to tangent (6) of each unknown, at the estimate.
  const RigidRightManifold manifold;
  PlusJacobian plus_robot, plus_world;
  manifold.PlusJacobian(robot, plus_robot.data());
  manifold.PlusJacobian(world, plus_world.data());
  const double intrinsics[kIntrinsicsSize] = {camera.fx, camera.fy, camera.cx,
                                              camera.cy};
  const Eigen::Matrix<double, kDistortionSize, 1> distortion =
      PaddedDistortion(camera);

  information->assign(views.size(), InformationMatrix::Zero());
  const double* parameters[2] = {robot, world};
  for (size_t v = 0; v < views.size(); ++v) {
    InformationMatrix& info = (*information)[v];
    for (const Eigen::Vector3d& corner : views[v].corners_in_target) {
      // The residual's value does not enter the information, only its
      // Jacobian: any observed position will do.
      const std::unique_ptr<ceres::CostFunction> cost(
          FixedCameraCornerCost::Create(setup, views[v].base_from_flange,
                                        intrinsics, distortion.data(), corner,
                                        Eigen::Vector2d::Zero(),
                                        pixel_sigma));
      double residuals[2];
      CornerJacobian j_robot, j_world;
      double* jacobians[2] = {j_robot.data(), j_world.data()};
      if (!cost->Evaluate(parameters, residuals, jacobians)) {
        *error = "view information: view " + std::to_string(v + 1) +
                 " has a target corner at or behind the camera";
        return false;
      }
      Eigen::Matrix<double, 2, 12> j;
      j.leftCols<6>() = j_robot * plus_robot;
      j.rightCols<6>() = j_world * plus_world;
      info.noalias() += j.transpose() * j;
    }
  }
  return true;
}

}  // namespace handeye
