// Helpers of the closed-form tests: random AX = YB problems with a known
// truth, noise, every method's options.
#ifndef HANDEYE_TESTS_CORE_CLOSED_FORM_TEST_UTIL_H_
#define HANDEYE_TESTS_CORE_CLOSED_FORM_TEST_UTIL_H_

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/closed_form.h"
#include "core/rotation.h"
#include "tests/test_util.h"

namespace handeye {
namespace testing {

inline constexpr double kClosedFormDeg = M_PI / 180.0;

struct Problem {
  Rigid3d x, y;  // truth
  std::vector<Rigid3d> a, b;
};

// The setup of core/CLOSED_FORM.md §7, in metres: A_i = base_from_flange with
// rotations R0 Exp(w) (w in a ball of `spread` rad, or uniformly random when
// spread <= 0), B_i = Y^-1 A_i X.
inline Problem MakeProblem(int n, double spread) {
  Problem p;
  p.x =
      Rigid3d::FromRotationTranslation(RandomRotation(), GaussianVector(0.08));
  p.y = Rigid3d::FromRotationTranslation(
      RandomRotation(), Eigen::Vector3d(0.7, 0.0, 0.0) + GaussianVector(0.15));
  const Eigen::Matrix3d r0 = RandomRotation();
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d r =
        spread > 0.0 ? Eigen::Matrix3d(r0 * RandomRotationInBall(spread))
                     : RandomRotation();
    const Eigen::Vector3d t =
        Eigen::Vector3d(0.5, 0.0, 0.4) + Eigen::Vector3d(Uniform(-0.2, 0.2),
                                                         Uniform(-0.2, 0.2),
                                                         Uniform(-0.2, 0.2));
    p.a.push_back(Rigid3d::FromRotationTranslation(r, t));
    p.b.push_back(p.y.Inverse() * p.a.back() * p.x);
  }
  return p;
}

inline Rigid3d Perturb(const Rigid3d& t,
                double rotation_sigma,
                double translation_sigma) {
  return Rigid3d::FromRotationTranslation(
      t.RotationMatrix() * ExpSO3(GaussianVector(rotation_sigma)),
      t.translation + GaussianVector(translation_sigma));
}

inline void AddNoise(double rotation_sigma, double translation_sigma, Problem* p) {
  for (size_t i = 0; i < p->a.size(); ++i) {
    p->a[i] = Perturb(p->a[i], rotation_sigma, translation_sigma);
    p->b[i] = Perturb(p->b[i], rotation_sigma, translation_sigma);
  }
}

inline ClosedFormOptions Options(ClosedFormMethod method,
                          ClosedFormOptions::DualShift shift =
                              ClosedFormOptions::DualShift::kSigma1Squared) {
  ClosedFormOptions options;
  options.method = method;
  options.dual_shift = shift;
  return options;
}

// Every method, with both dual shifts of the DQ two-step.
inline std::vector<ClosedFormOptions> AllOptions() {
  std::vector<ClosedFormOptions> all;
  for (const ClosedFormMethod m : AllClosedFormMethods()) {
    all.push_back(Options(m));
  }
  all.push_back(Options(ClosedFormMethod::kDqTwoStep,
                        ClosedFormOptions::DualShift::kNSquared));
  return all;
}

inline std::string Describe(const ClosedFormOptions& options) {
  std::string name = ClosedFormMethodName(options.method);
  if (options.method == ClosedFormMethod::kDqTwoStep &&
      options.dual_shift == ClosedFormOptions::DualShift::kNSquared) {
    name += " (mu = n^2)";
  }
  return name;
}

inline Rigid3d Scaled(const Rigid3d& t, double scale) {
  return Rigid3d(t.rotation, scale * t.translation);
}

// Translation error relative to the translation's size (>= 1 unit).
inline double RelativeError(const Eigen::Vector3d& actual,
                     const Eigen::Vector3d& expected) {
  return (actual - expected).norm() / std::max(1.0, expected.norm());
}

// --- Names and options -----------------------------------------------------
}  // namespace testing
}  // namespace handeye

#endif  // HANDEYE_TESTS_CORE_CLOSED_FORM_TEST_UTIL_H_
