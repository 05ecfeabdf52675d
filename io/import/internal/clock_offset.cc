#include "io/import/internal/clock_offset.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/axyb_mapping.h"
#include "core/closed_form.h"
#include "core/rotation.h"
#include "core/statistics.h"

namespace handeye {
namespace internal {
namespace {

constexpr double kCoarseStep = 1e-3;
constexpr double kSpeedWindow = 0.2;
constexpr size_t kMaxCorrelated = 3000;
constexpr size_t kMaxRefined = 1000;

std::string Ms(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.1f ms", seconds * 1e3);
  return buffer;
}

// Every k-th index so that at most `limit` remain.
std::vector<size_t> Thin(const std::vector<size_t>& rows, size_t limit) {
  if (rows.size() <= limit) return rows;
  std::vector<size_t> out;
  const double stride = double(rows.size()) / double(limit);
  for (size_t i = 0; i < limit; ++i) out.push_back(rows[size_t(i * stride)]);
  return out;
}

bool Coarse(const PoseStream& robot, const PoseStream& camera,
            const ClockOffsetOptions& options, ClockOffsetEstimate* estimate,
            std::string* error) {
  // Speeds over the same window on both streams: three camera periods, at
  // least 0.2 s.
  std::vector<double> periods;
  for (size_t j = 0; j + 1 < camera.t.size(); ++j) {
    periods.push_back(camera.t[j + 1] - camera.t[j]);
  }
  const double window = std::max(kSpeedWindow, 3.0 * Median(periods));
  const SpeedSamples robot_speed =
      AngularSpeeds(robot, window, options.max_gap_s);
  const SpeedSamples camera_speed =
      AngularSpeeds(camera, window, options.max_gap_s);
  std::vector<size_t> all(camera_speed.t.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  const std::vector<size_t> rows = Thin(all, kMaxCorrelated);
  const int steps = int(std::ceil(options.max_offset_s / kCoarseStep));
  const int num = 2 * steps + 1;
  std::vector<double> correlation(num, -2.0);
  std::vector<int> count(num, 0);
  int max_count = 0;
  for (int k = 0; k < num; ++k) {
    const double offset = (k - steps) * kCoarseStep;
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    int n = 0;
    for (size_t j : rows) {
      double r = 0.0;
      if (!SpeedAt(robot_speed, camera_speed.t[j] + offset, options.max_gap_s,
                   &r)) {
        continue;
      }
      const double c = camera_speed.speed[j];
      sx += r, sy += c, sxx += r * r, syy += c * c, sxy += r * c;
      ++n;
    }
    count[k] = n;
    max_count = std::max(max_count, n);
    if (n < 3) continue;
    const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n;
    if (vx <= 0.0 || vy <= 0.0) continue;
    correlation[k] = (sxy - sx * sy / n) / std::sqrt(vx * vy);
  }
  if (max_count < 10) {
    *error = "the streams overlap by fewer than 10 camera intervals within "
             "the offset search of +-" + Ms(options.max_offset_s) +
             " (--max_time_offset_s)";
    return false;
  }
  // Offsets that pair at least half of the best overlap: a peak at the edge
  // of the overlap, from a handful of pairs, is not an estimate.
  int best = -1;
  for (int k = 0; k < num; ++k) {
    if (2 * count[k] < max_count || correlation[k] < -1.5) continue;
    if (best < 0 || correlation[k] > correlation[best]) best = k;
  }
  if (best < 0) {
    *error = "the angular speeds of the two streams do not vary: too little "
             "rotation to estimate the clock offset (give --time_offset_s)";
    return false;
  }
  double offset = (best - steps) * kCoarseStep;
  if (best > 0 && best + 1 < num && correlation[best - 1] > -1.5 &&
      correlation[best + 1] > -1.5) {
    const double a = correlation[best - 1], b = correlation[best],
                 c = correlation[best + 1];
    const double denominator = a - 2 * b + c;
    if (denominator < 0.0) offset += 0.5 * (a - c) / denominator * kCoarseStep;
  }
  estimate->coarse_s = offset;
  estimate->correlation = correlation[best];
  return true;
}

}  // namespace

double OffsetObjective(const PoseStream& robot, const PoseStream& camera,
                       const std::vector<size_t>& rows,
                       const ClockOffsetOptions& options, double offset) {
  const double kInf = std::numeric_limits<double>::infinity();
  std::vector<Rigid3d> a, b;
  a.reserve(rows.size());
  b.reserve(rows.size());
  for (size_t j : rows) {
    Rigid3d base_from_flange;
    if (!Interpolate(robot, camera.t[j] + offset, options.max_gap_s,
                     &base_from_flange)) {
      return kInf;
    }
    a.push_back(AxybA(options.setup, base_from_flange));
    b.push_back(AxybB(camera.pose[j]));
  }
  Rigid3d x, y;
  ClosedFormOptions solver;
  ClosedFormSummary summary;
  if (!SolveAxyb(a, b, solver, &x, &y, &summary)) return kInf;
  double rotation = 0.0, translation = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const Rigid3d ax = a[i] * x, yb = y * b[i];
    rotation += QuaternionLog(Eigen::Quaterniond(yb.rotation.conjugate() *
                                                 ax.rotation))
                    .squaredNorm();
    translation += (ax.translation - yb.translation).squaredNorm();
  }
  // A floor keeps noise-free data finite (the minimum is then sharp).
  const double n = double(a.size());
  const double floor = n * 1e-24;
  return 3.0 * n * (std::log(rotation + floor) + std::log(translation + floor));
}

bool EstimateClockOffset(const PoseStream& robot, const PoseStream& camera,
                         const ClockOffsetOptions& options,
                         ClockOffsetEstimate* estimate, bool* undetermined,
                         std::string* error) {
  *undetermined = false;
  *estimate = ClockOffsetEstimate();
  if (!Coarse(robot, camera, options, estimate, error)) {
    *undetermined = error->find("too little") != std::string::npos;
    return false;
  }
  // The bracket: two camera periods either side of the coarse value.
  std::vector<double> periods;
  for (size_t j = 0; j + 1 < camera.t.size(); ++j) {
    periods.push_back(camera.t[j + 1] - camera.t[j]);
  }
  const double half_width = std::max(0.02, 2.0 * Median(periods));
  const double step = half_width / 10.0;
  const double h = step / 4.0;
  const double lo = estimate->coarse_s - half_width;
  const double hi = estimate->coarse_s + half_width;
  std::vector<size_t> rows;
  for (size_t j = 0; j < camera.t.size(); ++j) {
    if (Covers(robot, camera.t[j] + lo - h, camera.t[j] + hi + h,
               options.max_gap_s)) {
      rows.push_back(j);
    }
  }
  rows = Thin(rows, kMaxRefined);
  if (rows.size() < 10) {
    *error = "fewer than 10 camera samples lie inside the robot stream "
             "(within " + Ms(half_width) + " of the coarse offset " +
             Ms(estimate->coarse_s) + ")";
    return false;
  }
  estimate->poses_used = int(rows.size());
  auto objective = [&](double offset) {
    return OffsetObjective(robot, camera, rows, options, offset);
  };
  int best = 0;
  double best_value = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 20; ++k) {
    const double value = objective(lo + k * step);
    if (value < best_value) best_value = value, best = k;
  }
  if (!std::isfinite(best_value)) {
    *undetermined = true;
    *error = "the closed form cannot solve on the paired poses (degenerate "
             "motion or inconsistent pose directions: check --camera_pose "
             "and --robot_pose)";
    return false;
  }
  // Golden section on the grid cell pair around the best node.
  double a = lo + std::max(0, best - 1) * step;
  double b = lo + std::min(20, best + 1) * step;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = objective(c), fd = objective(d);
  for (int i = 0; i < 40 && b - a > 1e-7; ++i) {
    if (fc < fd) {
      b = d, d = c, fd = fc;
      c = b - g * (b - a), fc = objective(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + g * (b - a), fd = objective(d);
    }
  }
  const double offset = 0.5 * (a + b);
  if (best == 0 || best == 20) {
    *undetermined = true;
    *error = "the hand-eye residual is smallest at the edge of the search " +
             Ms(lo) + " .. " + Ms(hi) + " around the angular-speed estimate " +
             "(correlation " + std::to_string(estimate->correlation) +
             "): the streams do not determine the clock offset (give "
             "--time_offset_s)";
    return false;
  }
  const double f0 = objective(offset);
  const double curvature =
      (objective(offset + h) + objective(offset - h) - 2.0 * f0) / (h * h);
  if (!(curvature > 0.0) || !std::isfinite(curvature)) {
    *undetermined = true;
    *error = "the hand-eye residual does not change with the clock offset "
             "(too little motion to determine it; give --time_offset_s)";
    return false;
  }
  estimate->value_s = offset;
  estimate->std_s = std::sqrt(2.0 / curvature);
  return true;
}

}  // namespace internal
}  // namespace handeye
