#include "refine/rig_refinement.h"

#include <chrono>
#include <cmath>
#include <memory>

#include <ceres/ceres.h>

#include "core/rig.h"
#include "core/rotation.h"
#include "core/statistics.h"
#include "refine/analytic_corner_cost.h"
#include "refine/cost_functions.h"
#include "refine/internal/outlier_thresholds.h"
#include "refine/internal/refinement_problem.h"
#include "refine/internal/rig_derived.h"
#include "refine/pose_manifold.h"

namespace handeye {
namespace {

struct RigCorner {
  Eigen::Vector3d in_target;
  Eigen::Vector2d uv;
  int id = 0;
  bool kept = true;
};

struct RigView {
  std::string sample_id;
  int camera = 0;
  bool pose_only = false;
  Rigid3d camera_from_target;
  double base_from_flange[kPoseParameterSize];
  Rigid3d measured_base_from_flange;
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
  std::vector<LabeledBlock> Labels();
  void Fill(RigRefineResult* result, RigRefineSummary* summary) const;

  double* robot_block(int camera) {
    return dataset_.setup == Setup::kEyeInHand ? cameras_[camera].data()
                                               : shared_.data();
  }
  double* world_block(int camera) {
    return dataset_.setup == Setup::kEyeInHand ? shared_.data()
                                               : cameras_[camera].data();
  }

 private:
  const Dataset& dataset_;
  const RefineOptions& options_;
  std::vector<std::array<double, 4>> intrinsics_;
  std::vector<std::array<double, 8>> distortion_;
  std::vector<std::array<double, kPoseParameterSize>> cameras_;
  std::array<double, kPoseParameterSize> shared_;
  std::vector<RigView> views_;
};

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
    Rigid3ToParameters(initial.cameras[c], cameras_[c].data());
  }
  Rigid3ToParameters(initial.shared, shared_.data());
  std::vector<Eigen::Vector3d> in_target;
  if (dataset_.target.has_value()) {
    in_target = CornersInTarget(*dataset_.target);
  }
  for (const Sample& sample : dataset_.samples) {
    Rigid3d base_from_flange;
    if (!SampleBaseFromFlange(dataset_, sample, &base_from_flange)) {
      *error = "sample \"" + sample.id + "\": no robot pose";
      return false;
    }
    for (const CameraView& v : sample.views) {
      RigView view;
      view.sample_id = sample.id;
      view.camera = RigCameraIndex(dataset_, v.camera);
      if (view.camera < 0) {
        *error = "sample \"" + sample.id + "\": unknown camera '" + v.camera +
                 "'";
        return false;
      }
      view.measured_base_from_flange = base_from_flange;
      Rigid3ToParameters(base_from_flange, view.base_from_flange);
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

void RigProblem::Build(bool robust, ceres::Problem* problem) {
  for (auto& block : cameras_) {
    problem->AddParameterBlock(block.data(), kPoseParameterSize,
                               new RigidRightManifold);
  }
  problem->AddParameterBlock(shared_.data(), kPoseParameterSize,
                             new RigidRightManifold);
  const double sigma = options_.pixel_sigma;
  for (RigView& view : views_) {
    if (!view.kept) continue;
    double* robot = robot_block(view.camera);
    double* world = world_block(view.camera);
    if (view.pose_only) {
      problem->AddParameterBlock(view.base_from_flange, kPoseParameterSize);
      problem->SetParameterBlockConstant(view.base_from_flange);
      ceres::LossFunction* loss =
          robust ? internal::MakeLoss(options_.loss, 1.0) : nullptr;
      problem->AddResidualBlock(
          PoseObservationCost::Create(dataset_.setup, view.camera_from_target,
                                      options_.pose_sigma_rotation_rad,
                                      options_.pose_sigma_translation_m),
          loss, robot, world, view.base_from_flange);
      continue;
    }
    for (const RigCorner& c : view.corners) {
      if (!c.kept) continue;
      ceres::LossFunction* loss =
          robust ? internal::MakeLoss(options_.loss,
                                      options_.loss_scale_px / sigma)
                 : nullptr;
      problem->AddResidualBlock(
          new AnalyticFixedCameraCornerCost(
              dataset_.setup, view.measured_base_from_flange,
              intrinsics_[view.camera].data(),
              distortion_[view.camera].data(), c.in_target, c.uv, sigma),
          loss, robot, world);
    }
  }
}

bool RigProblem::Solve(ceres::Problem* problem, RigRefineSummary* summary) {
  ceres::Solver::Options solver_options;
  solver_options.max_num_iterations = options_.max_iterations;
  solver_options.function_tolerance = options_.function_tolerance;
  solver_options.parameter_tolerance = options_.parameter_tolerance;
  solver_options.gradient_tolerance = options_.gradient_tolerance;
  solver_options.logging_type = ceres::SILENT;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.num_threads = 1;
  ceres::Solver::Summary s;
  ceres::Solve(solver_options, problem, &s);
  summary->iterations += static_cast<int>(s.iterations.size());
  summary->termination = ceres::TerminationTypeToString(s.termination_type);
  return s.termination_type == ceres::CONVERGENCE ||
         s.termination_type == ceres::NO_CONVERGENCE;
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
      dataset_.setup, view.measured_base_from_flange, intrinsics_[k].data(),
      distortion_[k].data(), c.in_target, c.uv, 1.0);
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
  const Rigid3d& bf = view.measured_base_from_flange;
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

void RigProblem::RejectOutliers(RigRefineSummary* summary) {
  const double k = options_.outlier_k;
  if (k <= 0.0) return;
  std::vector<double> all, view_medians;
  std::vector<std::vector<double>> per_view(views_.size());
  for (size_t v = 0; v < views_.size(); ++v) {
    const RigView& view = views_[v];
    if (!view.kept || view.pose_only) continue;
    for (const RigCorner& c : view.corners) {
      if (c.kept) per_view[v].push_back(CornerResidualPx(view, c));
    }
    all.insert(all.end(), per_view[v].begin(), per_view[v].end());
    if (!per_view[v].empty()) view_medians.push_back(Median(per_view[v]));
  }
  if (all.empty()) return;
  const internal::CornerThreshold corner =
      internal::CornerOutlierThreshold(all, k, options_.min_rejection_px);
  const internal::ViewThreshold view_threshold =
      internal::ViewOutlierThreshold(view_medians, k,
                                     options_.min_rejection_px);
  for (size_t v = 0; v < views_.size(); ++v) {
    RigView& view = views_[v];
    if (!view.kept || view.pose_only || per_view[v].empty()) continue;
    const std::string id =
        view.sample_id + "/" + dataset_.cameras[view.camera].id;
    const double median = Median(per_view[v]);
    if (median > view_threshold.threshold) {
      view.kept = false;
      view.reason = internal::ViewOutlierReason(median, k, view_threshold);
      summary->rejected_views.push_back({id, view.reason});
      continue;
    }
    int kept = 0;
    size_t i = 0;
    for (RigCorner& c : view.corners) {
      if (!c.kept) continue;
      const double r = per_view[v][i++];
      if (r > corner.threshold) {
        c.kept = false;
        summary->rejected_corners.push_back(
            {id, c.id, r, internal::CornerOutlierReason(r, k, corner)});
      } else {
        ++kept;
      }
    }
    if (kept < options_.min_corners_per_view) {
      view.kept = false;
      view.reason = "fewer than " +
                    std::to_string(options_.min_corners_per_view) +
                    " corners left after outlier rejection";
      summary->rejected_views.push_back({id, view.reason});
    }
  }
}

std::vector<LabeledBlock> RigProblem::Labels() {
  std::vector<LabeledBlock> blocks;
  for (size_t c = 0; c < cameras_.size(); ++c) {
    blocks.push_back(internal::PoseLabels(
        RigCameraUnknownName(dataset_.setup, dataset_.cameras[c].id),
        cameras_[c].data()));
  }
  blocks.push_back(internal::PoseLabels(RigSharedUnknownName(dataset_.setup),
                                        shared_.data()));
  return blocks;
}

void RigProblem::Fill(RigRefineResult* result,
                      RigRefineSummary* summary) const {
  result->cameras.clear();
  for (const auto& block : cameras_) {
    result->cameras.push_back(ParametersToRigid3(block.data()));
  }
  result->shared = ParametersToRigid3(shared_.data());
  summary->views.clear();
  for (const RigView& view : views_) {
    RigViewResidual r;
    r.sample_id = view.sample_id;
    r.camera = dataset_.cameras[view.camera].id;
    r.pose = view.pose_only;
    if (!view.kept) {
      // A rejected view: its residual at the final estimate, all corners.
      r.used = false;
      r.reason = view.reason;
      std::vector<double> norms;
      for (const RigCorner& c : view.corners) {
        norms.push_back(CornerResidualPx(view, c));
      }
      r.corners = 0;
      r.rms_px = norms.empty() ? 0.0 : Rms(norms);
    } else if (view.pose_only) {
      double rot = 0.0, trans = 0.0;
      PoseResidual(view, &rot, &trans);
      r.rot_deg = rot * kRadToDeg;
      r.trans_mm = trans * 1e3;
    } else {
      std::vector<double> norms;
      for (const RigCorner& c : view.corners) {
        if (c.kept) norms.push_back(CornerResidualPx(view, c));
      }
      r.corners = static_cast<int>(norms.size());
      r.rms_px = norms.empty() ? 0.0 : Rms(norms);
      if (norms.empty()) {
        r.used = false;
        r.reason = "fewer than " +
                   std::to_string(options_.min_corners_per_view) +
                   " corners left after outlier rejection";
      }
    }
    summary->views.push_back(r);
  }
}

}  // namespace

bool RefineRig(const Dataset& dataset, const RigRefineInput& initial,
               const RefineOptions& options, RigRefineResult* result,
               RigRefineSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  *summary = RigRefineSummary();
  *result = RigRefineResult();
  std::string error;
  auto refuse = [&](const std::string& message) {
    summary->status = RefineStatus::kInvalidInput;
    summary->message = message;
    return false;
  };
  if (!options.IsValid(&error)) return refuse(error);
  if (options.refine_robot) {
    return refuse("refine_robot is not available for a camera rig");
  }
  if (options.refine_intrinsics) {
    return refuse("refine_intrinsics is not available for a camera rig");
  }
  if (options.robot_noise == RobotNoise::kJoints ||
      options.robot_noise == RobotNoise::kPose ||
      options.joint_correction_sigma_rad > 0.0 ||
      options.pose_correction_sigma_rad > 0.0 ||
      options.pose_correction_sigma_m > 0.0) {
    return refuse(
        "robot-noise estimation is not available for a camera rig (use "
        "robot_noise none)");
  }
  RigProblem rp(dataset, options);
  if (!rp.Initialize(initial, &error)) return refuse(error);
  {
    const std::vector<double> norms = rp.KeptCornerNorms();
    summary->initial_rms_px = norms.empty() ? 0.0 : Rms(norms);
  }
  // Stage 1: robust.
  {
    ceres::Problem problem;
    rp.Build(true, &problem);
    if (!rp.Solve(&problem, summary)) {
      summary->status = RefineStatus::kFailed;
      summary->message = "the robust solve failed: " + summary->termination;
      return false;
    }
  }
  rp.RejectOutliers(summary);
  // Stage 2: plain least squares on what is kept, and the covariance.
  ceres::Problem problem;
  rp.Build(false, &problem);
  if (!rp.Solve(&problem, summary)) {
    summary->status = RefineStatus::kFailed;
    summary->message = "the final solve failed: " + summary->termination;
    return false;
  }
  double cost = 0.0;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr,
                   nullptr);
  summary->num_residuals = problem.NumResiduals();
  summary->num_parameters = 6 * (static_cast<int>(dataset.cameras.size()) + 1);
  const int dof = summary->num_residuals - summary->num_parameters;
  if (dof <= 0) {
    summary->status = RefineStatus::kDegenerate;
    summary->message = "fewer residuals than unknowns";
    return false;
  }
  const double scale_sigma = std::sqrt(2.0 * cost / dof);
  summary->sigma_px = scale_sigma * options.pixel_sigma;
  const std::vector<double> norms = rp.KeptCornerNorms();
  if (!norms.empty()) {
    summary->final_rms_px = Rms(norms);
    summary->median_px = Median(norms);
    summary->p95_px = Quantile(norms, 0.95);
  }
  rp.Fill(result, summary);
  for (size_t a = 0; a < dataset.cameras.size(); ++a) {
    for (size_t b = a + 1; b < dataset.cameras.size(); ++b) {
      RigDerived d;
      d.name = dataset.cameras[a].id + "_from_" + dataset.cameras[b].id;
      d.a = static_cast<int>(a);
      d.b = static_cast<int>(b);
      d.pose = CameraFromCamera(result->cameras[a], result->cameras[b]);
      result->derived.push_back(d);
    }
  }
  summary->status = summary->termination == "NO_CONVERGENCE"
                        ? RefineStatus::kNoConvergence
                        : RefineStatus::kOk;
  if (options.compute_covariance) {
    CovarianceOptions cov;
    const double known = options.known_pixel_sigma;
    cov.variance_scale = known > 0.0
                             ? std::pow(known / options.pixel_sigma, 2)
                             : scale_sigma * scale_sigma;
    const std::vector<LabeledBlock> blocks = rp.Labels();
    if (ComputeCovariance(&problem, blocks, cov, &result->covariance)) {
      internal::PropagateDerived(result->derived, result->cameras, &result->covariance);
    } else {
      summary->status = RefineStatus::kDegenerate;
      summary->message = "the covariance of the rig is " +
                         result->covariance.status + ": " +
                         result->covariance.message;
    }
  }
  summary->seconds = std::chrono::duration<double>(
                         std::chrono::steady_clock::now() - start)
                         .count();
  return summary->status == RefineStatus::kOk ||
         summary->status == RefineStatus::kNoConvergence;
}

}  // namespace handeye
