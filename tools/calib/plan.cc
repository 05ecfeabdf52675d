#include "tools/calib/plan.h"

#include "core/rotation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include <Eigen/Cholesky>

namespace handeye {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string FormatLimit(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", value);
  return buffer;
}

// camera_from_target through the estimate: eye_in_hand
// X^-1 * base_from_flange^-1 * Y, eye_to_hand Y^-1 * base_from_flange * X.
Rigid3d PredictedCameraFromTarget(const PlanProblem& problem,
                                  const Rigid3d& base_from_flange) {
  if (problem.setup == Setup::kEyeInHand) {
    return problem.robot_side.Inverse() * base_from_flange.Inverse() *
           problem.world_side;
  }
  return problem.world_side.Inverse() * base_from_flange * problem.robot_side;
}

// The criterion after adding `added` to the base information.
double CriterionWith(const InformationMatrix& base,
                     const std::vector<const InformationMatrix*>& added,
                     const PlanOptions& options) {
  InformationMatrix sum = base;
  for (const InformationMatrix* m : added) sum += *m;
  return SigmasOfInformation(sum, options).criterion;
}

struct Usable {
  size_t candidate = 0;  // index into the candidates
  Rigid3d base_from_flange;
  int corners = 0;
  InformationMatrix information;
};

// Greedy choice of `count` of `usable`, then exchanges while the final
// criterion drops. Returns the chosen indices into `usable`, in the order of
// a greedy pass over the chosen set (most helpful first).
std::vector<size_t> ChooseViews(const InformationMatrix& base,
                                const std::vector<Usable>& usable, int count,
                                const PlanOptions& options) {
  const size_t k = std::min(usable.size(), static_cast<size_t>(count));
  std::vector<size_t> chosen;
  std::vector<bool> taken(usable.size(), false);
  InformationMatrix sum = base;
  for (size_t step = 0; step < k; ++step) {
    size_t best = usable.size();
    double best_value = kInfinity;
    for (size_t i = 0; i < usable.size(); ++i) {
      if (taken[i]) continue;
      const double value =
          SigmasOfInformation(sum + usable[i].information, options).criterion;
      // A singular information leaves every value infinite: take the first.
      if (best == usable.size() || value < best_value) {
        best = i;
        best_value = value;
      }
    }
    taken[best] = true;
    chosen.push_back(best);
    sum += usable[best].information;
  }
  // Exchanges: replace one chosen view by one left out while that lowers the
  // criterion of the whole set (a few passes; each is count x candidates).
  const auto criterion_of = [&](const std::vector<size_t>& set) {
    std::vector<const InformationMatrix*> added;
    for (size_t i : set) added.push_back(&usable[i].information);
    return CriterionWith(base, added, options);
  };
  double value = criterion_of(chosen);
  for (int pass = 0; pass < 3 && std::isfinite(value); ++pass) {
    bool improved = false;
    for (size_t slot = 0; slot < chosen.size(); ++slot) {
      for (size_t i = 0; i < usable.size(); ++i) {
        if (taken[i]) continue;
        std::vector<size_t> trial = chosen;
        trial[slot] = i;
        const double trial_value = criterion_of(trial);
        if (trial_value < value * (1.0 - 1e-9)) {
          taken[chosen[slot]] = false;
          taken[i] = true;
          chosen = trial;
          value = trial_value;
          improved = true;
        }
      }
    }
    if (!improved) break;
  }
  // The order to collect them: greedy within the chosen set.
  std::vector<size_t> ordered;
  std::vector<bool> placed(chosen.size(), false);
  sum = base;
  for (size_t step = 0; step < chosen.size(); ++step) {
    size_t best = chosen.size();
    double best_value = kInfinity;
    for (size_t j = 0; j < chosen.size(); ++j) {
      if (placed[j]) continue;
      const double v =
          SigmasOfInformation(sum + usable[chosen[j]].information, options)
              .criterion;
      if (best == chosen.size() || v < best_value) {
        best = j;
        best_value = v;
      }
    }
    placed[best] = true;
    ordered.push_back(chosen[best]);
    sum += usable[chosen[best]].information;
  }
  return ordered;
}

}  // namespace

bool PlanOptions::IsValid(std::string* error) const {
  if (count < 1) {
    *error = "count: must be at least 1, got " + std::to_string(count);
    return false;
  }
  if (!(max_rotation_std_deg > 0.0) || !std::isfinite(max_rotation_std_deg)) {
    *error = "qa_max_rotation_std_deg: must be a positive finite number";
    return false;
  }
  if (!(max_translation_std_mm > 0.0) ||
      !std::isfinite(max_translation_std_mm)) {
    *error = "qa_max_translation_std_mm: must be a positive finite number";
    return false;
  }
  if (!(max_view_angle_deg > 0.0 && max_view_angle_deg < 90.0)) {
    *error = "max_view_angle_deg: must be in (0, 90)";
    return false;
  }
  if (!(image_margin_px >= 0.0) || !std::isfinite(image_margin_px)) {
    *error = "image_margin_px: must be finite and not negative";
    return false;
  }
  if (min_corners < 4) {
    *error = "min_corners: must be at least 4, got " +
             std::to_string(min_corners);
    return false;
  }
  return true;
}

PlanSigmas SigmasOfInformation(const InformationMatrix& information,
                               const PlanOptions& options) {
  PlanSigmas s;
  s.max_rotation_std_deg = s.max_translation_std_mm = s.criterion = kInfinity;
  // Scale to unit diagonal so that the test of definiteness does not depend
  // on units.
  const Eigen::Matrix<double, 12, 1> d = information.diagonal();
  if (!(d.minCoeff() > 0.0) || !d.allFinite()) return s;
  const Eigen::Matrix<double, 12, 1> scale = d.cwiseSqrt().cwiseInverse();
  const InformationMatrix normalised =
      scale.asDiagonal() * information * scale.asDiagonal();
  const Eigen::LLT<InformationMatrix> llt(normalised);
  if (llt.info() != Eigen::Success) return s;
  const InformationMatrix inverse_normalised =
      llt.solve(InformationMatrix::Identity());
  const Eigen::Matrix<double, 12, 1> variance =
      inverse_normalised.diagonal().cwiseProduct(scale.cwiseAbs2());
  if (!(variance.minCoeff() > 0.0) || !variance.allFinite()) return s;
  double rotation = 0.0, translation = 0.0;
  for (int block = 0; block < 2; ++block) {
    for (int i = 0; i < 3; ++i) {
      rotation = std::max(rotation, std::sqrt(variance[6 * block + i]));
      translation =
          std::max(translation, std::sqrt(variance[6 * block + 3 + i]));
    }
  }
  s.max_rotation_std_deg = rotation * kRadToDeg;
  s.max_translation_std_mm = translation * 1e3;
  s.criterion = s.max_rotation_std_deg / options.max_rotation_std_deg +
                s.max_translation_std_mm / options.max_translation_std_mm;
  return s;
}

bool PredictCorners(const PlanProblem& problem,
                    const Rigid3d& base_from_flange,
                    const PlanOptions& options,
                    std::vector<Eigen::Vector3d>* corners_in_target,
                    std::string* reason) {
  corners_in_target->clear();
  const Rigid3d camera_from_target =
      PredictedCameraFromTarget(problem, base_from_flange);
  const Eigen::Vector3d normal =
      camera_from_target.rotation * Eigen::Vector3d::UnitZ();
  const double cos_limit = std::cos(options.max_view_angle_deg / kRadToDeg);
  const double margin = options.image_margin_px;
  const std::vector<Eigen::Vector3d> points = CornersInTarget(problem.target);
  int behind = 0, outside = 0, oblique = 0;
  for (const Eigen::Vector3d& point : points) {
    const Eigen::Vector3d in_camera = camera_from_target * point;
    Eigen::Vector2d uv;
    // A wide-angle model sees past 90 deg: its own valid region decides.
    if ((!IsWideAngle(problem.camera.model) && !(in_camera.z() > 1e-3)) ||
        !Project(problem.camera, in_camera, &uv)) {
      ++behind;
      continue;
    }
    if (!(uv.x() >= margin && uv.y() >= margin &&
          uv.x() <= problem.camera.width - 1 - margin &&
          uv.y() <= problem.camera.height - 1 - margin)) {
      ++outside;
      continue;
    }
    // Both faces of the target count (a board seen from behind is not
    // detected, but the side is a matter of the target's axes).
    if (std::abs(normal.dot(in_camera.normalized())) < cos_limit) {
      ++oblique;
      continue;
    }
    corners_in_target->push_back(point);
  }
  const int n = static_cast<int>(points.size());
  if (static_cast<int>(corners_in_target->size()) >= options.min_corners) {
    return true;
  }
  if (behind == n) {
    *reason = "the target would be behind the camera";
  } else if (outside + behind == n) {
    *reason = "the target would be outside the image";
  } else if (oblique + behind == n) {
    *reason = "the target would be seen more obliquely than " +
              FormatLimit(options.max_view_angle_deg) + " deg";
  } else {
    *reason = "only " + std::to_string(corners_in_target->size()) + " of " +
              std::to_string(n) + " corners would be usable (" +
              std::to_string(outside) + " outside the image, " +
              std::to_string(behind) + " behind the camera, " +
              std::to_string(oblique) + " more oblique than " +
              FormatLimit(options.max_view_angle_deg) + " deg; at least " +
              std::to_string(options.min_corners) + " needed)";
  }
  return false;
}

bool PlanNextViews(const PlanProblem& problem,
                   const std::vector<Sample>& candidates,
                   const PlanOptions& options, PlanResult* result,
                   std::string* error) {
  if (!options.IsValid(error)) return false;
  std::set<std::string> taken;
  for (const Sample& s : problem.views) taken.insert(s.id);
  std::set<std::string> seen;
  // Robot data of every candidate first: bad input refuses the whole plan.
  std::vector<Rigid3d> poses(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i) {
    const Sample& c = candidates[i];
    const std::string name = "candidate \"" + c.id + "\"";
    if (c.id.empty()) {
      *error = "candidate #" + std::to_string(i + 1) + ": empty id";
      return false;
    }
    if (!seen.insert(c.id).second) {
      *error = name + ": duplicate id";
      return false;
    }
    if (taken.count(c.id) != 0) {
      *error = name + ": id already used by a view of the dataset";
      return false;
    }
    if (c.base_from_flange.has_value()) {
      poses[i] = *c.base_from_flange;
    } else if (c.joints.has_value()) {
      if (!problem.robot.has_value()) {
        *error = name + ": joints need a robot model (the dataset has none)";
        return false;
      }
      if (static_cast<int>(c.joints->size()) != problem.robot->NumJoints()) {
        *error = name + ": expected " +
                 std::to_string(problem.robot->NumJoints()) +
                 " joints, got " + std::to_string(c.joints->size());
        return false;
      }
      poses[i] = ForwardKinematics(*problem.robot, *c.joints);
    } else {
      *error = name + ": no robot data (base_from_flange or joints)";
      return false;
    }
  }

  PlanResult r;
  r.criterion = "largest std, rotation / " +
                FormatLimit(options.max_rotation_std_deg) +
                " deg plus translation / " +
                FormatLimit(options.max_translation_std_mm) + " mm";
  r.current = SigmasOfInformation(problem.information, options);

  const bool joints_model = problem.noise.robot == RobotNoise::kJoints;
  std::vector<Usable> usable;
  std::vector<ViewCorners> views;
  for (size_t i = 0; i < candidates.size(); ++i) {
    ViewCorners v;
    v.base_from_flange = poses[i];
    if (joints_model) {
      // The joints model's robot error is in the joint readings.
      if (!candidates[i].joints.has_value()) {
        r.skipped.push_back(
            {candidates[i].id,
             "the calibration's robot noise is in the joints: a candidate "
             "needs joint readings"});
        continue;
      }
      v.joints = *candidates[i].joints;
    }
    std::string reason;
    if (!PredictCorners(problem, poses[i], options, &v.corners_in_target,
                        &reason)) {
      r.skipped.push_back({candidates[i].id, reason});
      continue;
    }
    Usable u;
    u.candidate = i;
    u.base_from_flange = poses[i];
    u.corners = static_cast<int>(v.corners_in_target.size());
    usable.push_back(u);
    views.push_back(std::move(v));
  }
  std::vector<InformationMatrix> information;
  if (!ViewInformation(problem.setup, problem.camera, problem.robot_side,
                       problem.world_side, views, problem.noise,
                       problem.robot.has_value() ? &*problem.robot : nullptr,
                       &information, error)) {
    return false;
  }
  for (size_t i = 0; i < usable.size(); ++i) {
    usable[i].information = information[i];
  }
  r.usable = static_cast<int>(usable.size());
  if (r.usable < options.count) {
    r.notes.push_back("asked for " + std::to_string(options.count) +
                      " views, only " + std::to_string(r.usable) +
                      " candidates would see the target: the plan is shorter");
  }
  const std::vector<size_t> order =
      ChooseViews(problem.information, usable, options.count, options);
  InformationMatrix sum = problem.information;
  for (size_t index : order) {
    const Usable& u = usable[index];
    sum += u.information;
    PlannedView view;
    view.id = candidates[u.candidate].id;
    view.base_from_flange = u.base_from_flange;
    view.joints = candidates[u.candidate].joints;
    view.corners = u.corners;
    view.sigmas = SigmasOfInformation(sum, options);
    r.selected.push_back(std::move(view));
  }
  if (!std::isfinite(r.current.criterion)) {
    r.notes.push_back(
        "the views collected so far do not determine both unknowns");
  }
  *result = std::move(r);
  return true;
}

}  // namespace handeye
