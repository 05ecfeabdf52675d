#include "refine/internal/refinement_problem.h"

#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "core/rotation.h"
#include "core/target.h"
#include "refine/analytic_corner_cost.h"
#include "refine/cost_functions.h"
#include "refine/pose_subset_manifold.h"
#include "refine/stacked_cost.h"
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
  const double* blocks[3] = {robot_side_, world_side_, flange};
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

bool RefinementProblem::Initialize(const RefineInput& initial,
                                   RefineSummary* summary,
                                   std::string* error) {
  joint_corrections_ = sigma_[kRobotJointGroup] > 0.0;
  pose_corrections_ = sigma_[kRobotRotationGroup] > 0.0;
  use_fk_ = options_.refine_robot || joint_corrections_;
  fixed_camera_ =
      !use_fk_ && !pose_corrections_ && !options_.refine_intrinsics;
  const char* const why = options_.refine_robot ? "refine_robot"
                                                : "joint corrections";
  if (use_fk_) {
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
    if (options_.refine_robot) {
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
        dh_free_[i] = options_.dh_mask.empty() ? kind_free
                                               : options_.dh_mask[i];
        if (!dh_free_[i]) {
          option_fixed_.push_back({KinematicParameterName(*robot_, i),
                                   "held fixed by the options"});
        }
      }
    }
  }

  std::vector<Eigen::Vector3d> corners_in_target;
  bool any_corners = false;
  for (const Sample& s : dataset_.samples) any_corners |= !s.corners.empty();
  if (any_corners) {
    if (!dataset_.camera.has_value() || !dataset_.camera->HasIntrinsics()) {
      *error = "samples carry corners but the camera has no intrinsics "
               "(calibrate them first)";
      return false;
    }
    if (!dataset_.target.has_value()) {
      *error = "samples carry corners but the dataset has no target";
      return false;
    }
    corners_in_target = CornersInTarget(*dataset_.target);
    const CameraModel& camera = *dataset_.camera;
    intrinsics_[0] = camera.fx;
    intrinsics_[1] = camera.fy;
    intrinsics_[2] = camera.cx;
    intrinsics_[3] = camera.cy;
    const Eigen::Matrix<double, 8, 1> d = PaddedDistortion(camera);
    for (int i = 0; i < 8; ++i) distortion_[i] = d[i];
    camera_model_ = camera.model;
    if (options_.refine_intrinsics) {
      for (int i = 0; i < 4; ++i) {
        intrinsics_free_[i] = options_.intrinsics_mask[i];
        if (!intrinsics_free_[i]) {
          option_fixed_.push_back({std::string("camera.") +
                                       kIntrinsicsNames[i],
                                   "held fixed by the options"});
        }
      }
      const int n = camera.model == CameraModelType::kPinhole
                        ? 0
                        : static_cast<int>(camera.distortion.size());
      for (int i = 0; i < n && i < 8; ++i) {
        distortion_free_[i] = options_.distortion_mask[i];
      }
    }
  }

  for (const Sample& sample : dataset_.samples) {
    View view;
    view.id = sample.id;
    auto drop = [&](const std::string& reason) {
      view.usable = view.kept = false;
      view.reason = reason;
      summary->rejected_views.push_back({view.id, reason});
    };
    if (use_fk_) {
      if (!sample.joints.has_value()) {
        *error = std::string(why) + " needs joint readings: sample '" +
                 sample.id + "' gives " +
                 (sample.base_from_flange.has_value()
                      ? "base_from_flange only"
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
      if (sample.corners.empty() && !sample.camera_from_target.has_value()) {
        *error = std::string(why) +
                 " needs corner observations or camera_from_target: sample '" +
                 sample.id + "' has neither";
        return false;
      }
      view.joints = *sample.joints;
      view.joint_correction.assign(joints, 0.0);
      view.kinematics =
          std::make_shared<ViewKinematics>(robot_, view.joints);
    }
    if (!SampleBaseFromFlange(dataset_, sample,
                              &view.measured_base_from_flange)) {
      drop("no robot pose (neither base_from_flange nor joints with a robot)");
      views_.push_back(view);
      continue;
    }
    Rigid3ToParameters(view.measured_base_from_flange, view.base_from_flange);
    if (!sample.corners.empty()) {
      for (const CornerObservation& c : sample.corners) {
        if (c.id < 0 || c.id >= static_cast<int>(corners_in_target.size())) {
          summary->rejected_corners.push_back(
              {sample.id, c.id, 0.0, "corner id not on the target"});
          continue;
        }
        CornerTerm term;
        term.id = c.id;
        term.in_target = corners_in_target[c.id];
        term.uv = c.uv;
        view.corners.push_back(term);
      }
      if (static_cast<int>(view.corners.size()) <
          options_.min_corners_per_view) {
        drop("too few corners (" + std::to_string(view.corners.size()) + ")");
      }
    } else if (sample.camera_from_target.has_value()) {
      view.pose_only = true;
      view.camera_from_target = *sample.camera_from_target;
    } else {
      drop("no corners and no camera_from_target");
    }
    views_.push_back(view);
  }

  Rigid3ToParameters(initial.robot_side, robot_side_);
  Rigid3ToParameters(initial.world_side, world_side_);
  // Views with a corner behind the camera at the start cannot be evaluated.
  for (View& view : views_) {
    if (!view.kept || view.pose_only) continue;
    for (const CornerTerm& c : view.corners) {
      if (!std::isfinite(CornerResidualPx(view, c))) {
        view.usable = view.kept = false;
        view.reason =
            IsWideAngle(camera_model_)
                ? "corner " + std::to_string(c.id) +
                      " outside the valid region of the " +
                      CameraModelName(camera_model_) +
                      " camera at the starting estimate"
                : "target behind the camera at the starting estimate";
        summary->rejected_views.push_back({view.id, view.reason});
        break;
      }
    }
  }
  return true;
}

ceres::CostFunction* RefinementProblem::MakeCornerCost(
    const View& view, const CornerTerm& c) const {
  const Setup setup = dataset_.setup;
  const double sigma = sigma_[kPixelGroup];
  if (fixed_camera_) {
    // FixedCameraCornerCost with hand-derived Jacobians.
    return new AnalyticFixedCameraCornerCost(
        setup, view.measured_base_from_flange, intrinsics_, distortion_,
        c.in_target, c.uv, sigma, camera_model_);
  }
  if (!use_fk_) {
    // PoseCornerCost with hand-derived Jacobians.
    return new AnalyticPoseCornerCost(setup, c.in_target, c.uv, sigma,
                                      camera_model_);
  }
  // JointsCornerCost / CorrectedJointsCornerCost with the view's kinematics
  // computed once for all its corners.
  return new KinematicCornerCost(
      setup, view.kinematics, joint_corrections_, c.in_target, c.uv, sigma,
      camera_model_);
}

std::vector<double*> RefinementProblem::CornerBlocks(View* view) {
  if (fixed_camera_) return {robot_side_, world_side_};
  if (!use_fk_) {
    return {robot_side_, world_side_, view->base_from_flange, intrinsics_,
            distortion_};
  }
  if (joint_corrections_) {
    return {robot_side_, world_side_, intrinsics_, distortion_, dh_.data(),
            view->joint_correction.data()};
  }
  return {robot_side_, world_side_, intrinsics_, distortion_, dh_.data()};
}

void RefinementProblem::Build(bool robust, ceres::Problem* problem) {
  const std::array<bool, kPoseTangentSize> none = {};
  problem->AddParameterBlock(
      robot_side_, kPoseParameterSize,
      MakePoseManifold(release_held_ ? none : robot_side_held_));
  problem->AddParameterBlock(
      world_side_, kPoseParameterSize,
      MakePoseManifold(release_held_ ? none : world_side_held_));
  bool any_corners = false;
  for (const View& v : views_) any_corners |= v.kept && !v.pose_only;
  if (any_corners && !fixed_camera_) {
    AddEuclidean(problem, intrinsics_, intrinsics_free_);
    AddEuclidean(problem, distortion_, distortion_free_);
  }
  if (use_fk_) AddEuclidean(problem, dh_.data(), dh_free_);
  block_tags_.clear();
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
  // A view's joint corrections: a zero-mean prior of the joint group's sigma.
  auto add_joint_prior = [&](View* view, int index) {
    block_tags_.push_back(
        {problem->AddResidualBlock(
             new JointCorrectionPriorN(std::vector<double>(
                 view->joints.size(), sigma_[kRobotJointGroup])),
             nullptr, view->joint_correction.data()),
         kJointPriorBlock, index});
  };
  for (size_t v = 0; v < views_.size(); ++v) {
    View& view = views_[v];
    const int index = static_cast<int>(v);
    if (!view.kept) continue;
    if (!use_fk_ && (view.pose_only || !fixed_camera_)) {
      problem->AddParameterBlock(view.base_from_flange, kPoseParameterSize,
                                 new RigidRightManifold);
      if (pose_corrections_) {
        block_tags_.push_back(
            {problem->AddResidualBlock(
                 PoseCorrectionPrior::Create(
                     view.measured_base_from_flange,
                     sigma_[kRobotRotationGroup],
                     sigma_[kRobotTranslationGroup]),
                 nullptr, view.base_from_flange),
             kPosePriorBlock, index});
      } else {
        problem->SetParameterBlockConstant(view.base_from_flange);
      }
    }
    if (view.pose_only) {
      // Whitened by the group's sigma, or by the loss scales (deg, mm) in
      // the robust solve; tagged like every observation so that the
      // variance components and the score test see them.
      const double rotation =
          robust_poses ? options_.pose_loss_scale_deg * M_PI / 180.0
                       : sigma_[kPoseRotationGroup];
      const double translation = robust_poses
                                     ? options_.pose_loss_scale_mm * 1e-3
                                     : sigma_[kPoseTranslationGroup];
      ceres::ResidualBlockId id;
      if (use_fk_) {
        // The measured target pose through the kinematics (positioners).
        std::vector<double*> blocks = {robot_side_, world_side_, dh_.data()};
        if (joint_corrections_) {
          add_joint_prior(&view, index);
          blocks.push_back(view.joint_correction.data());
        }
        id = problem->AddResidualBlock(
            new KinematicPoseCost(dataset_.setup, view.kinematics,
                                  joint_corrections_, view.camera_from_target,
                                  rotation, translation),
            pose_loss, blocks);
      } else {
        id = problem->AddResidualBlock(
            PoseObservationCost::Create(dataset_.setup,
                                        view.camera_from_target, rotation,
                                        translation),
            pose_loss, robot_side_, world_side_, view.base_from_flange);
      }
      block_tags_.push_back({id, kPoseObservationBlock, index});
      pose_loss_used |= pose_loss != nullptr;
      continue;
    }
    if (joint_corrections_) add_joint_prior(&view, index);
    const std::vector<double*> blocks = CornerBlocks(&view);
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
                        dataset_.setup, view.measured_base_from_flange,
                        intrinsics_, distortion_, in_target, uv,
                        sigma_[kPixelGroup], camera_model_))
              : new StackedCost(std::move(parts));
      block_tags_.push_back(
          {problem->AddResidualBlock(cost, nullptr, blocks), kCornerBlock,
           index});
      continue;
    }
    for (const CornerTerm& c : view.corners) {
      if (!c.kept) continue;
      block_tags_.push_back(
          {problem->AddResidualBlock(MakeCornerCost(view, c), loss, blocks),
           kCornerBlock, index});
      loss_used = true;
    }
  }
  if (loss != nullptr && !loss_used) delete loss;
  if (pose_loss != nullptr && !pose_loss_used) delete pose_loss;
  // The stored estimate as a prior (not tagged: it belongs to no variance
  // component; EstimateCornerSigma takes its share out of the redundancy).
  if (options_.prior.has_value()) {
    problem->AddResidualBlock(UnknownsPriorCost::Create(*options_.prior),
                              nullptr, robot_side_, world_side_);
  }
}

}  // namespace internal
}  // namespace handeye
