// The rig refinement's problem (refine/internal/rig_problem.h).
#include "refine/internal/rig_problem.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/rig.h"
#include "core/rotation.h"
#include "core/statistics.h"
#include "refine/analytic_corner_cost.h"
#include "refine/cost_functions.h"
#include "refine/internal/outlier_thresholds.h"
#include "refine/internal/problem_size.h"
#include "refine/internal/refinement_problem.h"
#include "refine/pose_costs.h"

namespace handeye {
namespace internal {

bool RigProblem::Initialize(const RigRefineInput& initial,
                            std::string* error) {
  const size_t n = dataset_.cameras.size();
  if (n == 0 || initial.cameras.size() != n) {
    *error = "the rig refinement needs one starting transform per camera";
    return false;
  }
  cameras_.resize(n);
  for (size_t c = 0; c < n; ++c) {
    const CameraModel& model = dataset_.cameras[c].model;
    if (!model.HasIntrinsics()) {
      *error = "camera '" + dataset_.cameras[c].id + "' has no intrinsics";
      return false;
    }
    intrinsics_.push_back({model.fx, model.fy, model.cx, model.cy});
    const Eigen::Matrix<double, 8, 1> d = PaddedDistortion(model);
    std::array<double, 8> dist;
    for (int i = 0; i < 8; ++i) dist[i] = d[i];
    distortion_.push_back(dist);
    std::array<bool, 4> intrinsics_free = {false, false, false, false};
    std::array<bool, 8> distortion_free = {};
    if (options_.refine_intrinsics) {
      for (int i = 0; i < 4; ++i) {
        intrinsics_free[i] = options_.intrinsics_mask[i];
      }
      const int m = model.model == CameraModelType::kPinhole
                        ? 0
                        : static_cast<int>(model.distortion.size());
      for (int i = 0; i < m && i < 8; ++i) {
        distortion_free[i] = options_.distortion_mask[i];
      }
    }
    intrinsics_free_.push_back(intrinsics_free);
    distortion_free_.push_back(distortion_free);
    Rigid3ToParameters(initial.cameras[c], cameras_[c].data());
  }
  Rigid3ToParameters(initial.shared, shared_.data());
  std::vector<Eigen::Vector3d> in_target;
  if (dataset_.target.has_value()) {
    in_target = CornersInTarget(*dataset_.target);
  }
  sigma_[kPixelGroup] = options_.pixel_sigma;
  const bool joints = options_.robot_noise == RobotNoise::kJoints ||
                      options_.joint_correction_sigma_rad > 0.0;
  if (joints) {
    model_ = RobotNoise::kJoints;
    sigma_[kRobotJointGroup] = options_.joint_correction_sigma_rad > 0.0
                                   ? options_.joint_correction_sigma_rad
                                   : options_.robot_joint_sigma_start_rad;
  } else if (options_.robot_noise == RobotNoise::kPose ||
             options_.pose_correction_sigma_rad > 0.0 ||
             options_.pose_correction_sigma_m > 0.0) {
    model_ = RobotNoise::kPose;
    sigma_[kRobotRotationGroup] =
        options_.pose_correction_sigma_rad > 0.0
            ? options_.pose_correction_sigma_rad
            : options_.robot_rotation_sigma_start_rad;
    sigma_[kRobotTranslationGroup] =
        options_.pose_correction_sigma_m > 0.0
            ? options_.pose_correction_sigma_m
            : options_.robot_translation_sigma_start_m;
  }
  // The joints of every sample through the dataset's robot (joint
  // corrections, or the score test of the joint component).
  const int num_joints =
      dataset_.robot.has_value() ? dataset_.robot->NumJoints() : 0;
  bool with_joints = num_joints > 0;
  for (const Sample& sample : dataset_.samples) {
    const bool ok = sample.joints.has_value() &&
                    static_cast<int>(sample.joints->size()) == num_joints;
    if (!ok && joints) {
      *error = "sample \"" + sample.id + "\": joint-noise estimation needs " +
               (num_joints > 0 ? std::to_string(num_joints) +
                                     " joint readings (the robot's joints)"
                               : std::string("a robot model and joint "
                                             "readings"));
      return false;
    }
    with_joints &= ok;
  }
  if (with_joints) {
    auto robot = std::make_shared<const RobotModel>(*dataset_.robot);
    for (const Sample& sample : dataset_.samples) {
      kinematics_.push_back(
          std::make_shared<const ViewKinematics>(robot, *sample.joints));
      joint_corrections_.emplace_back(num_joints, 0.0);
    }
    kinematic_offsets_.assign(kinematics_.front()->dh_size(), 0.0);
  }
  sample_poses_.resize(dataset_.samples.size());
  for (size_t i = 0; i < dataset_.samples.size(); ++i) {
    const Sample& sample = dataset_.samples[i];
    Rigid3d base_from_flange;
    if (!SampleBaseFromFlange(dataset_, sample, &base_from_flange)) {
      *error = "sample \"" + sample.id + "\": no robot pose";
      return false;
    }
    Rigid3ToParameters(base_from_flange, sample_poses_[i].data());
    measured_poses_.push_back(base_from_flange);
    for (const CameraView& v : sample.views) {
      RigView view;
      view.sample_id = sample.id;
      view.sample = static_cast<int>(i);
      view.camera = RigCameraIndex(dataset_, v.camera);
      if (view.camera < 0) {
        *error = "sample \"" + sample.id + "\": unknown camera '" + v.camera +
                 "'";
        return false;
      }
      for (const CornerObservation& c : v.corners) {
        if (c.id < 0 || c.id >= static_cast<int>(in_target.size())) {
          *error = "sample \"" + sample.id + "\": corner id " +
                   std::to_string(c.id) + " is not on the target";
          return false;
        }
        view.corners.push_back({in_target[c.id], c.uv, c.id, true});
      }
      if (view.corners.empty()) {
        if (!v.camera_from_target.has_value()) continue;
        if (corrections()) {
          *error = "sample \"" + sample.id + "\", camera '" + v.camera +
                   "': robot corrections on a rig need corners in every "
                   "view (this one gives a target pose only)";
          return false;
        }
        view.pose_only = true;
        view.camera_from_target = *v.camera_from_target;
      }
      views_.push_back(view);
    }
  }
  if (views_.empty()) {
    *error = "no view of any camera has corners or a target pose";
    return false;
  }
  return true;
}

namespace {

// A Euclidean block with the coordinates `free` says refined (constant when
// none is).
template <size_t N>
void AddEuclideanBlock(ceres::Problem* problem, double* values,
                       const std::array<bool, N>& free) {
  problem->AddParameterBlock(values, static_cast<int>(N));
  std::vector<int> constant;
  for (size_t i = 0; i < N; ++i) {
    if (!free[i]) constant.push_back(static_cast<int>(i));
  }
  if (constant.size() == N) {
    problem->SetParameterBlockConstant(values);
  } else if (!constant.empty()) {
    problem->SetManifold(values,
                         new ceres::SubsetManifold(static_cast<int>(N),
                                                   constant));
  }
}

}  // namespace

void RigProblem::Build(bool robust, ceres::Problem* problem) {
  for (auto& block : cameras_) {
    problem->AddParameterBlock(block.data(), kPoseParameterSize,
                               new RigidRightManifold);
  }
  problem->AddParameterBlock(shared_.data(), kPoseParameterSize,
                             new RigidRightManifold);
  if (!fixed_cameras()) {
    for (size_t c = 0; c < cameras_.size(); ++c) {
      AddEuclideanBlock(problem, intrinsics_[c].data(), intrinsics_free_[c]);
      AddEuclideanBlock(problem, distortion_[c].data(), distortion_free_[c]);
    }
  }
  const double sigma = sigma_[kPixelGroup];
  tags_.clear();
  for (RigView& view : views_) {
    if (!view.kept) continue;
    double* robot = robot_block(view.camera);
    double* world = world_block(view.camera);
    double* pose = sample_poses_[view.sample].data();
    double* dq = model_ == RobotNoise::kJoints
                     ? joint_corrections_[view.sample].data()
                     : nullptr;
    if (dq != nullptr && !problem->HasParameterBlock(dq)) {
      const int n = static_cast<int>(joint_corrections_[view.sample].size());
      problem->AddParameterBlock(dq, n);
      tags_.push_back(
          {problem->AddResidualBlock(
               new JointCorrectionPriorN(
                   std::vector<double>(n, sigma_[kRobotJointGroup])),
               nullptr, dq),
           kJointPriorBlock});
      if (!problem->HasParameterBlock(kinematic_offsets_.data())) {
        problem->AddParameterBlock(
            kinematic_offsets_.data(),
            static_cast<int>(kinematic_offsets_.size()));
        problem->SetParameterBlockConstant(kinematic_offsets_.data());
      }
    }
    if (dq == nullptr && (view.pose_only || !fixed_cameras()) &&
        !problem->HasParameterBlock(pose)) {
      problem->AddParameterBlock(pose, kPoseParameterSize,
                                 new RigidRightManifold);
      if (model_ == RobotNoise::kPose) {
        tags_.push_back(
            {problem->AddResidualBlock(
                 PoseCorrectionPrior::Create(measured_poses_[view.sample],
                                             sigma_[kRobotRotationGroup],
                                             sigma_[kRobotTranslationGroup]),
                 nullptr, pose),
             kPosePriorBlock});
      } else {
        problem->SetParameterBlockConstant(pose);
      }
    }
    if (view.pose_only) {
      ceres::LossFunction* loss =
          robust ? MakeLoss(options_.loss, 1.0) : nullptr;
      problem->AddResidualBlock(
          PoseObservationCost::Create(dataset_.setup, view.camera_from_target,
                                      options_.pose_sigma_rotation_rad,
                                      options_.pose_sigma_translation_m),
          loss, robot, world, pose);
      continue;
    }
    const Rigid3d measured = SamplePose(view.sample);
    for (const RigCorner& c : view.corners) {
      if (!c.kept) continue;
      ceres::LossFunction* loss =
          robust ? MakeLoss(options_.loss, options_.loss_scale_px / sigma)
                 : nullptr;
      ceres::ResidualBlockId id;
      if (dq != nullptr) {
        id = problem->AddResidualBlock(
            new KinematicCornerCost(dataset_.setup, kinematics_[view.sample],
                                    /*with_correction=*/true, c.in_target,
                                    c.uv, sigma, CameraType(view.camera)),
            loss, robot, world, intrinsics_[view.camera].data(),
            distortion_[view.camera].data(), kinematic_offsets_.data(), dq);
      } else if (fixed_cameras()) {
        id = problem->AddResidualBlock(
            new AnalyticFixedCameraCornerCost(
                dataset_.setup, measured, intrinsics_[view.camera].data(),
                distortion_[view.camera].data(), c.in_target, c.uv, sigma,
                CameraType(view.camera)),
            loss, robot, world);
      } else {
        id = problem->AddResidualBlock(
            PoseCornerCost::Create(dataset_.setup, c.in_target, c.uv, sigma,
                                   CameraType(view.camera)),
            loss, robot, world, pose, intrinsics_[view.camera].data(),
            distortion_[view.camera].data());
      }
      tags_.push_back({id, kCornerBlock});
    }
  }
}

bool RigProblem::Solve(ceres::Problem* problem, RigRefineSummary* summary) {
  // With corrections every residual touches one sample's pose (or joint
  // correction): eliminated by the Schur complement sample by sample.
  const ceres::Solver::Options solver_options =
      SolverOptions(options_, problem,
                    corrections() ? SampleBlocks() : std::vector<double*>(),
                    ceres::DENSE_QR);
  ceres::Solver::Summary s;
  ceres::Solve(solver_options, problem, &s);
  summary->iterations += static_cast<int>(s.iterations.size());
  summary->termination = ceres::TerminationTypeToString(s.termination_type);
  return s.termination_type == ceres::CONVERGENCE ||
         s.termination_type == ceres::NO_CONVERGENCE;
}

void RigProblem::SetCorrections(RobotNoise model, double first,
                                double second) {
  model_ = model;
  if (model == RobotNoise::kJoints) {
    sigma_[kRobotJointGroup] = first;
  } else if (model == RobotNoise::kPose) {
    sigma_[kRobotRotationGroup] = first;
    sigma_[kRobotTranslationGroup] = second;
  }
  for (size_t i = 0; i < sample_poses_.size(); ++i) {
    Rigid3ToParameters(measured_poses_[i], sample_poses_[i].data());
  }
  for (std::vector<double>& dq : joint_corrections_) {
    std::fill(dq.begin(), dq.end(), 0.0);
  }
}

Rigid3d RigProblem::SamplePose(int sample) const {
  if (model_ != RobotNoise::kJoints) {
    return ParametersToRigid3(sample_poses_[sample].data());
  }
  ViewKinematics::Pose pose;
  kinematics_[sample]->EvaluatePose(kinematic_offsets_.data(),
                                    joint_corrections_[sample].data(),
                                    /*with_jacobian=*/false, &pose);
  const Eigen::Map<const Eigen::Matrix<double, 3, 4>> m(pose.data());
  return Rigid3d::FromRotationTranslation(m.block<3, 3>(0, 0), m.col(3));
}

double RigProblem::CornerResidualPx(const RigView& view,
                                    const RigCorner& c) const {
  const int k = view.camera;
  const double* robot = dataset_.setup == Setup::kEyeInHand
                            ? cameras_[k].data()
                            : shared_.data();
  const double* world = dataset_.setup == Setup::kEyeInHand
                            ? shared_.data()
                            : cameras_[k].data();
  AnalyticFixedCameraCornerCost cost(
      dataset_.setup, SamplePose(view.sample), intrinsics_[k].data(),
      distortion_[k].data(), c.in_target, c.uv, 1.0, CameraType(k));
  const double* parameters[2] = {robot, world};
  double r[2];
  if (!cost.Evaluate(parameters, r, nullptr)) return INFINITY;
  return std::hypot(r[0], r[1]);
}

void RigProblem::PoseResidual(const RigView& view, double* rot,
                              double* trans) const {
  const int k = view.camera;
  const bool eih = dataset_.setup == Setup::kEyeInHand;
  const Rigid3d robot =
      ParametersToRigid3(eih ? cameras_[k].data() : shared_.data());
  const Rigid3d world =
      ParametersToRigid3(eih ? shared_.data() : cameras_[k].data());
  const Rigid3d bf = SamplePose(view.sample);
  const Rigid3d predicted = eih ? robot.Inverse() * bf.Inverse() * world
                                : world.Inverse() * bf * robot;
  const Eigen::Matrix<double, 6, 1> e =
      PoseTangentError(predicted, view.camera_from_target);
  *rot = e.head<3>().norm();
  *trans = e.tail<3>().norm();
}

std::vector<double> RigProblem::KeptCornerNorms() const {
  std::vector<double> norms;
  for (const RigView& view : views_) {
    if (!view.kept) continue;
    for (const RigCorner& c : view.corners) {
      if (c.kept) norms.push_back(CornerResidualPx(view, c));
    }
  }
  return norms;
}

}  // namespace internal
}  // namespace handeye
