// The read-out half of RefinementProblem: labels for the analyses, the
// per-sample residuals, the result and the target-origin propagation.
#include <algorithm>
#include <cmath>
#include <limits>

#include <glog/logging.h>

#include "core/rig.h"
#include "core/rotation.h"
#include "refine/internal/analytic_corner_cost.h"
#include "refine/internal/cost_functions.h"
#include "refine/covariance.h"
#include "refine/internal/refinement_problem.h"

namespace handeye {
namespace internal {

namespace {

constexpr double kMToMm = 1e3;
const char* const kIntrinsicsNames[4] = {"fx", "fy", "cx", "cy"};

}  // namespace

LabeledBlock PoseLabels(const std::string& name, double* values,
                        const std::array<bool, kPoseTangentSize>& held) {
  LabeledBlock block;
  block.values_ptr = values;
  block.kind = LabeledBlock::Kind::kPose;
  block.block_name = name;
  const Rigid3d pose = ParametersToRigid3(values);
  const Eigen::Vector3d rotvec = LogSO3(pose.RotationMatrix());
  const char* const tangent[6] = {"rx", "ry", "rz", "tx", "ty", "tz"};
  for (int i = 0; i < 6; ++i) {
    block.names.push_back(name + "." + tangent[i]);
    block.units.push_back(i < 3 ? "deg" : "mm");
    block.to_human.push_back(i < 3 ? kRadToDeg : kMToMm);
    block.values.push_back(i < 3 ? rotvec[i] : pose.translation[i - 3]);
    block.free.push_back(!held[i]);
  }
  return block;
}

std::array<bool, kPoseTangentSize>* RefinementProblem::HeldOf(
    const double* pose_block) {
  if (pose_block == shared_) return &shared_held_;
  for (CameraBlocks& camera : cameras_) {
    if (pose_block == camera.unknown) return &camera.held;
  }
  return nullptr;
}

std::vector<LabeledBlock> RefinementProblem::Labels() {
  std::vector<LabeledBlock> blocks;
  const std::array<bool, kPoseTangentSize> none = {};
  auto pose = [&](const std::string& name, double* values) {
    blocks.push_back(
        PoseLabels(name, values, release_held_ ? none : *HeldOf(values)));
  };
  if (rig_) {
    for (CameraBlocks& camera : cameras_) {
      pose(RigCameraUnknownName(dataset_.setup, camera.id), camera.unknown);
    }
    pose(RigSharedUnknownName(dataset_.setup), shared_);
  } else {
    pose(RobotSideName(dataset_.setup), robot_side(0));
    pose(WorldSideName(dataset_.setup), world_side(0));
  }
  if (use_fk_) {
    LabeledBlock robot;
    robot.values_ptr = dh_.data();
    robot.block_name = "robot";
    const int per_joint = KinematicParametersPerJoint(*robot_);
    for (size_t i = 0; i < dh_.size(); ++i) {
      const int index = static_cast<int>(i);
      const int joint = index / per_joint;
      const int kind = index % per_joint;
      const DhJoint& nominal = robot_->joints[joint];
      // The value: the nominal parameter plus its offset (DH); for a URDF
      // chain the zero offset and the origin's translation, its rotation
      // offsets alone (they rotate about the origin's own axes).
      double base = 0.0;
      if (robot_->IsUrdf()) {
        if (kind == 0) base = nominal.theta;
        if (kind >= 1 && kind <= 3) {
          base = robot_->urdf[joint].origin.translation[kind - 1];
        }
      } else {
        const double dh[4] = {nominal.a, nominal.alpha, nominal.d,
                              nominal.theta};
        base = dh[kind];
      }
      const bool angle = KinematicParameterIsAngle(*robot_, index);
      robot.names.push_back(KinematicParameterName(*robot_, index));
      robot.units.push_back(angle ? "deg" : "mm");
      robot.to_human.push_back(angle ? kRadToDeg : kMToMm);
      robot.values.push_back(base + dh_[i]);
      robot.free.push_back(dh_free_[i]);
    }
    blocks.push_back(robot);
  }
  // A rig lists its cameras' models only when they are refined.
  if (rig_ && fixed_camera_) return blocks;
  for (CameraBlocks& camera : cameras_) {
    LabeledBlock intrinsics, distortion;
    intrinsics.values_ptr = camera.intrinsics;
    distortion.values_ptr = camera.distortion;
    intrinsics.block_name = distortion.block_name = camera.id;
    for (int i = 0; i < 4; ++i) {
      intrinsics.names.push_back(camera.id + "." + kIntrinsicsNames[i]);
      intrinsics.units.push_back("px");
      intrinsics.to_human.push_back(1.0);
      intrinsics.values.push_back(camera.intrinsics[i]);
      intrinsics.free.push_back(camera.intrinsics_free[i]);
    }
    // The model's coefficient names; the block's unused tail entries (never
    // free) are named by their index.
    std::vector<std::string> names = DistortionNames(camera.model.model, 8);
    for (int i = static_cast<int>(names.size()); i < 8; ++i) {
      names.push_back("d" + std::to_string(i));
    }
    for (int i = 0; i < 8; ++i) {
      distortion.names.push_back(camera.id + "." + names[i]);
      distortion.units.push_back("");
      distortion.to_human.push_back(1.0);
      distortion.values.push_back(camera.distortion[i]);
      distortion.free.push_back(camera.distortion_free[i]);
    }
    blocks.push_back(intrinsics);
    blocks.push_back(distortion);
  }
  return blocks;
}

void RefinementProblem::FixCoordinate(const LabeledBlock& block,
                                      int coordinate) {
  if (std::array<bool, kPoseTangentSize>* held = HeldOf(block.values_ptr)) {
    CHECK(coordinate >= 0 && coordinate < kPoseTangentSize);
    (*held)[coordinate] = true;
    return;
  }
  std::vector<bool>* mask = nullptr;
  for (CameraBlocks& camera : cameras_) {
    if (block.values_ptr == camera.intrinsics) mask = &camera.intrinsics_free;
    if (block.values_ptr == camera.distortion) mask = &camera.distortion_free;
  }
  if (block.values_ptr == dh_.data()) mask = &dh_free_;
  CHECK(mask != nullptr) << "only Euclidean blocks can be fixed";
  (*mask)[coordinate] = false;
}

bool RefinementProblem::HoldValues(const std::vector<HeldValue>& values,
                                   std::string* error) {
  for (const HeldValue& held : values) {
    const std::vector<LabeledBlock> blocks = Labels();
    int b = 0, c = 0;
    if (!FindLabel(blocks, held.name, &b, &c)) {
      *error = "--fix: unknown parameter '" + held.name +
               "'; valid names: " + AllLabelNames(blocks);
      return false;
    }
    const LabeledBlock& block = blocks[b];
    const double value = held.human_value / block.to_human[c];
    if (!std::isfinite(value)) {
      *error = "--fix: " + held.name + ": the value must be finite";
      return false;
    }
    if (block.kind == LabeledBlock::Kind::kPose) {
      if (c < 3) {
        *error = "--fix: " + held.name +
                 ": a rotation component cannot be held; hold a translation "
                 "(tx, ty, tz), a camera or a robot parameter";
        return false;
      }
      block.values_ptr[4 + (c - 3)] = value;
    } else {
      // A robot parameter's label value is nominal + offset.
      const double nominal = block.values[c] - block.values_ptr[c];
      block.values_ptr[c] =
          block.values_ptr == dh_.data() ? value - nominal : value;
    }
    FixCoordinate(block, c);
    held_by_user_.push_back(held.name);
    user_held_records_.push_back({held.name, value, held.human_value,
                                  block.units[c], kFixSourceUser});
  }
  return true;
}

void RefinementProblem::BuildWithUserHeldFree(
    const std::vector<std::string>& names, ceres::Problem* problem) {
  const std::vector<CameraBlocks> cameras = cameras_;
  const auto shared_held = shared_held_;
  const auto dh = dh_free_;
  const std::vector<LabeledBlock> blocks = Labels();
  for (const std::string& name : names) {
    int b = 0, c = 0;
    if (!FindLabel(blocks, name, &b, &c)) continue;
    const double* values = blocks[b].values_ptr;
    if (std::array<bool, kPoseTangentSize>* held = HeldOf(values)) {
      (*held)[c] = false;
    }
    for (CameraBlocks& camera : cameras_) {
      if (values == camera.intrinsics) camera.intrinsics_free[c] = true;
      if (values == camera.distortion) camera.distortion_free[c] = true;
    }
    if (values == dh_.data()) dh_free_[c] = true;
  }
  Build(/*robust=*/false, problem);
  for (size_t c = 0; c < cameras_.size(); ++c) {
    cameras_[c].held = cameras[c].held;
    cameras_[c].intrinsics_free = cameras[c].intrinsics_free;
    cameras_[c].distortion_free = cameras[c].distortion_free;
  }
  shared_held_ = shared_held;
  dh_free_ = dh;
}

bool RefinementProblem::HeldByUser(const std::string& name) const {
  return std::find(held_by_user_.begin(), held_by_user_.end(), name) !=
         held_by_user_.end();
}

std::vector<double*> RefinementProblem::NuisanceBlocks() {
  std::vector<double*> blocks;
  std::vector<bool> added(robot_poses_.size(), false);
  for (View& view : views_) {
    if (!view.kept || added[view.robot]) continue;
    RobotPose& pose = robot_poses_[view.robot];
    if (joint_corrections_) {
      blocks.push_back(pose.joint_correction.data());
    } else if (!use_fk_ && (view.pose_only || !fixed_camera_)) {
      blocks.push_back(pose.base_from_flange);
    } else {
      continue;
    }
    added[view.robot] = true;
  }
  return blocks;
}

const double* RefinementProblem::NuisanceBlock(const View& view) const {
  const RobotPose& pose = robot_poses_[view.robot];
  if (joint_corrections_) return pose.joint_correction.data();
  return use_fk_ ? nullptr : pose.base_from_flange;
}

int RefinementProblem::NumKeptViews() const {
  int n = 0;
  for (const View& v : views_) n += v.kept ? 1 : 0;
  return n;
}

std::vector<SampleResidual> RefinementProblem::SampleResiduals() const {
  std::vector<SampleResidual> out;
  for (const View& view : views_) {
    SampleResidual s;
    s.sample_id = robot_poses_[view.robot].id;
    if (rig_) s.camera = cameras_[view.camera].id;
    s.used = view.kept;
    s.reason = view.reason;
    if (view.usable && !view.pose_only) {
      double sum = 0.0;
      int n = 0;
      for (const CornerTerm& c : view.corners) {
        if (view.kept && !c.kept) continue;
        const double r = CornerResidualPx(view, c);
        sum += r * r;
        ++n;
      }
      s.rms_px = n > 0 ? std::sqrt(sum / n) : 0.0;
      s.corners = view.kept ? n : 0;
    }
    if (view.usable && view.pose_only) {
      s.pose = true;
      double rotation = 0.0, translation = 0.0;
      PoseResidual(view, &rotation, &translation);
      s.rot_deg = rotation * kRadToDeg;
      s.trans_mm = translation * kMToMm;
    }
    out.push_back(s);
  }
  return out;
}

Rigid3d RefinementProblem::CurrentBaseFromFlange(const View& view) const {
  const RobotPose& pose = robot_poses_[view.robot];
  if (!use_fk_) return ParametersToRigid3(pose.base_from_flange);
  std::vector<double> q(pose.joints.size());
  for (size_t i = 0; i < q.size(); ++i) {
    q[i] = pose.joints[i] + pose.joint_correction[i];
  }
  return Rigid3d::FromMatrix(
      ForwardKinematicsMatrix<double>(*robot_, q.data(), dh_.data()));
}

void RefinementProblem::FillResult(RefineResult* result) const {
  result->robot_side = ParametersToRigid3(robot_side(0));
  result->world_side = ParametersToRigid3(world_side(0));
  if (options_.refine_robot) {
    result->robot = ApplyKinematicOffsets(*robot_, dh_);
    result->dh_offsets = dh_;
  }
  auto model_of = [](const CameraBlocks& blocks) {
    CameraModel camera = blocks.model;
    camera.fx = blocks.intrinsics[0];
    camera.fy = blocks.intrinsics[1];
    camera.cx = blocks.intrinsics[2];
    camera.cy = blocks.intrinsics[3];
    for (size_t i = 0; i < camera.distortion.size() && i < 8; ++i) {
      camera.distortion[i] = blocks.distortion[i];
    }
    return camera;
  };
  if (rig_) {
    result->cameras.clear();
    result->camera_models.clear();
    for (const CameraBlocks& camera : cameras_) {
      result->cameras.push_back(ParametersToRigid3(camera.unknown));
      result->camera_models.push_back(model_of(camera));
    }
  } else if (options_.refine_intrinsics && dataset_.camera.has_value()) {
    result->camera = model_of(cameras_[0]);
  }
  for (const View& view : views_) {
    if (!view.kept) continue;
    const RobotPose& pose = robot_poses_[view.robot];
    if (joint_corrections_) {
      result->joint_corrections[pose.id] = pose.joint_correction;
    }
    if (pose_corrections_) {
      result->corrected_base_from_flange[pose.id] =
          ParametersToRigid3(pose.base_from_flange);
    }
  }
}

RefineInput RefinementProblem::InputOf(const RefineResult& result) {
  RefineInput input;
  input.robot_side = result.robot_side;
  input.world_side = result.world_side;
  input.cameras = result.cameras;
  return input;
}

bool RefinementProblem::AdoptState(const RefinementProblem& solved) {
  if (solved.views_.size() != views_.size()) return false;
  for (size_t v = 0; v < views_.size(); ++v) {
    const View& from = solved.views_[v];
    View& to = views_[v];
    if (from.id != to.id || (from.kept && !to.usable) ||
        from.corners.size() != to.corners.size()) {
      return false;
    }
    to.kept = from.kept;
    to.reason = from.reason;
    for (size_t c = 0; c < to.corners.size(); ++c) {
      to.corners[c].kept = from.corners[c].kept;
    }
  }
  if (solved.cameras_.size() != cameras_.size()) return false;
  cameras_ = solved.cameras_;
  std::copy(solved.shared_, solved.shared_ + kPoseParameterSize, shared_);
  shared_held_ = solved.shared_held_;
  held_by_user_ = solved.held_by_user_;
  if (solved.dh_.size() == dh_.size()) {
    dh_ = solved.dh_;
    dh_free_ = solved.dh_free_;
  } else if (!solved.dh_.empty()) {
    return false;
  }
  for (Group g : {kPixelGroup, kPoseRotationGroup, kPoseTranslationGroup}) {
    sigma_[g] = solved.sigma_[g];
  }
  return true;
}

void RefinementProblem::PropagateTargetOrigin(
    CovarianceReport* report) const {
  // eye_in_hand: the origin is base_from_target's translation, whose
  // tangent is t <- t + dt, so its covariance is that block directly.
  // eye_to_hand: the origin is base_from_flange * t(flange_from_target) at
  // the first kept view; the rotation of flange_from_target does not move
  // it, and the robot's own error is left out.
  const bool in_hand = dataset_.setup == Setup::kEyeInHand;
  const std::string prefix = std::string(in_hand
                                             ? WorldSideName(dataset_.setup)
                                             : RobotSideName(dataset_.setup)) +
                             ".t";
  int first = -1;
  for (size_t i = 0; i < report->labels.size(); ++i) {
    if (report->labels[i] == prefix + "x") first = static_cast<int>(i);
  }
  if (first < 0) return;
  Eigen::Matrix3d covariance = report->covariance.block<3, 3>(first, first);
  if (!in_hand) {
    for (const View& view : views_) {
      if (!view.kept) continue;
      const Eigen::Matrix3d r = CurrentBaseFromFlange(view).RotationMatrix();
      covariance = r * covariance * r.transpose();
      break;
    }
  }
  report->target_origin_semi_axes_mm =
      ThreeSigmaSemiAxesMm(covariance, &report->target_origin_axes);
}

double RefinementProblem::CornerResidualPx(const View& view,
                                           const CornerTerm& c) const {
  // The corner costs' residual (MakeCornerCost), without making a cost:
  // base_from_flange as measured, as freed, or through the kinematics.
  Eigen::Matrix3d r_bf;
  Eigen::Vector3d t_bf;
  const CameraBlocks& cam = camera(view);
  const RobotPose& robot = robot_poses_[view.robot];
  if (fixed_camera_) {
    const FixedRobotAndCamera fixed(robot.measured_base_from_flange,
                                    cam.intrinsics, cam.distortion);
    r_bf = fixed.r_bf;
    t_bf = fixed.t_bf;
  } else if (!use_fk_) {
    // The freed pose, read as AnalyticPoseCornerCost reads it.
    const Rigid3d bf = RigidFromParameters(robot.base_from_flange);
    r_bf = bf.RotationMatrix();
    t_bf = bf.translation;
  } else {
    ViewKinematics::Pose pose;
    robot.kinematics->EvaluatePose(
        dh_.data(),
        joint_corrections_ ? robot.joint_correction.data() : nullptr,
        /*with_jacobian=*/false, &pose);
    const Eigen::Map<const Eigen::Matrix<double, 3, 4>> m(pose.data());
    r_bf = m.leftCols<3>();
    t_bf = m.col(3);
  }
  const ObservedCorner corner(dataset_.setup, c.in_target, c.uv,
                              sigma_[kPixelGroup], cam.model.model);
  const Eigen::Vector3d in_camera = CornerInCamera(
      dataset_.setup, robot_side(view.camera), world_side(view.camera), r_bf,
      t_bf, c.in_target, false, nullptr);
  double r[2];
  if (!ProjectCorner(cam.intrinsics, cam.distortion, in_camera, corner, r,
                     nullptr)) {
    return std::numeric_limits<double>::infinity();
  }
  return std::hypot(r[0], r[1]) * sigma_[kPixelGroup];
}

double RefinementProblem::CornerRms(std::vector<double>* residuals) const {
  double sum = 0.0;
  int n = 0;
  for (const View& view : views_) {
    if (!view.kept || view.pose_only) continue;
    for (const CornerTerm& c : view.corners) {
      if (!c.kept) continue;
      const double r = CornerResidualPx(view, c);
      if (residuals != nullptr) residuals->push_back(r);
      sum += r * r;
      ++n;
    }
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

}  // namespace internal
}  // namespace handeye
