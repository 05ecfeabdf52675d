#include "tools/calib/intrinsics_plan.h"

#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "core/rig.h"
#include "core/rotation.h"
#include "tools/calib/calibrate.h"
#include "tools/calib/calibrate_noise.h"
#include "tools/calib/camera_or_robot.h"

namespace handeye {
namespace {

// The camera's value named by a covariance label (camera.fx, ...,
// camera.k1 .. camera.k6 as far as the model has them); null otherwise.
double* IntrinsicOf(CameraModel* camera, const std::string& label) {
  static const char* const kDistortion[] = {"k1", "k2", "p1", "p2",
                                            "k3", "k4", "k5", "k6"};
  const std::string name = label.substr(7);  // after "camera."
  if (name == "fx") return &camera->fx;
  if (name == "fy") return &camera->fy;
  if (name == "cx") return &camera->cx;
  if (name == "cy") return &camera->cy;
  for (size_t i = 0; i < 8; ++i) {
    if (name == kDistortion[i]) {
      return i < camera->distortion.size() ? &camera->distortion[i] : nullptr;
    }
  }
  return nullptr;
}

double ComponentSigma(const RefineSummary& summary, const std::string& name) {
  for (const NoiseComponent& c : summary.noise) {
    if (c.name == name) return c.sigma;
  }
  return 0.0;
}

// The refinement of the final fit with its noise model held at the
// estimated sigmas and no loss or rejection: only the estimate moves.
RefineOptions FixedNoiseOptions(const RefineOptions& options,
                                const RefineSummary& summary) {
  constexpr double kDeg = M_PI / 180.0;
  RefineOptions o = options;
  o.loss = LossType::kNone;
  o.outlier_k = 0.0;
  o.compute_covariance = false;
  o.leave_one_out_steps = false;
  o.refine_intrinsics = false;
  o.robot_noise = RobotNoise::kNone;
  o.joint_correction_sigma_rad = 0.0;
  o.pose_correction_sigma_rad = o.pose_correction_sigma_m = 0.0;
  if (summary.sigma_px > 0.0) o.pixel_sigma = summary.sigma_px;
  o.estimate_pixel_sigma = false;
  if (summary.noise_model == RobotNoise::kJoints) {
    o.joint_correction_sigma_rad =
        ComponentSigma(summary, "robot_joint") * kDeg;
  } else if (summary.noise_model == RobotNoise::kPose) {
    o.pose_correction_sigma_rad =
        ComponentSigma(summary, "robot_rotation") * kDeg;
    o.pose_correction_sigma_m =
        ComponentSigma(summary, "robot_translation") * 1e-3;
  }
  const double pose_rot = ComponentSigma(summary, "pose_rotation");
  const double pose_trans = ComponentSigma(summary, "pose_translation");
  if (pose_rot > 0.0 && pose_trans > 0.0) {
    o.pose_sigma_rotation_rad = pose_rot * kDeg;
    o.pose_sigma_translation_m = pose_trans * 1e-3;
    o.estimate_pose_sigma = false;
  }
  return o;
}

// `used` without the views and corners the final fit rejected.
Dataset KeptObservations(const Dataset& used, const RefineSummary& summary) {
  std::set<std::string> views;
  for (const RejectedView& v : summary.rejected_views) {
    views.insert(v.sample_id);
  }
  std::set<std::pair<std::string, int>> corners;
  for (const RejectedCorner& c : summary.rejected_corners) {
    corners.insert({c.sample_id, c.corner_id});
  }
  Dataset kept = used;
  kept.samples.clear();
  for (const Sample& s : used.samples) {
    if (views.count(s.id) > 0) continue;
    Sample copy = s;
    copy.corners.clear();
    for (const CornerObservation& c : s.corners) {
      if (corners.count({s.id, c.id}) == 0) copy.corners.push_back(c);
    }
    kept.samples.push_back(std::move(copy));
  }
  return kept;
}

// formats.md's tangent of `moved` about `at`: [log(R_at^T R), t - t_at].
Eigen::Matrix<double, 6, 1> TangentOf(const Rigid3d& at, const Rigid3d& moved) {
  Eigen::Matrix<double, 6, 1> d;
  d.head<3>() = LogSO3((at.rotation.conjugate() * moved.rotation)
                           .toRotationMatrix());
  d.tail<3>() = moved.translation - at.translation;
  return d;
}

}  // namespace

IntrinsicsPlan PlanIntrinsics(const CalibrateOptions& options,
                              const Dataset& dataset,
                              const IntrinsicsCalibration& performed) {
  IntrinsicsPlan plan;
  bool corners = false;
  for (const Sample& s : dataset.samples) corners |= !s.corners.empty();
  plan.applies = !IsRig(dataset) && corners && dataset.camera.has_value() &&
                 dataset.camera->HasIntrinsics();
  if (!plan.applies) return plan;
  const bool recorded = dataset.camera_provenance.has_value() &&
                        dataset.camera_provenance->FromViews();
  plan.from_views = performed.performed || recorded;
  const char* source =
      performed.performed
          ? "calibrated from these views by this run"
          : "calibrated from these views (camera.calibrated_from: views)";
  if (options.refine_options.refine_intrinsics) {
    plan.refine = true;
    plan.reason = "refined jointly with the two unknowns as asked "
                  "(--refine_intrinsics)";
  } else if (plan.from_views && options.refine_intrinsics_from_views) {
    plan.refine = true;
    plan.reason = std::string(source) +
                  ": refined jointly with the two unknowns, so that their "
                  "error is not taken for robot noise "
                  "(--refine_intrinsics=false holds them)";
  } else if (plan.from_views) {
    plan.reason = std::string(source) +
                  ", held fixed as asked (--refine_intrinsics=false)";
  } else {
    plan.reason = "given, held fixed";
  }
  return plan;
}

IntrinsicsInfo ToIntrinsicsInfo(const IntrinsicsPlan& plan) {
  IntrinsicsInfo info;
  info.source = plan.from_views ? "views" : "given";
  info.refined = plan.refine;
  info.reason = plan.reason;
  return info;
}

bool PropagateIntrinsicsCovariance(const Dataset& used,
                                   const RefineOptions& options,
                                   const RefineSummary& summary,
                                   RefineResult* refined, std::string* why) {
  const IntrinsicsProvenance& known = *used.camera_provenance;
  CovarianceReport& report = refined->covariance;
  if (!report.ok() || report.covariance.rows() < 12) {
    *why = "the answer has no covariance";
    return false;
  }
  static const char* const kAxes[] = {"rx", "ry", "rz", "tx", "ty", "tz"};
  for (int i = 0; i < 12; ++i) {
    const std::string expected =
        std::string(i < 6 ? RobotSideName(used.setup)
                          : WorldSideName(used.setup)) +
        "." + kAxes[i % 6];
    if (report.labels[static_cast<size_t>(i)] != expected) {
      *why = "the covariance does not start with the two unknowns' 12 "
             "coordinates (" + expected + " held fixed?)";
      return false;
    }
  }
  CameraModel probe = *used.camera;
  for (const std::string& label : known.labels) {
    if (IntrinsicOf(&probe, label) == nullptr) {
      *why = "camera.covariance names " + label +
             ", which this camera model does not have";
      return false;
    }
  }
  const Dataset kept = KeptObservations(used, summary);
  const RefineOptions o = FixedNoiseOptions(options, summary);
  const RefineInput start{refined->robot_side, refined->world_side};
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(known.covariance);
  Eigen::MatrixXd share = Eigen::MatrixXd::Zero(12, 12);
  for (int j = 0; j < eigen.eigenvalues().size(); ++j) {
    const double lambda = eigen.eigenvalues()[j];
    if (!(lambda > 0.0)) continue;
    const Eigen::VectorXd step = std::sqrt(lambda) * eigen.eigenvectors().col(j);
    Eigen::Matrix<double, 12, 1> moved[2];
    for (int side = 0; side < 2; ++side) {
      Dataset data = kept;
      for (size_t i = 0; i < known.labels.size(); ++i) {
        *IntrinsicOf(&*data.camera, known.labels[i]) +=
            (side == 0 ? 1.0 : -1.0) * step[static_cast<int>(i)];
      }
      RefineResult r;
      RefineSummary s;
      if (!Refine(data, start, o, &r, &s)) {
        *why = "the refinement with the intrinsics moved failed: " + s.message;
        return false;
      }
      moved[side] << TangentOf(refined->robot_side, r.robot_side),
          TangentOf(refined->world_side, r.world_side);
    }
    const Eigen::Matrix<double, 12, 1> d = 0.5 * (moved[0] - moved[1]);
    share += d * d.transpose();
  }
  report.covariance.topLeftCorner(12, 12) += share;
  const Eigen::MatrixXd& c = report.covariance;
  for (int i = 0; i < c.rows(); ++i) {
    for (int k = 0; k < c.cols(); ++k) {
      report.correlation(i, k) = c(i, k) / std::sqrt(c(i, i) * c(k, k));
    }
  }
  for (int i = 0; i < 12 && i < static_cast<int>(report.parameters.size());
       ++i) {
    const double before = c(i, i) - share(i, i);
    if (before > 0.0) {
      report.parameters[i].std *= std::sqrt(c(i, i) / before);
    }
  }
  return true;
}

bool RefitWithoutWeakDistortion(const Dataset& used, const RefineInput& start,
                                RefineOptions* options, RefineResult* refined,
                                RefineSummary* summary) {
  static const char* const kHigher[] = {"k3", "k4", "k5", "k6"};
  if (!options->refine_intrinsics || refined->covariance.ok() ||
      !used.camera.has_value() || used.camera->distortion.size() < 5) {
    return false;
  }
  RefineOptions o = *options;
  for (int i = 4; i < 8; ++i) o.distortion_mask[static_cast<size_t>(i)] = false;
  RefineResult r;
  RefineSummary s;
  if (!Refine(used, start, o, &r, &s)) return false;
  for (size_t i = 4; i < used.camera->distortion.size() && i < 8; ++i) {
    s.fixed.push_back({std::string("camera.") + kHigher[i - 4],
                       "the views cannot determine it with the other "
                       "intrinsics (rank-deficient covariance): held at its "
                       "calibrated value"});
  }
  *options = o;
  *refined = std::move(r);
  *summary = std::move(s);
  return true;
}

std::string SettleIntrinsics(const IntrinsicsPlan& plan, const Dataset& used,
                             RefineOptions* options, CalibrateOutput* out,
                             DistortionCheck* check) {
  if (!plan.applies) return "";
  IntrinsicsInfo info = ToIntrinsicsInfo(plan);
  std::string text;
  if (!plan.refine && !plan.from_views) {
    const CameraOrRobotTest test = TestCameraOrRobot(
        used, *options, out->refine_result, out->refine_summary);
    if (test.performed) {
      check->performed = true;
      check->suspect = false;
      check->text = test.reason;
      if (test.cause == NoiseCause::kCamera) {
        out->refine_result = test.camera_result;
        out->refine_summary = test.camera_summary;
        out->refine_summary.noise_reason = test.reason;
        options->refine_intrinsics = true;
        out->dataset.camera = test.camera_dataset.camera;
        info.refined = true;
        info.reason = "given, refined jointly with the two unknowns: " +
                      test.reason;
      } else {
        // The robot's reason (and how its answer was chosen) stays; the
        // test's figures follow it.
        out->refine_summary.noise_reason += "; " + test.reason;
        // The robot explains more than the camera alone, yet a lens
        // distortion the intrinsics leave out may still carry most of the
        // robot's estimated error: the camera-model check says so.
        const DistortionCheck distortion = CheckCameraDistortion(
            used, *options, out->refine_result, out->refine_summary);
        if (distortion.suspect) *check = distortion;
      }
    } else {
      *check = CheckCameraDistortion(used, *options, out->refine_result,
                                     out->refine_summary);
    }
  }
  const bool held = !info.refined;
  if (held && used.camera_provenance.has_value() &&
      used.camera_provenance->HasCovariance()) {
    std::string why;
    info.covariance_propagated = PropagateIntrinsicsCovariance(
        used, *options, out->refine_summary, &out->refine_result, &why);
    text += info.covariance_propagated
                ? "  intrinsics held; their covariance (camera.covariance) "
                  "enters the answer's\n"
                : "  intrinsics held; their covariance not propagated: " + why +
                      "\n";
  }
  text = "  intrinsics: " + info.reason + "\n" + text;
  out->result.intrinsics = info;
  return text;
}

}  // namespace handeye
