#include "core/diagnosis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include <glog/logging.h>

#include "core/axyb_mapping.h"
#include "core/internal/closed_form_internal.h"
#include "core/rotation.h"
#include "core/statistics.h"

namespace handeye {
namespace {

constexpr double kScales[3] = {1.0, 1000.0, 0.001};
// A flange that turns by more than this must also move (plausibility).
constexpr double kTurningRad = 10.0 * M_PI / 180.0;

Setup OtherSetup(Setup s) {
  return s == Setup::kEyeInHand ? Setup::kEyeToHand : Setup::kEyeInHand;
}

// RMS spread of a set of points about their mean.
double Spread(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  double sum = 0.0;
  for (const Eigen::Vector3d& p : points) sum += (p - mean).squaredNorm();
  return std::sqrt(sum / points.size());
}

// "<what> would be <value> <unit><tail>" with 3 significant digits.
std::string Would(const char* what, double value, const char* unit,
                  const char* tail) {
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), "%s would be %.3g %s%s", what, value,
                unit, tail);
  return buffer;
}

// Why the lengths of a fit are implausible, or "".
std::string Implausible(const PoseReading& poses, const InterpretationFit& fit,
                        const DiagnosisOptions& options) {
  std::vector<double> distances;
  for (const Rigid3d& c : poses.camera_from_target) {
    distances.push_back(c.translation.norm());
  }
  const double distance = Median(distances);
  if (distance > options.max_distance_m) {
    return Would("the camera", distance, "m", " from the target");
  }
  if (distance < options.min_camera_target_m) {
    return Would("the camera", distance * 1e3, "mm", " from the target");
  }
  double farthest = 0.0, travel = 0.0, turn = 0.0;
  const Rigid3d& first = poses.base_from_flange.front();
  for (const Rigid3d& p : poses.base_from_flange) {
    farthest = std::max(farthest, p.translation.norm());
    travel = std::max(travel, (p.translation - first.translation).norm());
    turn = std::max(turn, RotationDistance(p.RotationMatrix(),
                                           first.RotationMatrix()));
  }
  if (farthest > options.max_distance_m) {
    return Would("the flange", farthest, "m", " from the base");
  }
  if (turn > kTurningRad && travel < options.min_flange_travel_m) {
    return "the flange would turn without moving";
  }
  if (fit.robot_side.translation.norm() > options.max_robot_side_m) {
    return Would("the robot-side unknown", fit.robot_side.translation.norm(),
                 "m", " long");
  }
  if (fit.world_side.translation.norm() > options.max_distance_m) {
    return Would("the world-side unknown", fit.world_side.translation.norm(),
                 "m", " from its frame");
  }
  return "";
}

// The closed form under one interpretation; ratios and score are set later.
InterpretationFit Fit(const Interpretation& in, const PoseReading& reading,
                      const DiagnosisOptions& options) {
  InterpretationFit fit;
  fit.interpretation = in;
  const PoseReading poses = ApplyInterpretation(in, reading);
  const size_t n = poses.base_from_flange.size();
  std::vector<Rigid3d> a(n), b(n);
  std::vector<Eigen::Vector3d> ta(n), tb(n);
  for (size_t i = 0; i < n; ++i) {
    a[i] = AxybA(in.setup, poses.base_from_flange[i]);
    b[i] = AxybB(poses.camera_from_target[i]);
    ta[i] = a[i].translation;
    tb[i] = b[i].translation;
  }
  internal::AxybInput problem;
  std::string error;
  if (!internal::PrepareAxybInput(a, b, &problem, &error)) return fit;
  internal::AlignSigns(problem.dq_b, &problem.dq_a);
  Rigid3d x, y;
  internal::SolveQuatTwoStep(problem, &x, &y);
  if (!x.rotation.coeffs().allFinite() || !x.translation.allFinite() ||
      !y.rotation.coeffs().allFinite() || !y.translation.allFinite()) {
    return fit;
  }
  const Eigen::Matrix3d rx = x.RotationMatrix(), ry = y.RotationMatrix();
  std::vector<double> rot(n), trans(n);
  for (size_t i = 0; i < n; ++i) {
    rot[i] = RotationDistance(ry * problem.rotation_b[i],
                              problem.rotation_a[i] * rx);
    trans[i] = (problem.rotation_a[i] * x.translation +
                problem.translation_a[i] - ry * problem.translation_b[i] -
                y.translation)
                   .norm();
  }
  const double scale = std::hypot(Spread(ta), Spread(tb));
  fit.solved = true;
  fit.rotation_rms = Rms(rot);
  fit.translation_rms = Rms(trans);
  fit.relative_translation = scale > 0.0 ? fit.translation_rms / scale : 0.0;
  AxybToNamed(in.setup, x, y, &fit.robot_side, &fit.world_side);
  fit.implausible = Implausible(poses, fit, options);
  return fit;
}

// The class of interpretations the data cannot tell apart, whatever the
// noise: A_i X = Y B_i holds for (A_i, B_i) exactly when A_i^-1 Y = X B_i^-1
// does (X and Y swap roles), the robot poses inverted give the A_i of the
// other setup, and lengths scaled uniformly fit alike. So the class is the
// parity of (A inverted, B inverted), the ratio of the two length scales
// and the angle reading.
int EquivalenceClass(const Interpretation& in, Setup declared) {
  const bool a = in.robot_inverted != (in.setup != declared);
  const bool b = in.camera_inverted;
  // log10 of the scale ratio in steps of 3: -2 .. 2.
  const long ratio = std::lround(
      std::log10(in.robot_length_scale / in.camera_length_scale) / 3.0);
  return ((a != b) ? 1 : 0) + 2 * static_cast<int>(ratio + 2) +
         10 * (in.angles_other_unit ? 1 : 0);
}

std::vector<Interpretation> Enumerate(const DiagnosisInput& input) {
  std::vector<Interpretation> all;
  for (int angle = 0; angle < (input.has_other_angle_reading ? 2 : 1);
       ++angle) {
    for (int robot = 0; robot < (input.robot_poses_given ? 2 : 1); ++robot) {
      for (int camera = 0; camera < (input.camera_poses_measured ? 2 : 1);
           ++camera) {
        for (int swap = 0; swap < 2; ++swap) {
          for (double rs : kScales) {
            for (double cs : kScales) {
              Interpretation in;
              in.angles_other_unit = angle == 1;
              in.robot_inverted = robot == 1;
              in.camera_inverted = camera == 1;
              in.setup = swap == 1 ? OtherSetup(input.declared_setup)
                                   : input.declared_setup;
              in.robot_length_scale = rs;
              in.camera_length_scale = cs;
              all.push_back(in);
            }
          }
        }
      }
    }
  }
  return all;  // all.front() is as given
}

}  // namespace

int Interpretation::Changes(Setup declared) const {
  return (robot_inverted ? 1 : 0) + (camera_inverted ? 1 : 0) +
         (setup != declared ? 1 : 0) + (robot_length_scale != 1.0 ? 1 : 0) +
         (camera_length_scale != 1.0 ? 1 : 0) + (angles_other_unit ? 1 : 0);
}

bool Interpretation::operator==(const Interpretation& o) const {
  return robot_inverted == o.robot_inverted &&
         camera_inverted == o.camera_inverted && setup == o.setup &&
         robot_length_scale == o.robot_length_scale &&
         camera_length_scale == o.camera_length_scale &&
         angles_other_unit == o.angles_other_unit;
}

PoseReading ApplyInterpretation(const Interpretation& in,
                                const PoseReading& reading) {
  PoseReading out = reading;
  for (Rigid3d& p : out.base_from_flange) {
    if (in.robot_inverted) p = p.Inverse();
    p.translation *= in.robot_length_scale;
  }
  for (Rigid3d& p : out.camera_from_target) {
    if (in.camera_inverted) p = p.Inverse();
    p.translation *= in.camera_length_scale;
  }
  return out;
}

Diagnosis DiagnoseInterpretations(const DiagnosisInput& input,
                                  const DiagnosisOptions& options) {
  CHECK_EQ(input.as_read.base_from_flange.size(),
           input.as_read.camera_from_target.size());
  Diagnosis out;
  if (input.as_read.base_from_flange.size() < 3) return out;
  if (input.has_other_angle_reading) {
    CHECK_EQ(input.other_angle_reading.base_from_flange.size(),
             input.as_read.base_from_flange.size());
    CHECK_EQ(input.other_angle_reading.camera_from_target.size(),
             input.as_read.base_from_flange.size());
  }
  std::vector<InterpretationFit> fits;
  for (const Interpretation& in : Enumerate(input)) {
    fits.push_back(Fit(in, in.angles_other_unit ? input.other_angle_reading
                                                : input.as_read,
                       options));
  }
  // The noise scales: the best fit's residuals, at least the floors.
  double rotation_best = std::numeric_limits<double>::infinity();
  double translation_best = rotation_best;
  for (const InterpretationFit& f : fits) {
    if (!f.solved) continue;
    rotation_best = std::min(rotation_best, f.rotation_rms);
    translation_best = std::min(translation_best, f.relative_translation);
  }
  out.rotation_noise = std::max(options.rotation_noise_floor,
                                std::isfinite(rotation_best) ? rotation_best
                                                             : 0.0);
  out.relative_translation_noise =
      std::max(options.relative_translation_floor,
               std::isfinite(translation_best) ? translation_best : 0.0);
  for (InterpretationFit& f : fits) {
    if (!f.solved) {
      f.score = std::numeric_limits<double>::infinity();
      continue;
    }
    f.rotation_ratio = f.rotation_rms / out.rotation_noise;
    f.translation_ratio = f.relative_translation / out.relative_translation_noise;
    f.score = std::sqrt(0.5 * (f.rotation_ratio * f.rotation_ratio +
                               f.translation_ratio * f.translation_ratio));
    f.consistent = f.rotation_ratio <= options.consistent_ratio &&
                   f.translation_ratio <= options.consistent_ratio &&
                   f.rotation_rms <= options.max_rotation_rms &&
                   f.relative_translation <= options.max_relative_translation;
  }
  // Groups of equivalent fits, by their best score; within a group
  // plausible first, then fewer changes, then the shorter robot side.
  std::vector<int> order(fits.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int p, int q) {
    return fits[p].score < fits[q].score;
  });
  std::vector<bool> taken(fits.size(), false);
  const Setup declared = input.declared_setup;
  for (int leader : order) {
    if (taken[leader]) continue;
    const int key = EquivalenceClass(fits[leader].interpretation, declared);
    std::vector<int> group;
    for (int k : order) {
      if (!taken[k] && fits[k].solved == fits[leader].solved &&
          EquivalenceClass(fits[k].interpretation, declared) == key) {
        group.push_back(k);
        taken[k] = true;
      }
    }
    std::stable_sort(group.begin(), group.end(), [&](int p, int q) {
      const InterpretationFit& u = fits[p];
      const InterpretationFit& v = fits[q];
      if (u.implausible.empty() != v.implausible.empty()) {
        return u.implausible.empty();
      }
      const int cu = u.interpretation.Changes(declared);
      const int cv = v.interpretation.Changes(declared);
      if (cu != cv) return cu < cv;
      return u.robot_side.translation.norm() < v.robot_side.translation.norm();
    });
    const int first = static_cast<int>(out.ranked.size());
    for (int k : group) out.ranked.push_back(fits[k]);
    for (int i = first; i < static_cast<int>(out.ranked.size()); ++i) {
      for (int j = first; j < static_cast<int>(out.ranked.size()); ++j) {
        if (i != j) out.ranked[i].equivalent.push_back(j);
      }
    }
  }
  for (size_t i = 0; i < out.ranked.size(); ++i) {
    if (out.ranked[i].interpretation == fits.front().interpretation) {
      out.as_given_index = static_cast<int>(i);
    }
  }
  return out;
}

}  // namespace handeye
