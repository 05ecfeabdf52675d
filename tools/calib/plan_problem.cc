// The plan's starting state (tools/calib/plan.h): the views a calibration
// kept, its estimate, its noise model and the information of its views.
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "core/rotation.h"
#include "tools/calib/plan.h"

namespace handeye {

namespace {

// The sigma of the component `name` of `summary` (in its unit), or false.
bool ComponentSigma(const RefineSummary& summary, const std::string& name,
                    double* sigma) {
  for (const NoiseComponent& c : summary.noise) {
    if (c.name == name && c.sigma > 0.0 && std::isfinite(c.sigma)) {
      *sigma = c.sigma;
      return true;
    }
  }
  return false;
}

// The inverse of a symmetric positive definite matrix, scaled to unit
// diagonal first so that the test of definiteness does not depend on units.
bool InvertScaled(const InformationMatrix& m, InformationMatrix* inverse) {
  const Eigen::Matrix<double, 12, 1> d = m.diagonal();
  if (!(d.minCoeff() > 0.0) || !d.allFinite()) return false;
  const Eigen::Matrix<double, 12, 1> scale = d.cwiseSqrt().cwiseInverse();
  const Eigen::LLT<InformationMatrix> llt(scale.asDiagonal() * m *
                                          scale.asDiagonal());
  if (llt.info() != Eigen::Success) return false;
  *inverse = scale.asDiagonal() * llt.solve(InformationMatrix::Identity()) *
             scale.asDiagonal();
  return inverse->allFinite();
}

}  // namespace

bool MakePlanProblem(const Dataset& used, const Rigid3d& robot_side,
                     const Rigid3d& world_side, const ViewNoise& noise,
                     PlanProblem* problem, std::string* error) {
  if (!used.camera.has_value() || !used.camera->HasIntrinsics() ||
      !used.target.has_value()) {
    *error = "plan: the dataset needs a camera with intrinsics and a target";
    return false;
  }
  if (!(noise.pixel_sigma > 0.0) || !std::isfinite(noise.pixel_sigma)) {
    *error = "plan: the calibration's sigma_hat must be positive";
    return false;
  }
  if (!noise.IsValid(error)) return false;
  PlanProblem p;
  p.setup = used.setup;
  p.camera = *used.camera;
  p.target = *used.target;
  p.robot = used.robot;
  p.robot_side = robot_side;
  p.world_side = world_side;
  p.noise = noise;
  const bool joints = noise.robot == RobotNoise::kJoints;
  if (joints && !p.robot.has_value()) {
    *error = "plan: the joints noise model needs the dataset's robot model";
    return false;
  }
  const std::vector<Eigen::Vector3d> points = CornersInTarget(*used.target);
  std::vector<ViewCorners> views;
  for (const Sample& s : used.samples) {
    ViewCorners v;
    if (!SampleBaseFromFlange(used, s, &v.base_from_flange)) {
      *error = "plan: sample \"" + s.id + "\" has no robot pose";
      return false;
    }
    if (joints) {
      if (!s.joints.has_value()) {
        *error = "plan: sample \"" + s.id +
                 "\" has no joints for the joints noise model";
        return false;
      }
      v.joints = *s.joints;
    }
    for (const CornerObservation& c : s.corners) {
      if (c.id >= 0 && c.id < static_cast<int>(points.size())) {
        v.corners_in_target.push_back(points[c.id]);
      }
    }
    views.push_back(std::move(v));
    p.views.push_back(s);
  }
  std::vector<InformationMatrix> information;
  if (!ViewInformation(p.setup, p.camera, robot_side, world_side, views,
                       noise, p.robot.has_value() ? &*p.robot : nullptr,
                       &information, error)) {
    return false;
  }
  for (const InformationMatrix& m : information) p.information += m;
  *problem = std::move(p);
  return true;
}

bool MakePlanProblem(const Dataset& used, const Rigid3d& robot_side,
                     const Rigid3d& world_side, double pixel_sigma,
                     PlanProblem* problem, std::string* error) {
  ViewNoise noise;
  noise.pixel_sigma = pixel_sigma;
  return MakePlanProblem(used, robot_side, world_side, noise, problem, error);
}

bool ViewNoiseOfRefinement(const RefineSummary& summary, ViewNoise* noise,
                           std::string* error) {
  ViewNoise n;
  n.pixel_sigma = summary.sigma_px;
  n.robot = summary.noise_model;
  bool ok = true;
  double rotation_deg = 0.0, translation_mm = 0.0, joint_deg = 0.0;
  switch (summary.noise_model) {
    case RobotNoise::kPose:
      ok = ComponentSigma(summary, "robot_rotation", &rotation_deg) &&
           ComponentSigma(summary, "robot_translation", &translation_mm);
      n.rotation_sigma_rad = rotation_deg / kRadToDeg;
      n.translation_sigma_m = translation_mm * 1e-3;
      break;
    case RobotNoise::kJoints:
      // One sigma for every joint, in deg (mm for a prismatic joint: the
      // same number in rad or m).
      ok = ComponentSigma(summary, "robot_joint", &joint_deg);
      n.joint_sigma_rad = joint_deg / kRadToDeg;
      break;
    case RobotNoise::kNone:
      break;
    case RobotNoise::kAuto:
      ok = false;
      break;
  }
  if (!ok) {
    *error = std::string("plan: the calibration's ") +
             RobotNoiseName(summary.noise_model) +
             " noise model lacks its robot component";
    return false;
  }
  if (!n.IsValid(error)) return false;
  *noise = n;
  return true;
}

bool InformationOfCovariance(Setup setup, const CovarianceReport& covariance,
                             InformationMatrix* information) {
  if (!covariance.ok()) return false;
  static const char* const kSuffixes[6] = {".rx", ".ry", ".rz",
                                           ".tx", ".ty", ".tz"};
  const std::string names[2] = {RobotSideName(setup), WorldSideName(setup)};
  int index[12];
  for (int block = 0; block < 2; ++block) {
    for (int i = 0; i < 6; ++i) {
      const std::string label = names[block] + kSuffixes[i];
      int found = -1;
      for (size_t k = 0; k < covariance.labels.size(); ++k) {
        if (covariance.labels[k] == label) found = static_cast<int>(k);
      }
      if (found < 0 || found >= covariance.covariance.rows()) return false;
      index[6 * block + i] = found;
    }
  }
  InformationMatrix block;
  for (int i = 0; i < 12; ++i) {
    for (int k = 0; k < 12; ++k) {
      block(i, k) = covariance.covariance(index[i], index[k]);
    }
  }
  return InvertScaled(0.5 * (block + block.transpose()), information);
}

bool PlanProblemOfCalibration(const Dataset& dataset,
                              const std::vector<ViewRecord>& records,
                              const RefineResult& refined,
                              const RefineSummary& summary,
                              PlanProblem* problem, std::string* error) {
  // The views the refinement kept, with the camera and robot it ended with.
  Dataset used = UsedSamples(dataset, records);
  if (refined.camera.has_value()) used.camera = refined.camera;
  if (refined.robot.has_value()) used.robot = refined.robot;
  std::set<std::string> rejected;
  for (const RejectedView& v : summary.rejected_views) {
    rejected.insert(v.sample_id);
  }
  std::vector<Sample> kept;
  for (const Sample& s : used.samples) {
    if (rejected.count(s.id) == 0 && !s.corners.empty()) kept.push_back(s);
  }
  used.samples = kept;
  ViewNoise noise;
  if (!ViewNoiseOfRefinement(summary, &noise, error)) return false;
  PlanProblem p;
  if (!MakePlanProblem(used, refined.robot_side, refined.world_side, noise,
                       &p, error)) {
    return false;
  }
  // The answer's own covariance when it has one (it holds everything the
  // refinement estimated: intrinsics, DH offsets, pose-only samples).
  InformationMatrix information;
  if (InformationOfCovariance(dataset.setup, refined.covariance,
                              &information)) {
    p.information = information;
  }
  // A held pose coordinate (a SCARA's undetermined height, a --fix) is
  // known: the information of a value known to 1 nm (or 1 nrad), so that
  // the views the plan weighs are judged on the rest.
  static const char* const kSuffixes[6] = {".rx", ".ry", ".rz",
                                           ".tx", ".ty", ".tz"};
  for (const HeldRecord& held : summary.held) {
    for (int k = 0; k < 12; ++k) {
      const std::string name =
          std::string(k < 6 ? RobotSideName(dataset.setup)
                            : WorldSideName(dataset.setup)) +
          kSuffixes[k % 6];
      if (name == held.name) p.information(k, k) += 1e18;
    }
  }
  // Every id of the dataset is taken, used or not.
  p.views = dataset.samples;
  *problem = std::move(p);
  return true;
}

}  // namespace handeye
