// Internal to the rig refinement (refine/rig_refinement.h): the problem of
// one camera rig, its parameter blocks and its views.
//
// Blocks: each camera's unknown and the shared one (pose manifold); with
// refine_intrinsics each camera's [fx fy cx cy] and distortion (as the
// single-camera refinement: intrinsics_mask, distortion_mask, the
// coefficients the model has); each sample's base_from_flange, held at the
// measured pose. A corner of camera c in sample i depends on camera c's
// unknown, the shared one, and (when not fixed) camera c's intrinsics and
// sample i's pose, which every camera of the sample shares.
#ifndef HANDEYE_REFINE_INTERNAL_RIG_PROBLEM_H_
#define HANDEYE_REFINE_INTERNAL_RIG_PROBLEM_H_

#include <array>
#include <string>
#include <utility>
#include <vector>

#include <ceres/ceres.h>

#include "core/dataset.h"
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
  // correction shared by every camera's view of that sample.
  bool corrections() const { return corrections_; }
  // Frees (or holds at the measured poses) the samples' base_from_flange
  // with priors of these sigmas (rad, m) from the next Build on, every
  // correction back at zero: the score test of the pixel-only solution and
  // the pixel-only refit of a correction model's observations (robot_noise
  // auto).
  void SetCorrections(bool on, double rotation, double translation) {
    corrections_ = on;
    sigma_rotation_ = rotation;
    sigma_translation_ = translation;
    for (size_t i = 0; i < sample_poses_.size(); ++i) {
      Rigid3ToParameters(measured_poses_[i], sample_poses_[i].data());
    }
  }
  // Each sample's base_from_flange block (the corrections when freed).
  std::vector<double*> SampleBlocks() {
    std::vector<double*> blocks;
    for (auto& pose : sample_poses_) blocks.push_back(pose.data());
    return blocks;
  }
  // Any view with a target pose instead of corners.
  bool has_pose_only() const {
    for (const RigView& v : views_) {
      if (v.pose_only) return true;
    }
    return false;
  }
  // The whitening of the corners (px) and of the priors (rad, m).
  void SetWhitening(double pixel, double rotation, double translation) {
    sigma_px_ = pixel;
    sigma_rotation_ = rotation;
    sigma_translation_ = translation;
  }
  double sigma_px() const { return sigma_px_; }
  double sigma_rotation() const { return sigma_rotation_; }
  double sigma_translation() const { return sigma_translation_; }
  // The residual blocks of the last Build: 0 a corner, 1 a prior.
  const std::vector<std::pair<ceres::ResidualBlockId, int>>& tags() const {
    return tags_;
  }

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
    return !options_.refine_intrinsics && !corrections_;
  }
  Rigid3d SamplePose(int sample) const {
    return ParametersToRigid3(sample_poses_[sample].data());
  }

  const Dataset& dataset_;
  const RefineOptions& options_;
  std::vector<std::array<double, 4>> intrinsics_;
  std::vector<std::array<double, 8>> distortion_;
  std::vector<std::array<bool, 4>> intrinsics_free_;
  std::vector<std::array<bool, 8>> distortion_free_;
  std::vector<std::array<double, kPoseParameterSize>> cameras_;
  std::array<double, kPoseParameterSize> shared_;
  // base_from_flange of each sample (measured).
  std::vector<std::array<double, kPoseParameterSize>> sample_poses_;
  std::vector<RigView> views_;
  std::vector<Rigid3d> measured_poses_;
  bool corrections_ = false;
  double sigma_px_ = 1.0;
  double sigma_rotation_ = 0.0;
  double sigma_translation_ = 0.0;
  std::vector<std::pair<ceres::ResidualBlockId, int>> tags_;
};

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_RIG_PROBLEM_H_
