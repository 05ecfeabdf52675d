// The projection of every camera model of core/camera.h with its analytic
// derivatives, in double: what the refinement's hand-differentiated cost
// functors (refine/internal/analytic_corner_cost.h) and the pose and intrinsics
// estimators use. tests/core/camera_models_test.cc checks each model
// against Ceres' Jets of core/camera_models.h.
#ifndef HANDEYE_CORE_CAMERA_JACOBIAN_H_
#define HANDEYE_CORE_CAMERA_JACOBIAN_H_

#include <Eigen/Core>

#include "core/camera.h"

namespace handeye {

using ProjectionPointJacobian = Eigen::Matrix<double, 2, 3, Eigen::RowMajor>;

// uv = project(point) through `model` (intrinsics 4, distortion the
// 8-entry block) and, each when not null: d uv / d point (2 x 3),
// d uv / d intrinsics (row-major 2 x 4) and d uv / d distortion (row-major
// 2 x 8; the columns past the model's coefficients are zero). Returns false
// outside the model's valid region (ProjectPoint's test, the same values).
bool ProjectWithJacobian(CameraModelType model, const double* intrinsics,
                         const double* distortion,
                         const Eigen::Vector3d& point, double* uv,
                         ProjectionPointJacobian* d_point,
                         double* d_intrinsics, double* d_distortion);

}  // namespace handeye

#endif  // HANDEYE_CORE_CAMERA_JACOBIAN_H_
