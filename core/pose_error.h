// The error of one rigid transform relative to another in the
// right-perturbation tangent that result.yaml's covariances use
// (formats.md; the tangent of refine/pose_manifold.h): radians, metres.
#ifndef HANDEYE_CORE_POSE_ERROR_H_
#define HANDEYE_CORE_POSE_ERROR_H_

#include <Eigen/Core>

#include "core/rigid3.h"

namespace handeye {

// [Log(R_ref^T R_est), t_est - t_ref]: the rotation vector (QuaternionLog
// of core/rotation.h, angle in [0, pi]) that turns `reference` into
// `estimate` when applied on the right, then the translation difference.
// Both rotations are normalised first.
Eigen::Matrix<double, 6, 1> PoseTangentError(const Rigid3d& estimate,
                                             const Rigid3d& reference);

}  // namespace handeye

#endif  // HANDEYE_CORE_POSE_ERROR_H_
