// A pose block with some tangent coordinates held: RigidRightManifold
// (refine/pose_manifold.h) restricted to the free coordinates of its
// tangent [rx ry rz tx ty tz], as ceres::SubsetManifold restricts a
// Euclidean block. A held translation coordinate (t <- t + dt) is held
// exactly: the pose's translation keeps its value on every step.
#ifndef HANDEYE_REFINE_INTERNAL_POSE_SUBSET_MANIFOLD_H_
#define HANDEYE_REFINE_INTERNAL_POSE_SUBSET_MANIFOLD_H_

#include <array>
#include <vector>

#include <ceres/manifold.h>

#include "refine/pose_manifold.h"

namespace handeye {

class PoseSubsetManifold final : public ceres::Manifold {
 public:
  // held[k]: tangent coordinate k is held (not all six).
  explicit PoseSubsetManifold(const std::array<bool, kPoseTangentSize>& held);
  int AmbientSize() const override { return kPoseParameterSize; }
  int TangentSize() const override { return static_cast<int>(free_.size()); }
  bool Plus(const double* x, const double* delta,
            double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x,
             double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

 private:
  RigidRightManifold full_;
  std::vector<int> free_;  // the free tangent coordinates, ascending
};

// The manifold of a pose block: RigidRightManifold when nothing is held.
ceres::Manifold* MakePoseManifold(
    const std::array<bool, kPoseTangentSize>& held);

}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_POSE_SUBSET_MANIFOLD_H_
