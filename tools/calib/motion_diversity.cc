#include "tools/calib/motion_diversity.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "core/axyb_mapping.h"
#include "core/rotation.h"

namespace handeye {
namespace {

// Advice thresholds: the weakest direction's share of the rotation energy
// (1/3 for an even spread; 5% is about 13 deg of rotation about it for
// every 60 deg about the others) and the largest relative rotation.
constexpr double kWeakShare = 0.05;
constexpr double kSmallRotationDeg = 15.0;

// Words for a direction in the camera frame (x right, y down, z forward).
std::string DescribeCameraAxis(const Eigen::Vector3d& axis) {
  static const char* const kNames[3] = {
      "the camera's x axis (tilt the view up and down)",
      "the camera's y axis (pan the view left and right)",
      "the camera's optical axis z (roll the camera about its line of sight)"};
  int k = 0;
  axis.cwiseAbs().maxCoeff(&k);
  if (std::abs(axis[k]) > 0.9) return kNames[k];
  char buffer[120];
  std::snprintf(buffer, sizeof(buffer),
                "the direction [%.2f, %.2f, %.2f] of the camera frame (x "
                "right, y down, z forward)",
                axis.x(), axis.y(), axis.z());
  return buffer;
}

}  // namespace

MotionDiversity ComputeMotionDiversity(Setup setup,
                                       const std::vector<ViewRecord>& records,
                                       const ClosedFormSummary& chosen) {
  MotionDiversity m;
  m.gap = chosen.gap;
  m.rho = chosen.rho;
  std::vector<const ViewRecord*> used;
  for (const ViewRecord& r : records) {
    if (r.used) used.push_back(&r);
  }
  double largest_deg = 0.0;
  for (size_t k = 1; k < used.size(); ++k) {
    const Rigid3d a_prev = AxybA(setup, used[k - 1]->base_from_flange);
    const Rigid3d a_next = AxybA(setup, used[k]->base_from_flange);
    const Eigen::Vector3d w =
        LogSO3((a_next.Inverse() * a_prev).RotationMatrix());
    MotionRotation rotation;
    rotation.from_id = used[k - 1]->id;
    rotation.to_id = used[k]->id;
    rotation.angle_deg = w.norm() * kRadToDeg;
    if (w.norm() > 1e-12) rotation.axis = w.normalized();
    m.rotations.push_back(rotation);
  }
  // camera_j_from_camera_i = B_j^-1 B_i over all pairs: independent of the
  // order in which the views were taken.
  Eigen::Matrix3d energy = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < used.size(); ++i) {
    const Rigid3d b_i = AxybB(used[i]->camera_from_target);
    for (size_t j = i + 1; j < used.size(); ++j) {
      const Rigid3d b_j = AxybB(used[j]->camera_from_target);
      const Eigen::Vector3d w =
          LogSO3((b_j.Inverse() * b_i).RotationMatrix());
      energy += w * w.transpose();
      largest_deg = std::max(largest_deg, w.norm() * kRadToDeg);
    }
  }
  std::vector<std::string> advice;
  if (energy.trace() > 0.0) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(energy);
    Eigen::Vector3d axis = eigen.eigenvectors().col(0);
    int k = 0;
    axis.cwiseAbs().maxCoeff(&k);
    if (axis[k] < 0.0) axis = -axis;
    m.weakest_axis_camera = axis;
    m.weakest_axis_share =
        std::max(0.0, eigen.eigenvalues()[0]) / energy.trace();
    if (m.weakest_axis_share < kWeakShare ||
        chosen.status == ClosedFormStatus::kWeak) {
      char buffer[240];
      std::snprintf(buffer, sizeof(buffer),
                    "rotations about %s are scarce (%.1f%% of the rotation; "
                    "an even spread gives 33%%): add views rotated about it "
                    "by 20 deg or more",
                    DescribeCameraAxis(axis).c_str(),
                    100.0 * m.weakest_axis_share);
      advice.push_back(buffer);
    }
  }
  if (used.size() >= 2 && largest_deg < kSmallRotationDeg) {
    char buffer[200];
    std::snprintf(buffer, sizeof(buffer),
                  "the views differ by at most %.1f deg of rotation: spread "
                  "the orientations wider (30 deg or more between views)",
                  largest_deg);
    advice.push_back(buffer);
  }
  if (chosen.status == ClosedFormStatus::kWeak && !chosen.message.empty()) {
    advice.push_back("the closed form reports: " + chosen.message);
  }
  for (size_t i = 0; i < advice.size(); ++i) {
    m.advice += (i > 0 ? "; " : "") + advice[i];
  }
  return m;
}

}  // namespace handeye
