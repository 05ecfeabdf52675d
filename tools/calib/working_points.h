// The error at the point the robot works (calibrate / verify --point_mm,
// --points): a point in the camera frame mapped into the base frame through
// the answer, its 3-sigma ellipsoid split into
//  * the calibration's share: the answer's covariance through the map
//    (eye_in_hand p_base = base_from_flange * flange_from_camera * p, the
//    sample's robot pose taken as exact; eye_to_hand p_base =
//    base_from_camera * p), and
//  * the robot's share: the noise model's robot component at the sample's
//    pose, as it moves a point rigid with the flange (pose model:
//    base_from_flange <- base_from_flange Exp([w, t]) with the rotation and
//    translation sigmas; joints model: every joint by its sigma through the
//    kinematics; none: zero).
// The two are independent, so the total covariance is their sum.
#ifndef HANDEYE_TOOLS_CALIB_WORKING_POINTS_H_
#define HANDEYE_TOOLS_CALIB_WORKING_POINTS_H_

#include <string>
#include <vector>

#include "core/dataset.h"
#include "io/formats/working_point_io.h"
#include "tools/calib/stored_calibration.h"

namespace handeye {

// One WorkingPoint per spec at `calibration`'s answer and covariance, the
// robot poses from `dataset`'s samples. False with *error naming a sample
// that is not in the dataset or has no robot pose.
bool ComputeWorkingPoints(const StoredCalibration& calibration,
                          const Dataset& dataset,
                          const std::vector<WorkingPointSpec>& specs,
                          std::vector<WorkingPoint>* points,
                          std::string* error);

// The base-frame Jacobian of a working point with respect to the two
// unknowns (3 x 12, the covariance tangent of stored_calibration.h) and
// its position, at `base_from_flange`.
Eigen::Matrix<double, 3, 12> WorkingPointJacobian(
    Setup setup, const Rigid3d& robot_side, const Rigid3d& world_side,
    const Rigid3d& base_from_flange, const Eigen::Vector3d& in_camera,
    Eigen::Vector3d* in_base);

// verify: each point's displacement, where (new_robot_side, new_world_side)
// put it minus where the stored answer does (mm), and its std along that
// direction from the displacement covariance (12 x 12, SI).
void AddPointDisplacements(const StoredCalibration& stored,
                           const Rigid3d& new_robot_side,
                           const Rigid3d& new_world_side,
                           const Matrix12d& displacement_covariance,
                           const Dataset& dataset,
                           std::vector<WorkingPoint>* points);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_WORKING_POINTS_H_
