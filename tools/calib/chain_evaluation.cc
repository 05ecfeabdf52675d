#include "tools/calib/chain_evaluation.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/axyb_mapping.h"
#include "core/camera.h"
#include "core/kinematics.h"
#include "core/rotation.h"
#include "core/target.h"

namespace handeye {
namespace {

double Round4(double value) { return std::round(value * 1e4) / 1e4; }

std::string CornerKey(const std::string& sample_id, int corner_id) {
  return sample_id + "/" + std::to_string(corner_id);
}

}  // namespace

ChainEstimate EstimateOf(const RefineResult& refined) {
  ChainEstimate e;
  e.robot_side = refined.robot_side;
  e.world_side = refined.world_side;
  e.robot = refined.robot;
  e.camera = refined.camera;
  e.joint_corrections = refined.joint_corrections;
  e.corrected_base_from_flange = refined.corrected_base_from_flange;
  return e;
}

ChainEstimate EstimateOf(const Rigid3d& robot_side, const Rigid3d& world_side) {
  ChainEstimate e;
  e.robot_side = robot_side;
  e.world_side = world_side;
  return e;
}

bool EstimatedBaseFromFlange(const Dataset& dataset,
                             const Sample& sample,
                             const ChainEstimate& estimate,
                             Rigid3d* base_from_flange) {
  const auto corrected = estimate.corrected_base_from_flange.find(sample.id);
  if (corrected != estimate.corrected_base_from_flange.end()) {
    *base_from_flange = corrected->second;
    return true;
  }
  // As the refinement does: through the kinematics when it refined them or
  // corrected the joints, else the measured pose first (SampleBaseFromFlange).
  const bool through_kinematics =
      estimate.robot.has_value() || !estimate.joint_corrections.empty();
  if (!through_kinematics || !sample.joints.has_value()) {
    return SampleBaseFromFlange(dataset, sample, base_from_flange);
  }
  const RobotModel* robot = estimate.robot.has_value() ? &*estimate.robot
                            : dataset.robot.has_value() ? &*dataset.robot
                                                        : nullptr;
  if (robot == nullptr ||
      static_cast<int>(sample.joints->size()) != robot->NumJoints()) {
    return SampleBaseFromFlange(dataset, sample, base_from_flange);
  }
  std::vector<double> q = *sample.joints;
  const auto correction = estimate.joint_corrections.find(sample.id);
  if (correction != estimate.joint_corrections.end() &&
      correction->second.size() == q.size()) {
    for (size_t j = 0; j < q.size(); ++j) q[j] += correction->second[j];
  }
  *base_from_flange = ForwardKinematics(*robot, q);
  return true;
}

std::vector<std::string> RejectedKeys(const RefineSummary& summary) {
  std::vector<std::string> keys;
  for (const RejectedCorner& c : summary.rejected_corners) {
    keys.push_back(CornerKey(c.sample_id, c.corner_id));
  }
  for (const SampleResidual& s : summary.samples) {
    if (!s.used) keys.push_back(s.sample_id);
  }
  return keys;
}

std::vector<CornerResidual> ComputeCornerResiduals(
    const Dataset& dataset,
    const ChainEstimate& estimate,
    const std::vector<std::string>& rejected) {
  std::vector<CornerResidual> out;
  if (!dataset.target.has_value()) return out;
  const CameraModel* camera = estimate.camera.has_value() ? &*estimate.camera
                              : dataset.camera.has_value() ? &*dataset.camera
                                                           : nullptr;
  if (camera == nullptr || !camera->HasIntrinsics()) return out;
  const std::set<std::string> rejected_set(rejected.begin(), rejected.end());
  const std::vector<Eigen::Vector3d> points = CornersInTarget(*dataset.target);
  for (const Sample& sample : dataset.samples) {
    Rigid3d base_from_flange;
    if (sample.corners.empty() ||
        !EstimatedBaseFromFlange(dataset, sample, estimate,
                                 &base_from_flange)) {
      continue;
    }
    const Rigid3d camera_from_target =
        SceneCameraFromTarget(dataset.setup, estimate.robot_side,
                              estimate.world_side, base_from_flange);
    const bool view_rejected = rejected_set.count(sample.id) > 0;
    for (const CornerObservation& corner : sample.corners) {
      if (corner.id < 0 || corner.id >= static_cast<int>(points.size())) {
        continue;
      }
      Eigen::Vector2d uv;
      if (!Project(*camera, camera_from_target * points[corner.id], &uv)) {
        continue;
      }
      CornerResidual r;
      r.sample_id = sample.id;
      r.corner_id = corner.id;
      r.u = Round4(corner.uv.x());
      r.v = Round4(corner.uv.y());
      r.du = Round4(corner.uv.x() - uv.x());
      r.dv = Round4(corner.uv.y() - uv.y());
      r.kept = !view_rejected &&
               rejected_set.count(CornerKey(sample.id, corner.id)) == 0;
      out.push_back(r);
    }
  }
  return out;
}

double ResidualRms(const std::vector<CornerResidual>& residuals,
                   bool kept_only) {
  double sum = 0.0;
  int n = 0;
  for (const CornerResidual& r : residuals) {
    if (kept_only && !r.kept) continue;
    sum += r.du * r.du + r.dv * r.dv;
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

std::vector<ViewCorrection> ComputeViewCorrections(
    const Dataset& dataset, const ChainEstimate& estimate) {
  std::vector<ViewCorrection> out;
  if (estimate.joint_corrections.empty() &&
      estimate.corrected_base_from_flange.empty()) {
    return out;
  }
  // The same chain with zero corrections (the joint map is kept, zeroed, so
  // that poses still go through the kinematics).
  ChainEstimate uncorrected = estimate;
  for (auto& [id, correction] : uncorrected.joint_corrections) {
    std::fill(correction.begin(), correction.end(), 0.0);
  }
  uncorrected.corrected_base_from_flange.clear();
  for (const Sample& sample : dataset.samples) {
    if (estimate.joint_corrections.count(sample.id) == 0 &&
        estimate.corrected_base_from_flange.count(sample.id) == 0) {
      continue;
    }
    Rigid3d measured, corrected;
    if (!EstimatedBaseFromFlange(dataset, sample, uncorrected, &measured) ||
        !EstimatedBaseFromFlange(dataset, sample, estimate, &corrected)) {
      continue;
    }
    const Rigid3d delta = measured.Inverse() * corrected;
    ViewCorrection c;
    c.id = sample.id;
    c.rotation_deg = RotationAngle(delta.RotationMatrix()) * kRadToDeg;
    c.translation_mm = 1e3 * delta.translation.norm();
    out.push_back(c);
  }
  return out;
}

}  // namespace handeye
