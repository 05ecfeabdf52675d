#include "refine/internal/refinement_problem.h"

#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "core/rig.h"
#include "core/rotation.h"
#include "core/target.h"
#include "refine/internal/analytic_corner_cost.h"
#include "refine/internal/cost_functions.h"
#include "refine/internal/pose_subset_manifold.h"
#include "refine/internal/stacked_cost.h"
#include "refine/unknowns_prior.h"

namespace handeye {
namespace internal {

namespace {

const char* const kIntrinsicsNames[4] = {"fx", "fy", "cx", "cy"};

void AddEuclidean(ceres::Problem* problem, double* values,
                  const std::vector<bool>& free) {
  const int n = static_cast<int>(free.size());
  problem->AddParameterBlock(values, n);
  std::vector<int> constant;
  for (int i = 0; i < n; ++i) {
    if (!free[i]) constant.push_back(i);
  }
  if (static_cast<int>(constant.size()) == n) {
    problem->SetParameterBlockConstant(values);
  } else if (!constant.empty()) {
    problem->SetManifold(values, new ceres::SubsetManifold(n, constant));
  }
}

}  // namespace

ceres::LossFunction* MakeLoss(LossType type, double scale) {
  switch (type) {
    case LossType::kNone: return nullptr;
    case LossType::kHuber: return new ceres::HuberLoss(scale);
    case LossType::kCauchy: return new ceres::CauchyLoss(scale);
    case LossType::kSoftL1: return new ceres::SoftLOneLoss(scale);
    case LossType::kTukey: return new ceres::TukeyLoss(scale);
  }
  return nullptr;
}

RefinementProblem::RefinementProblem(const Dataset& dataset,
                                     const RefineOptions& options)
    : dataset_(dataset),
      options_(options) {
  sigma_[kPixelGroup] = options.pixel_sigma;
  sigma_[kRobotJointGroup] = options.joint_correction_sigma_rad;
  sigma_[kRobotRotationGroup] = options.pose_correction_sigma_rad;
  sigma_[kRobotTranslationGroup] = options.pose_correction_sigma_m;
  sigma_[kPoseRotationGroup] = options.pose_sigma_rotation_rad;
  sigma_[kPoseTranslationGroup] = options.pose_sigma_translation_m;
}

double* RefinementProblem::robot_side(int camera) {
  return dataset_.setup == Setup::kEyeInHand ? cameras_[camera].unknown
                                             : shared_;
}
double* RefinementProblem::world_side(int camera) {
  return dataset_.setup == Setup::kEyeInHand ? shared_
                                             : cameras_[camera].unknown;
}
const double* RefinementProblem::robot_side(int camera) const {
  return const_cast<RefinementProblem*>(this)->robot_side(camera);
}
const double* RefinementProblem::world_side(int camera) const {
  return const_cast<RefinementProblem*>(this)->world_side(camera);
}

bool RefinementProblem::has_pose_only() const {
  for (const View& v : views_) {
    if (v.kept && v.pose_only) return true;
  }
  return false;
}

void RefinementProblem::PoseResidual(const View& view, double* rotation_rad,
                                     double* translation_m) const {
  std::unique_ptr<ceres::CostFunction> cost(PoseObservationCost::Create(
      dataset_.setup, view.camera_from_target, 1.0, 1.0));
  // Through the current kinematics when the chain is refined.
  double flange[kPoseParameterSize];
  Rigid3ToParameters(CurrentBaseFromFlange(view), flange);
  const double* blocks[3] = {robot_side(view.camera), world_side(view.camera),
                             flange};
  double r[6];
  cost->Evaluate(blocks, r, nullptr);
  *rotation_rad = Eigen::Vector3d(r[0], r[1], r[2]).norm();
  *translation_m = Eigen::Vector3d(r[3], r[4], r[5]).norm();
}

bool RefinementProblem::has_corners() const {
  for (const View& v : views_) {
    if (v.kept && !v.pose_only) return true;
  }
  return false;
}

namespace {

// Whether a sample observes the target (corners or a pose) in any view.
bool HasObservation(const Sample& sample, bool rig) {
  if (!rig) {
    return !sample.corners.empty() || sample.camera_from_target.has_value();
  }
  for (const CameraView& v : sample.views) {
    if (!v.corners.empty() || v.camera_from_target.has_value()) return true;
  }
  return false;
}

bool AnyCorners(const Dataset& dataset, bool rig) {
  for (const Sample& s : dataset.samples) {
    if (!rig && !s.corners.empty()) return true;
    for (const CameraView& v : s.views) {
      if (rig && !v.corners.empty()) return true;
    }
  }
  return false;
}

}  // namespace

bool RefinementProblem::InitializeRobot(std::string* error) {
  const char* const why = options_.refine_robot ? "refine_robot"
                                                : "joint corrections";
  if (!use_fk_) return true;
  if (!dataset_.robot.has_value()) {
    *error = std::string(why) + " needs the robot model (dataset.robot)";
    return false;
  }
  if (dataset_.robot->NumJoints() < 1) {
    *error = std::string(why) + " needs a robot with joints";
    return false;
  }
  robot_ = std::make_shared<const RobotModel>(*dataset_.robot);
  const int per_joint = KinematicParametersPerJoint(*robot_);
  const int n = per_joint * robot_->NumJoints();
  dh_.assign(n, 0.0);
  dh_free_.assign(n, false);
  if (!options_.refine_robot) return true;
  if (!options_.dh_mask.empty() &&
      static_cast<int>(options_.dh_mask.size()) != n) {
    *error = "dh_mask has " + std::to_string(options_.dh_mask.size()) +
             " entries; the robot needs " + std::to_string(n);
    return false;
  }
  const bool kinds[4] = {options_.refine_dh_a, options_.refine_dh_alpha,
                         options_.refine_dh_d, options_.refine_dh_theta};
  // The DH kind switches apply to DH chains; a URDF chain refines all
  // its offsets unless dh_mask says otherwise.
  for (int i = 0; i < n; ++i) {
    const bool kind_free = robot_->IsUrdf() || kinds[i % per_joint];
    dh_free_[i] = options_.dh_mask.empty() ? kind_free : options_.dh_mask[i];
    if (!dh_free_[i]) {
      option_fixed_.push_back(
          {KinematicParameterName(*robot_, i), "held fixed by the options"});
    }
  }
  return true;
}

bool RefinementProblem::InitializeCameras(const RefineInput& initial,
                                          std::string* error) {
  const bool any_corners = AnyCorners(dataset_, rig_);
  if (rig_) {
    if (initial.cameras.size() != dataset_.cameras.size()) {
      *error = "the rig refinement needs one starting transform per camera";
      return false;
    }
    if (options_.prior.has_value()) {
      *error = "a prior on the unknowns is for one camera, not a rig";
      return false;
    }
  } else if (any_corners && (!dataset_.camera.has_value() ||
                             !dataset_.camera->HasIntrinsics())) {
    *error = "samples carry corners but the camera has no intrinsics "
             "(calibrate them first)";
    return false;
  }
  if (any_corners && !dataset_.target.has_value()) {
    *error = "samples carry corners but the dataset has no target";
    return false;
  }
  const size_t n = rig_ ? dataset_.cameras.size() : 1;
  cameras_.assign(n, CameraBlocks());
  for (size_t c = 0; c < n; ++c) {
    CameraBlocks& camera = cameras_[c];
    camera.id = rig_ ? dataset_.cameras[c].id : "camera";
    if (rig_) {
      camera.model = dataset_.cameras[c].model;
      if (!camera.model.HasIntrinsics()) {
        *error = "camera '" + camera.id + "' has no intrinsics";
        return false;
      }
    } else if (any_corners) {
      camera.model = *dataset_.camera;
    } else {
      continue;  // pose-only samples: no camera model is used
    }
    camera.intrinsics[0] = camera.model.fx;
    camera.intrinsics[1] = camera.model.fy;
    camera.intrinsics[2] = camera.model.cx;
    camera.intrinsics[3] = camera.model.cy;
    const Eigen::Matrix<double, 8, 1> d = PaddedDistortion(camera.model);
    for (int i = 0; i < 8; ++i) camera.distortion[i] = d[i];
    if (!options_.refine_intrinsics) continue;
    for (int i = 0; i < 4; ++i) {
      camera.intrinsics_free[i] = options_.intrinsics_mask[i];
      if (!camera.intrinsics_free[i]) {
        option_fixed_.push_back({camera.id + "." + kIntrinsicsNames[i],
                                 "held fixed by the options"});
      }
    }
    const int m = camera.model.model == CameraModelType::kPinhole
                      ? 0
                      : static_cast<int>(camera.model.distortion.size());
    for (int i = 0; i < m && i < 8; ++i) {
      camera.distortion_free[i] = options_.distortion_mask[i];
    }
  }
  const bool in_hand = dataset_.setup == Setup::kEyeInHand;
  if (rig_) {
    for (size_t c = 0; c < n; ++c) {
      Rigid3ToParameters(initial.cameras[c], cameras_[c].unknown);
    }
    Rigid3ToParameters(in_hand ? initial.world_side : initial.robot_side,
                       shared_);
  } else {
    Rigid3ToParameters(initial.robot_side, robot_side(0));
    Rigid3ToParameters(initial.world_side, world_side(0));
  }
  return true;
}

void RefinementProblem::AddViewObservation(
    const std::vector<CornerObservation>& corners,
    const std::optional<Rigid3d>& camera_from_target,
    const std::vector<Eigen::Vector3d>& in_target, View* view,
    RefineSummary* summary) {
  auto drop = [&](const std::string& reason) {
    view->usable = view->kept = false;
    view->reason = reason;
    summary->rejected_views.push_back({view->id, reason});
  };
  if (!corners.empty()) {
    for (const CornerObservation& c : corners) {
      if (c.id < 0 || c.id >= static_cast<int>(in_target.size())) {
        summary->rejected_corners.push_back(
            {view->id, c.id, 0.0, "corner id not on the target"});
        continue;
      }
      CornerTerm term;
      term.id = c.id;
      term.in_target = in_target[c.id];
      term.uv = c.uv;
      view->corners.push_back(term);
    }
    if (static_cast<int>(view->corners.size()) <
        options_.min_corners_per_view) {
      drop("too few corners (" + std::to_string(view->corners.size()) + ")");
    }
  } else if (camera_from_target.has_value()) {
    view->pose_only = true;
    view->camera_from_target = *camera_from_target;
  } else {
    drop("no corners and no camera_from_target");
  }
}

bool RefinementProblem::AddSampleViews(
    const Sample& sample, int robot,
    const std::vector<Eigen::Vector3d>& corners_in_target,
    RefineSummary* summary, std::string* error) {
  RobotPose pose;
  pose.id = sample.id;
  const char* const why = options_.refine_robot ? "refine_robot"
                                                : "joint corrections";
  if (use_fk_) {
    if (!sample.joints.has_value()) {
      *error = std::string(why) + " needs joint readings: sample '" +
               sample.id + "' gives " +
               (sample.base_from_flange.has_value() ? "base_from_flange only"
                                                    : "no robot pose");
      return false;
    }
    const int joints = robot_->NumJoints();
    if (static_cast<int>(sample.joints->size()) != joints) {
      *error = "sample '" + sample.id + "' has " +
               std::to_string(sample.joints->size()) +
               " joint readings; the robot has " + std::to_string(joints) +
               " joints";
      return false;
    }
    if (!HasObservation(sample, rig_)) {
      *error = std::string(why) +
               " needs corner observations or camera_from_target: sample '" +
               sample.id + "' has neither";
      return false;
    }
    pose.joints = *sample.joints;
    pose.joint_correction.assign(joints, 0.0);
    pose.kinematics = std::make_shared<ViewKinematics>(robot_, pose.joints);
  }
  const bool has_pose =
      SampleBaseFromFlange(dataset_, sample, &pose.measured_base_from_flange);
  if (has_pose) {
    Rigid3ToParameters(pose.measured_base_from_flange, pose.base_from_flange);
  }
  robot_poses_.push_back(pose);
  // One view per camera observation: the sample's own, or a rig's views.
  struct Observation {
    std::string id;
    int camera = 0;
    const std::vector<CornerObservation>* corners = nullptr;
    const std::optional<Rigid3d>* camera_from_target = nullptr;
  };
  std::vector<Observation> observations;
  if (!rig_) {
    observations.push_back(
        {sample.id, 0, &sample.corners, &sample.camera_from_target});
  } else {
    for (const CameraView& v : sample.views) {
      const int camera = RigCameraIndex(dataset_, v.camera);
      if (camera < 0) {
        *error = "sample \"" + sample.id + "\": unknown camera '" + v.camera +
                 "'";
        return false;
      }
      observations.push_back({sample.id + "/" + v.camera, camera, &v.corners,
                              &v.camera_from_target});
    }
  }
  for (const Observation& o : observations) {
    View view;
    view.id = o.id;
    view.robot = robot;
    view.camera = o.camera;
    if (!has_pose) {
      view.usable = view.kept = false;
      view.reason =
          "no robot pose (neither base_from_flange nor joints with a robot)";
      summary->rejected_views.push_back({view.id, view.reason});
    } else {
      AddViewObservation(*o.corners, *o.camera_from_target, corners_in_target,
                         &view, summary);
    }
    views_.push_back(view);
  }
  return true;
}

void RefinementProblem::DropViewsBehindCamera(RefineSummary* summary) {
  // Views with a corner behind the camera at the start cannot be evaluated.
  for (View& view : views_) {
    if (!view.kept || view.pose_only) continue;
    const CameraModelType type = camera(view).model.model;
    for (const CornerTerm& c : view.corners) {
      if (!std::isfinite(CornerResidualPx(view, c))) {
        view.usable = view.kept = false;
        view.reason = IsWideAngle(type)
                          ? "corner " + std::to_string(c.id) +
                                " outside the valid region of the " +
                                CameraModelName(type) +
                                " camera at the starting estimate"
                          : "target behind the camera at the starting "
                            "estimate";
        summary->rejected_views.push_back({view.id, view.reason});
        break;
      }
    }
  }
}

bool RefinementProblem::Initialize(const RefineInput& initial,
                                   RefineSummary* summary,
                                   std::string* error) {
  joint_corrections_ = sigma_[kRobotJointGroup] > 0.0;
  pose_corrections_ = sigma_[kRobotRotationGroup] > 0.0;
  use_fk_ = options_.refine_robot || joint_corrections_;
  fixed_camera_ =
      !use_fk_ && !pose_corrections_ && !options_.refine_intrinsics;
  rig_ = IsRig(dataset_);
  if (!InitializeRobot(error) || !InitializeCameras(initial, error)) {
    return false;
  }
  std::vector<Eigen::Vector3d> corners_in_target;
  if (dataset_.target.has_value()) {
    corners_in_target = CornersInTarget(*dataset_.target);
  }
  for (const Sample& sample : dataset_.samples) {
    if (!AddSampleViews(sample, static_cast<int>(robot_poses_.size()),
                        corners_in_target, summary, error)) {
      return false;
    }
  }
  if (rig_ && views_.empty()) {
    *error = "no view of any camera has corners or a target pose";
    return false;
  }
  DropViewsBehindCamera(summary);
  return true;
}

ceres::CostFunction* RefinementProblem::MakeCornerCost(
    const View& view, const CornerTerm& c) const {
  const Setup setup = dataset_.setup;
  const double sigma = sigma_[kPixelGroup];
  const CameraBlocks& cam = camera(view);
  const RobotPose& pose = robot_poses_[view.robot];
  if (fixed_camera_) {
    // FixedCameraCornerCost with hand-derived Jacobians.
    return new AnalyticFixedCameraCornerCost(
        setup, pose.measured_base_from_flange, cam.intrinsics, cam.distortion,
        c.in_target, c.uv, sigma, cam.model.model);
  }
  if (!use_fk_) {
    // PoseCornerCost with hand-derived Jacobians.
    return new AnalyticPoseCornerCost(setup, c.in_target, c.uv, sigma,
                                      cam.model.model);
  }
  // JointsCornerCost / CorrectedJointsCornerCost with the pose's kinematics
  // computed once for all its corners.
  return new KinematicCornerCost(setup, pose.kinematics, joint_corrections_,
                                 c.in_target, c.uv, sigma, cam.model.model);
}

std::vector<double*> RefinementProblem::CornerBlocks(View* view) {
  double* robot = robot_side(view->camera);
  double* world = world_side(view->camera);
  if (fixed_camera_) return {robot, world};
  CameraBlocks& cam = cameras_[view->camera];
  RobotPose& pose = robot_poses_[view->robot];
  if (!use_fk_) {
    return {robot, world, pose.base_from_flange, cam.intrinsics,
            cam.distortion};
  }
  if (joint_corrections_) {
    return {robot,      world, cam.intrinsics, cam.distortion, dh_.data(),
            pose.joint_correction.data()};
  }
  return {robot, world, cam.intrinsics, cam.distortion, dh_.data()};
}

void RefinementProblem::AddRobotPoseBlocks(View* view,
                                           ceres::Problem* problem) {
  // The joint correction's prior, or the pose block (a measured pose the
  // fixed-camera corner costs hold inside needs none).
  const bool needed = joint_corrections_ ||
                      (!use_fk_ && (view->pose_only || !fixed_camera_));
  if (robot_built_[view->robot] || !needed) return;
  robot_built_[view->robot] = true;
  RobotPose& pose = robot_poses_[view->robot];
  const int index = static_cast<int>(view - views_.data());
  if (joint_corrections_) {
    // A zero-mean prior of the joint group's sigma.
    block_tags_.push_back(
        {problem->AddResidualBlock(
             new JointCorrectionPriorN(std::vector<double>(
                 pose.joints.size(), sigma_[kRobotJointGroup])),
             nullptr, pose.joint_correction.data()),
         kJointPriorBlock, index, view->robot});
    return;
  }
  problem->AddParameterBlock(pose.base_from_flange, kPoseParameterSize,
                             new RigidRightManifold);
  if (pose_corrections_) {
    block_tags_.push_back(
        {problem->AddResidualBlock(
             PoseCorrectionPrior::Create(pose.measured_base_from_flange,
                                         sigma_[kRobotRotationGroup],
                                         sigma_[kRobotTranslationGroup]),
             nullptr, pose.base_from_flange),
         kPosePriorBlock, index, view->robot});
  } else {
    problem->SetParameterBlockConstant(pose.base_from_flange);
  }
}

void RefinementProblem::AddPoseObservation(View* view, bool robust_poses,
                                           ceres::LossFunction* pose_loss,
                                           ceres::Problem* problem) {
  // Whitened by the group's sigma, or by the loss scales (deg, mm) in the
  // robust solve; tagged like every observation so that the variance
  // components and the score test see them.
  const double rotation = robust_poses
                              ? options_.pose_loss_scale_deg * M_PI / 180.0
                              : sigma_[kPoseRotationGroup];
  const double translation = robust_poses ? options_.pose_loss_scale_mm * 1e-3
                                          : sigma_[kPoseTranslationGroup];
  RobotPose& pose = robot_poses_[view->robot];
  double* robot = robot_side(view->camera);
  double* world = world_side(view->camera);
  ceres::ResidualBlockId id;
  if (use_fk_) {
    // The measured target pose through the kinematics (positioners).
    std::vector<double*> blocks = {robot, world, dh_.data()};
    if (joint_corrections_) blocks.push_back(pose.joint_correction.data());
    id = problem->AddResidualBlock(
        new KinematicPoseCost(dataset_.setup, pose.kinematics,
                              joint_corrections_, view->camera_from_target,
                              rotation, translation),
        pose_loss, blocks);
  } else {
    id = problem->AddResidualBlock(
        PoseObservationCost::Create(dataset_.setup, view->camera_from_target,
                                    rotation, translation),
        pose_loss, robot, world, pose.base_from_flange);
  }
  block_tags_.push_back({id, kPoseObservationBlock,
                         static_cast<int>(view - views_.data()),
                         view->robot});
}

void RefinementProblem::Build(bool robust, ceres::Problem* problem) {
  const std::array<bool, kPoseTangentSize> none = {};
  auto add_pose = [&](double* block) {
    const std::array<bool, kPoseTangentSize>* held = HeldOf(block);
    problem->AddParameterBlock(block, kPoseParameterSize,
                               MakePoseManifold(release_held_ ? none : *held));
  };
  if (rig_) {
    for (CameraBlocks& camera : cameras_) add_pose(camera.unknown);
    add_pose(shared_);
  } else {
    add_pose(robot_side(0));
    add_pose(world_side(0));
  }
  std::vector<bool> camera_corners(cameras_.size(), false);
  for (const View& v : views_) {
    if (v.kept && !v.pose_only) camera_corners[v.camera] = true;
  }
  for (size_t c = 0; c < cameras_.size(); ++c) {
    if (camera_corners[c] && !fixed_camera_) {
      AddEuclidean(problem, cameras_[c].intrinsics,
                   cameras_[c].intrinsics_free);
      AddEuclidean(problem, cameras_[c].distortion,
                   cameras_[c].distortion_free);
    }
  }
  if (use_fk_) AddEuclidean(problem, dh_.data(), dh_free_);
  block_tags_.clear();
  robot_built_.assign(robot_poses_.size(), false);
  // One loss shared by every corner (the problem owns it once).
  ceres::LossFunction* loss =
      robust ? MakeLoss(options_.loss,
                        options_.loss_scale_px / sigma_[kPixelGroup])
             : nullptr;
  bool loss_used = false;
  // Pose observations in the robust solve: whitened by the loss scales (deg,
  // mm), so the loss acts at 1 on their combined norm.
  const bool robust_poses = robust && options_.loss != LossType::kNone;
  ceres::LossFunction* pose_loss =
      robust_poses ? MakeLoss(options_.loss, 1.0) : nullptr;
  bool pose_loss_used = false;
  for (size_t v = 0; v < views_.size(); ++v) {
    View& view = views_[v];
    const int index = static_cast<int>(v);
    if (!view.kept) continue;
    AddRobotPoseBlocks(&view, problem);
    if (view.pose_only) {
      AddPoseObservation(&view, robust_poses, pose_loss, problem);
      pose_loss_used |= pose_loss != nullptr;
      continue;
    }
    const std::vector<double*> blocks = CornerBlocks(&view);
    const CameraBlocks& cam = camera(view);
    if (loss == nullptr) {
      // Without a loss, the view's corners are one residual block: with
      // the camera fixed, one cost for the view (its chain computed once
      // per evaluation), otherwise the corners' costs stacked.
      std::vector<Eigen::Vector3d> in_target;
      std::vector<Eigen::Vector2d> uv;
      std::vector<std::unique_ptr<ceres::CostFunction>> parts;
      for (const CornerTerm& c : view.corners) {
        if (!c.kept) continue;
        in_target.push_back(c.in_target);
        uv.push_back(c.uv);
        if (!fixed_camera_) parts.emplace_back(MakeCornerCost(view, c));
      }
      if (in_target.empty()) continue;
      ceres::CostFunction* cost =
          fixed_camera_
              ? static_cast<ceres::CostFunction*>(
                    new ViewFixedCameraCornersCost(
                        dataset_.setup,
                        robot_poses_[view.robot].measured_base_from_flange,
                        cam.intrinsics, cam.distortion, in_target, uv,
                        sigma_[kPixelGroup], cam.model.model))
              : new StackedCost(std::move(parts));
      block_tags_.push_back(
          {problem->AddResidualBlock(cost, nullptr, blocks), kCornerBlock,
           index, view.robot});
      continue;
    }
    for (const CornerTerm& c : view.corners) {
      if (!c.kept) continue;
      block_tags_.push_back(
          {problem->AddResidualBlock(MakeCornerCost(view, c), loss, blocks),
           kCornerBlock, index, view.robot});
      loss_used = true;
    }
  }
  if (loss != nullptr && !loss_used) delete loss;
  if (pose_loss != nullptr && !pose_loss_used) delete pose_loss;
  // The stored estimate as a prior (not tagged: it belongs to no variance
  // component; EstimateCornerSigma takes its share out of the redundancy).
  if (options_.prior.has_value()) {
    problem->AddResidualBlock(UnknownsPriorCost::Create(*options_.prior),
                              nullptr, robot_side(0), world_side(0));
  }
}

}  // namespace internal
}  // namespace handeye
