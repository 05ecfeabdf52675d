// Internal to the refinement: the parameter storage, the views and their
// corners, and the construction of the ceres::Problem (rebuilt for every
// stage so each stage has exactly its residuals and loss). Public only so
// that refinement.cc stays one concept; not part of the stable API.
#ifndef HANDEYE_REFINE_INTERNAL_REFINEMENT_PROBLEM_H_
#define HANDEYE_REFINE_INTERNAL_REFINEMENT_PROBLEM_H_

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ceres/problem.h>

#include "core/dataset.h"
#include "core/kinematics.h"
#include "refine/internal/noise_estimation.h"
#include "refine/internal/kinematic_corner_cost.h"
#include "refine/fixed_parameters.h"
#include "refine/parameter_labels.h"
#include "refine/pose_manifold.h"
#include "refine/refinement.h"

namespace handeye {
namespace internal {

// A residual block of the last Build, what it whitens (kCornerBlock: one
// corner under a robust loss, else all of a view's kept corners in order,
// refine/internal/stacked_cost.h) and its view.
struct BlockTag {
  ceres::ResidualBlockId id = nullptr;
  BlockKind kind = kCornerBlock;
  int view = -1;   // index into views()
  int robot = -1;  // the view's robot pose (its correction's cluster)
};

struct CornerTerm {
  int id = 0;
  Eigen::Vector3d in_target = Eigen::Vector3d::Zero();
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  bool kept = true;
};

// One robot pose (a sample): its measured base_from_flange and the blocks
// its robot correction lives in, shared by every camera's view of it.
struct RobotPose {
  std::string id;  // the sample's id
  Rigid3d measured_base_from_flange;
  double base_from_flange[kPoseParameterSize] = {0, 0, 0, 1, 0, 0, 0};
  std::vector<double> joints;            // one per robot joint
  std::vector<double> joint_correction;  // same size (when the joints used)
  // FK of the pose, shared by its corner costs (when the joints are used).
  std::shared_ptr<const ViewKinematics> kinematics;
};

// One camera's observation of the target in one sample: for one camera
// the sample itself (id = the sample's id), for a rig "<sample>/<camera>".
struct View {
  std::string id;
  int robot = 0;   // index into robot_poses()
  int camera = 0;  // index into the cameras (0 for one camera)
  bool usable = true;  // false: left out from the start (see reason)
  bool kept = true;    // false: unusable or rejected as an outlier
  std::string reason;
  bool pose_only = false;
  Rigid3d camera_from_target;
  std::vector<CornerTerm> corners;
};

// One camera's blocks: its unknown (flange_from_camera | base_from_camera,
// for a rig flange_from_<id> | base_from_<id>), the coordinates of it held,
// and its intrinsics and distortion with their free masks.
struct CameraBlocks {
  std::string id;  // "camera" for one camera, the rig's camera id
  CameraModel model;
  double unknown[kPoseParameterSize] = {0, 0, 0, 1, 0, 0, 0};
  std::array<bool, kPoseTangentSize> held = {};
  double intrinsics[4] = {0, 0, 0, 0};
  double distortion[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::vector<bool> intrinsics_free = std::vector<bool>(4, false);
  std::vector<bool> distortion_free = std::vector<bool>(8, false);
};

// The robust loss of `type` at `scale` (whitened units); null for kNone.
ceres::LossFunction* MakeLoss(LossType type, double scale);
// The labels of a pose block named `name` (formats.md's tangent
// [rx ry rz tx ty tz], reported in degrees and millimetres); `held`
// coordinates are not free.
LabeledBlock PoseLabels(const std::string& name, double* values,
                        const std::array<bool, kPoseTangentSize>& held = {});

class RefinementProblem {
 public:
  RefinementProblem(const Dataset& dataset, const RefineOptions& options);

  // Checks the input against the options, builds the views and the starting
  // parameters. Unusable samples are recorded in summary->rejected_views;
  // returns false (with `error`) when the input cannot be refined as asked.
  // A rig (core/rig.h): one view per camera that saw the target in a
  // sample, every view of a sample sharing its robot pose.
  bool Initialize(const RefineInput& initial, RefineSummary* summary,
                  std::string* error);

  // Adds every parameter block and the residuals of the kept views and
  // corners to `problem` (empty), with the robust loss when `robust`.
  void Build(bool robust, ceres::Problem* problem);

  bool rig() const { return rig_; }
  int num_cameras() const { return static_cast<int>(cameras_.size()); }
  // The unknowns a view of camera `camera` sees: robot_side is
  // flange_from_<camera> (eye_in_hand) or the shared flange_from_target,
  // world_side the shared base_from_target or base_from_<camera>.
  double* robot_side(int camera);
  double* world_side(int camera);
  const double* robot_side(int camera) const;
  const double* world_side(int camera) const;

  // The whitening sigma of a corner coordinate (pixels) in the costs built
  // from now on; options.pixel_sigma until set.
  double corner_sigma() const { return sigma_[kPixelGroup]; }
  void set_corner_sigma(double sigma) { sigma_[kPixelGroup] = sigma; }
  // The whitening sigma of every group (SI, px for the corners). Before
  // Initialize: a robot group set > 0 turns its per-sample corrections on
  // (the options' joint_correction_sigma_rad / pose_correction_sigma_*
  // are the defaults).
  double sigma(Group group) const { return sigma_[group]; }
  void set_sigma(Group group, double sigma) { sigma_[group] = sigma; }
  bool joint_corrections() const { return joint_corrections_; }
  bool pose_corrections() const { return pose_corrections_; }
  bool has_pose_only() const;
  // The residual blocks of the last Build, in the order they were added.
  const std::vector<BlockTag>& block_tags() const { return block_tags_; }
  // The rotation (rad) and translation (m) residual of a pose-only view at
  // the current parameters.
  void PoseResidual(const View& view, double* rotation_rad,
                    double* translation_m) const;
  bool has_corners() const;
  // Problems with terms of known sigma besides the corners: the joint or
  // pose correction priors, whose weight against the corners is only right
  // when the corners are whitened by their actual noise.
  // The prior on the two unknowns (options.prior) counts too.
  bool has_priors() const {
    return joint_corrections_ || pose_corrections_ ||
           options_.prior.has_value();
  }

  // Euclidean reprojection error of one corner at the current parameters
  // (infinity behind the camera).
  double CornerResidualPx(const View& view, const CornerTerm& corner) const;
  // Per-corner RMS over kept corners of kept views; the norms when asked.
  double CornerRms(std::vector<double>* residuals) const;

  // One camera: the poses, then the robot's DH offsets, then the camera
  // (formats.md order). A rig: each camera's unknown, the shared one, the
  // DH offsets, then each camera's intrinsics and distortion.
  std::vector<LabeledBlock> Labels();
  // Holds a coordinate at its current value (a pose's too: its manifold
  // then leaves it out, refine/internal/pose_subset_manifold.h).
  void FixCoordinate(const LabeledBlock& block, int coordinate);
  // Sets each named coordinate to its value (SI) and holds it (after
  // Initialize). False (with `error`, one line) for an unknown name (the
  // valid ones listed) or a pose's rotation coordinate.
  bool HoldValues(const std::vector<HeldValue>& values, std::string* error);
  // Whether a coordinate is held by HoldValues (the user's), by name.
  bool HeldByUser(const std::string& name) const;
  const std::vector<std::string>& UserHeldNames() const {
    return held_by_user_;
  }
  const std::vector<HeldRecord>& UserHeldRecords() const {
    return user_held_records_;
  }
  // Build(robust = false) with the named held coordinates free again (the
  // state otherwise unchanged).
  void BuildWithUserHeldFree(const std::vector<std::string>& names,
                             ceres::Problem* problem);
  // While set, Build gives every pose block all six coordinates (for the
  // undetermined-direction test and the check of the held values).
  void set_release_held(bool release) { release_held_ = release; }
  const std::vector<FixedParameter>& OptionFixed() const {
    return option_fixed_;
  }

  // The per-sample nuisance blocks of the robot poses with a kept view:
  // joint corrections, or the base_from_flange blocks (free only with pose
  // corrections or for pose-only samples).
  std::vector<double*> NuisanceBlocks();
  // The nuisance block of a view's robot pose (null when the pose goes
  // through the kinematics uncorrected); whether the last Build added it
  // and left it free is the problem's to say.
  const double* NuisanceBlock(const View& view) const;

  int NumKeptViews() const;
  const std::vector<View>& views() const { return views_; }
  std::vector<View>& mutable_views() { return views_; }
  const std::vector<RobotPose>& robot_poses() const { return robot_poses_; }
  std::vector<SampleResidual> SampleResiduals() const;

  void FillResult(RefineResult* result) const;
  // The starting point that is `result`'s answer (a rig's cameras too).
  static RefineInput InputOf(const RefineResult& result);
  // Takes the state of `solved` (a problem of the same dataset and options,
  // another robot model, initialized): X, Y, the camera and DH values and
  // their free masks, the sigmas of the non-robot groups, and which views
  // and corners are kept. False when the views do not match (a view kept
  // there is not usable here).
  bool AdoptState(const RefinementProblem& solved);
  // Fills the 3-sigma semi-axes of the target origin in the base frame.
  void PropagateTargetOrigin(CovarianceReport* report) const;

 private:
  bool InitializeRobot(std::string* error);
  bool InitializeCameras(const RefineInput& initial, std::string* error);
  // The views of one sample (one per camera that saw the target), robot
  // pose `robot`; false (with `error`) when the input is refused.
  bool AddSampleViews(const Sample& sample, int robot,
                      const std::vector<Eigen::Vector3d>& corners_in_target,
                      RefineSummary* summary, std::string* error);
  void AddViewObservation(const std::vector<CornerObservation>& corners,
                          const std::optional<Rigid3d>& camera_from_target,
                          const std::vector<Eigen::Vector3d>& in_target,
                          View* view, RefineSummary* summary);
  void DropViewsBehindCamera(RefineSummary* summary);
  // Adds a robot pose's nuisance block (and its prior) the first time one
  // of its views is built.
  void AddRobotPoseBlocks(View* view, ceres::Problem* problem);
  void AddPoseObservation(View* view, bool robust, ceres::LossFunction* loss,
                          ceres::Problem* problem);
  ceres::CostFunction* MakeCornerCost(const View& view,
                                      const CornerTerm& corner) const;
  std::vector<double*> CornerBlocks(View* view);
  Rigid3d CurrentBaseFromFlange(const View& view) const;
  // The camera blocks of a pose block (null when it is none), and which
  // held mask is its.
  std::array<bool, kPoseTangentSize>* HeldOf(const double* pose_block);
  const CameraBlocks& camera(const View& view) const {
    return cameras_[view.camera];
  }

  const Dataset& dataset_;
  const RefineOptions& options_;
  bool rig_ = false;
  bool use_fk_ = false;             // base_from_flange = FK(joints)
  bool joint_corrections_ = false;  // with per-sample joint corrections
  bool pose_corrections_ = false;   // measured poses freed with a prior
  // Measured poses and known cameras: the 14-derivative functor.
  bool fixed_camera_ = false;
  std::shared_ptr<const RobotModel> robot_;
  double sigma_[kNumGroups];
  std::vector<BlockTag> block_tags_;
  // Which robot poses' blocks the current Build added.
  std::vector<bool> robot_built_;

  // The unknown every camera shares (base_from_target | flange_from_target).
  double shared_[kPoseParameterSize] = {0, 0, 0, 1, 0, 0, 0};
  std::array<bool, kPoseTangentSize> shared_held_ = {};
  std::vector<CameraBlocks> cameras_;
  std::vector<double> dh_;
  std::vector<bool> dh_free_;
  std::vector<FixedParameter> option_fixed_;
  std::vector<std::string> held_by_user_;
  std::vector<HeldRecord> user_held_records_;
  bool release_held_ = false;
  std::vector<RobotPose> robot_poses_;
  std::vector<View> views_;
};

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_REFINEMENT_PROBLEM_H_
