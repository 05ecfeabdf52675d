// Internal to the rig refinement (refine/rig_refinement.h): the problem of
// one camera rig, its parameter blocks and its views.
//
// Blocks: each camera's unknown and the shared one (pose manifold); with
// refine_intrinsics each camera's [fx fy cx cy] and distortion (as the
// single-camera refinement: intrinsics_mask, distortion_mask, the
// coefficients the model has); each sample's base_from_flange, held at the
// measured pose, or (joint corrections) each sample's joint correction,
// its base_from_flange FK(q + dq) of the dataset's robot. A corner of
// camera c in sample i depends on camera c's unknown, the shared one, and
// (when not fixed) camera c's intrinsics and sample i's pose or joint
// correction, which every camera of the sample shares.
#ifndef HANDEYE_REFINE_INTERNAL_RIG_PROBLEM_H_
#define HANDEYE_REFINE_INTERNAL_RIG_PROBLEM_H_

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <ceres/ceres.h>

#include "core/dataset.h"
#include "refine/internal/noise_estimation.h"
#include "refine/kinematic_corner_cost.h"
#include "refine/parameter_labels.h"
#include "refine/pose_manifold.h"
#include "refine/rig_refinement.h"

namespace handeye {
namespace internal {

struct RigCorner {
  Eigen::Vector3d in_target;
  Eigen::Vector2d uv;
  int id = 0;
  bool kept = true;
};

struct RigView {
  std::string sample_id;
  int sample = 0;  // index into dataset.samples (and the sample poses)
  int camera = 0;
  bool pose_only = false;
  Rigid3d camera_from_target;
  std::vector<RigCorner> corners;
  bool kept = true;  // false: rejected as an outlier view
  std::string reason;
};

class RigProblem {
 public:
  RigProblem(const Dataset& dataset, const RefineOptions& options)
      : dataset_(dataset), options_(options) {}

  bool Initialize(const RigRefineInput& initial, std::string* error);
  void Build(bool robust, ceres::Problem* problem);
  bool Solve(ceres::Problem* problem, RigRefineSummary* summary);
  // Euclidean residual of one corner (infinity behind the camera).
  double CornerResidualPx(const RigView& view, const RigCorner& c) const;
  void PoseResidual(const RigView& view, double* rot, double* trans) const;
  std::vector<double> KeptCornerNorms() const;
  // The single-camera refinement's rejection (outlier views among all
  // views of all cameras, then outlier corners), after the robust solve.
  void RejectOutliers(RigRefineSummary* summary);
  // Each camera's unknown, the shared one, then (refine_intrinsics) each
  // camera's intrinsics "<id>.fx" .. and distortion "<id>.k1" ...
  std::vector<LabeledBlock> Labels();
  void Fill(RigRefineResult* result, RigRefineSummary* summary) const;

  // Robot-pose corrections (robot_noise kPose or the pose correction
  // priors): each sample's base_from_flange is freed with the prior
  // PoseCorrectionPrior(measured, sigma_rotation, sigma_translation), one
  // correction shared by every camera's view of that sample. Joint
  // corrections (robot_noise kJoints or the joint correction prior): each
  // sample's joint correction dq is freed with the prior dq / sigma_joint
  // per joint, base_from_flange = FK(q + dq).
  bool corrections() const { return model_ != RobotNoise::kNone; }
  RobotNoise correction_model() const { return model_; }
  // Frees (kPose, kJoints) or holds at the measured poses (kNone) the
  // samples' robot poses with priors of sigma `first` (rad, rotation or
  // joint) and `second` (m, translation) from the next Build on, every
  // correction back at zero: the score test of the pixel-only solution and
  // the pixel-only refit of a correction model's observations (robot_noise
  // auto). kJoints needs the joints (Initialize with joints in the model or
  // `joints_available`).
  void SetCorrections(RobotNoise model, double first, double second);
  bool joints_available() const { return !kinematics_.empty(); }
  // Each sample's correction block: base_from_flange (kPose, kNone) or the
  // joint correction (kJoints).
  std::vector<double*> SampleBlocks() {
    std::vector<double*> blocks;
    if (model_ == RobotNoise::kJoints) {
      for (auto& dq : joint_corrections_) blocks.push_back(dq.data());
    } else {
      for (auto& pose : sample_poses_) blocks.push_back(pose.data());
    }
    return blocks;
  }
  // Any view with a target pose instead of corners.
  bool has_pose_only() const {
    for (const RigView& v : views_) {
      if (v.pose_only) return true;
    }
    return false;
  }
  // The whitening sigma of every group (refine/internal/noise_estimation.h:
  // the corners px, the priors rad and m; the joint prior rad, or m for a
  // prismatic joint).
  double sigma(Group group) const { return sigma_[group]; }
  void set_sigma(Group group, double sigma) { sigma_[group] = sigma; }
  // The residual blocks of the last Build and what each whitens: corners
  // (2 rows per corner), pose priors, joint priors (one row per joint).
  const std::vector<TaggedBlock>& tags() const { return tags_; }

  double* robot_block(int camera) {
    return dataset_.setup == Setup::kEyeInHand ? cameras_[camera].data()
                                               : shared_.data();
  }
  double* world_block(int camera) {
    return dataset_.setup == Setup::kEyeInHand ? shared_.data()
                                               : cameras_[camera].data();
  }

 private:
  bool fixed_cameras() const {
    return !options_.refine_intrinsics && !corrections();
  }
  // base_from_flange of a sample at its current correction.
  Rigid3d SamplePose(int sample) const;

  const Dataset& dataset_;
  const RefineOptions& options_;
  std::vector<std::array<double, 4>> intrinsics_;
  std::vector<std::array<double, 8>> distortion_;
  // Camera c's model (the projection of its corner costs).
  CameraModelType CameraType(size_t c) const {
    return dataset_.cameras[c].model.model;
  }
  std::vector<std::array<bool, 4>> intrinsics_free_;
  std::vector<std::array<bool, 8>> distortion_free_;
  std::vector<std::array<double, kPoseParameterSize>> cameras_;
  std::array<double, kPoseParameterSize> shared_;
  // base_from_flange of each sample (measured).
  std::vector<std::array<double, kPoseParameterSize>> sample_poses_;
  std::vector<RigView> views_;
  std::vector<Rigid3d> measured_poses_;
  // With the joints: each sample's kinematics and joint correction, and the
  // (zero, constant) kinematic offsets the corner cost takes.
  std::vector<std::shared_ptr<const ViewKinematics>> kinematics_;
  std::vector<std::vector<double>> joint_corrections_;
  std::vector<double> kinematic_offsets_;
  RobotNoise model_ = RobotNoise::kNone;
  double sigma_[kNumGroups] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  std::vector<TaggedBlock> tags_;
};

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_RIG_PROBLEM_H_
