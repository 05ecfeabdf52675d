#include "refine/internal/pose_subset_manifold.h"

#include <glog/logging.h>

namespace handeye {

PoseSubsetManifold::PoseSubsetManifold(
    const std::array<bool, kPoseTangentSize>& held) {
  for (int k = 0; k < kPoseTangentSize; ++k) {
    if (!held[k]) free_.push_back(k);
  }
  CHECK(!free_.empty()) << "a pose block with every coordinate held";
}

bool PoseSubsetManifold::Plus(const double* x, const double* delta,
                              double* x_plus_delta) const {
  double full[kPoseTangentSize] = {0, 0, 0, 0, 0, 0};
  for (size_t k = 0; k < free_.size(); ++k) full[free_[k]] = delta[k];
  return full_.Plus(x, full, x_plus_delta);
}

bool PoseSubsetManifold::PlusJacobian(const double* x,
                                      double* jacobian) const {
  double full[kPoseParameterSize * kPoseTangentSize];
  if (!full_.PlusJacobian(x, full)) return false;
  const int m = static_cast<int>(free_.size());
  for (int r = 0; r < kPoseParameterSize; ++r) {
    for (int k = 0; k < m; ++k) {
      jacobian[r * m + k] = full[r * kPoseTangentSize + free_[k]];
    }
  }
  return true;
}

bool PoseSubsetManifold::Minus(const double* y, const double* x,
                               double* y_minus_x) const {
  double full[kPoseTangentSize];
  if (!full_.Minus(y, x, full)) return false;
  for (size_t k = 0; k < free_.size(); ++k) y_minus_x[k] = full[free_[k]];
  return true;
}

bool PoseSubsetManifold::MinusJacobian(const double* x,
                                       double* jacobian) const {
  double full[kPoseTangentSize * kPoseParameterSize];
  if (!full_.MinusJacobian(x, full)) return false;
  for (size_t k = 0; k < free_.size(); ++k) {
    for (int c = 0; c < kPoseParameterSize; ++c) {
      jacobian[k * kPoseParameterSize + c] =
          full[free_[k] * kPoseParameterSize + c];
    }
  }
  return true;
}

ceres::Manifold* MakePoseManifold(
    const std::array<bool, kPoseTangentSize>& held) {
  for (bool h : held) {
    if (h) return new PoseSubsetManifold(held);
  }
  return new RigidRightManifold;
}

}  // namespace handeye
