// The closed forms' refusals (core/closed_form.h) at their thresholds:
// sweeps of the noise or of the motion that put the statistic each test
// reads (phi_rms, rho, the gap, the translation residual) on both sides of
// its limit and of the limit's double and half; every run must decide as
// the documented limit says, written out here (not read from
// ClosedFormOptions):
//   inconsistent rotation: phi_rms > max(5 expected, 5 deg);
//   degenerate: rho < 10; weak: rho < 1000 or gap < 5e-3;
//   inconsistent translation: mean residual > 0.05 L (exact rotations, so
//   the phi * lever term is negligible), L the RMS spread of the A and B
//   translations.
// The sweeps must reach each interval (checked).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/closed_form.h"
#include "core/rotation.h"
#include "tests/core/closed_form_test_util.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::GaussianVector;
using testing::MakeProblem;
using testing::Problem;
using testing::RandomRotation;
using testing::Uniform;

constexpr double kDeg = M_PI / 180.0;

// Counts of runs with a statistic in (limit / 2, limit] and (limit, 2
// limit], and the check that both are reached.
struct Coverage {
  int below = 0, above = 0;
  void Add(double value, double limit) {
    below += value > 0.5 * limit && value <= limit;
    above += value > limit && value <= 2.0 * limit;
  }
  void Expect(const std::string& what) const {
    EXPECT_GE(below, 1) << what << ": no run in (limit / 2, limit]";
    EXPECT_GE(above, 1) << what << ": no run in (limit, 2 limit]";
  }
};

bool Near(double value, double limit) {
  return std::abs(value - limit) < 1e-6 * limit;
}

void Solve(const Problem& p, const ClosedFormOptions& options,
           ClosedFormSummary* summary) {
  Rigid3d x, y;
  SolveAxyb(p.a, p.b, options, &x, &y, summary);
}

// Rotation noise swept from 0.5 to 6 deg per axis on A and B: phi_rms from
// about 1 to 12 deg. With an expected noise of 1.5 deg the limit is 7.5.
TEST(ClosedFormDecisionTest, RotationInconsistencyAtItsLimit) {
  for (const double expected_deg : {0.0, 1.5}) {
    const double limit = std::max(5.0 * expected_deg, 5.0) * kDeg;
    ClosedFormOptions options;
    options.expected_rotation_noise = expected_deg * kDeg;
    options.check_translation = false;
    Coverage coverage;
    for (int t = 0; t < 60; ++t) {
      Problem p = MakeProblem(12, 0.0);
      testing::AddNoise((0.5 + 5.5 * t / 59.0) * kDeg, 0.0, &p);
      ClosedFormSummary s;
      Solve(p, options, &s);
      const double phi = s.rotation_noise_rms;
      if (Near(phi, limit)) continue;
      EXPECT_EQ(s.status == ClosedFormStatus::kInconsistent, phi > limit)
          << "phi_rms " << phi / kDeg << " deg, limit " << limit / kDeg
          << ": " << s.message;
      coverage.Add(phi, limit);
    }
    coverage.Expect("phi_rms, expected " + std::to_string(expected_deg));
  }
}

// Relative motions about one axis z plus an off-axis tilt epsilon (swept
// log-uniformly), with small rotation noise: rho = (s1 - s2) / (n - s1)
// from below 1 to above 10^4.
Problem TiltedProblem(int n, double epsilon, double noise) {
  Problem p = MakeProblem(n, 40.0 * kDeg);
  const Eigen::Matrix3d r0 = RandomRotation();
  const Eigen::Vector3d w = p.x.RotationMatrix() * Eigen::Vector3d::UnitZ();
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d tilt = GaussianVector(1.0);
    tilt -= tilt.dot(w) * w;
    p.a[i].rotation = Eigen::Quaterniond(Eigen::Matrix3d(
        r0 * ExpSO3(w * Uniform(-1.5, 1.5)) *
        ExpSO3(epsilon * tilt.normalized() * Uniform(0.5, 1.0))));
    p.b[i] = p.y.Inverse() * p.a[i] * p.x;
  }
  testing::AddNoise(noise, 0.0, &p);
  return p;
}

TEST(ClosedFormDecisionTest, DegenerateAndWeakAtTheirLimits) {
  ClosedFormOptions options;
  options.check_translation = false;
  Coverage degenerate, weak_rho, weak_gap;
  // Rotation noise 0.2 deg, tilts 0.002 .. 0.6 rad: rho decides (from 1 to
  // 10^4); 2e-4 deg, tilts 0.02 .. 0.3 rad: rho is above 10^4 and the gap
  // decides weak.
  struct Sweep {
    double noise_deg, epsilon_lo, decades;
  };
  for (const Sweep& sweep : {Sweep{0.2, 0.002, 2.5}, Sweep{2e-4, 0.02, 1.2}}) {
    const double noise_deg = sweep.noise_deg;
    for (int t = 0; t < 120; ++t) {
      const double epsilon =
          sweep.epsilon_lo * std::pow(10.0, sweep.decades * t / 119.0);
      const Problem p = TiltedProblem(10, epsilon, noise_deg * kDeg);
      ClosedFormSummary s;
      Solve(p, options, &s);
      SCOPED_TRACE("rho " + std::to_string(s.rho) + ", gap " +
                   std::to_string(s.gap) + ": " + s.message);
      if (Near(s.rho, 10.0) || Near(s.rho, 1000.0) || Near(s.gap, 5e-3)) {
        continue;
      }
      ASSERT_NE(s.status, ClosedFormStatus::kInconsistent);
      // Below the limit the rotations share one axis: refused as degenerate,
      // or, with the flange moving across the axis, solved with the
      // translation along it named as undetermined.
      const bool is_degenerate = s.rho < 10.0;
      EXPECT_EQ(s.status == ClosedFormStatus::kDegenerate ||
                    s.status == ClosedFormStatus::kUnderdetermined,
                is_degenerate);
      if (is_degenerate) {
        degenerate.Add(s.rho, 10.0);
        continue;
      }
      EXPECT_EQ(s.status == ClosedFormStatus::kWeak,
                s.rho < 1000.0 || s.gap < 5e-3);
      degenerate.Add(s.rho, 10.0);
      if (s.gap >= 5e-3) weak_rho.Add(s.rho, 1000.0);
      if (s.rho >= 2000.0) weak_gap.Add(s.gap, 5e-3);
    }
  }
  degenerate.Expect("rho (degenerate)");
  weak_rho.Expect("rho (weak)");
  weak_gap.Expect("gap (weak)");
}

// Exact rotations, translation noise on B swept: the mean translation
// residual against 0.05 L.
TEST(ClosedFormDecisionTest, TranslationInconsistencyAtItsLimit) {
  Coverage coverage;
  for (int t = 0; t < 60; ++t) {
    Problem p = MakeProblem(12, 0.0);
    const double sigma = 0.002 * std::pow(10.0, 1.5 * t / 59.0);  // m
    for (Rigid3d& b : p.b) b.translation += GaussianVector(sigma);
    Eigen::Vector3d mean_a = Eigen::Vector3d::Zero();
    Eigen::Vector3d mean_b = Eigen::Vector3d::Zero();
    const int n = static_cast<int>(p.a.size());
    for (int i = 0; i < n; ++i) {
      mean_a += p.a[i].translation / n;
      mean_b += p.b[i].translation / n;
    }
    double spread2 = 0.0;
    for (int i = 0; i < n; ++i) {
      spread2 += (p.a[i].translation - mean_a).squaredNorm() +
                 (p.b[i].translation - mean_b).squaredNorm();
    }
    const double limit = 0.05 * std::sqrt(spread2 / n);
    ClosedFormSummary s;
    Solve(p, ClosedFormOptions(), &s);
    const double r = s.mean_translation_residual;
    ASSERT_LT(s.rotation_noise_rms, 1e-6);
    if (Near(r, limit)) continue;
    EXPECT_EQ(s.status == ClosedFormStatus::kInconsistent, r > limit)
        << "residual " << r << ", limit " << limit << ": " << s.message;
    coverage.Add(r, limit);
  }
  coverage.Expect("translation residual");
}

}  // namespace
}  // namespace handeye
