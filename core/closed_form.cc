#include "core/closed_form.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <Eigen/SVD>
#include <glog/logging.h>

#include "core/internal/closed_form_internal.h"
#include "core/rotation.h"

namespace handeye {
namespace {

std::string FormatDouble(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

// "[0.00, 0.71, -0.71]": 2 decimals, no "-0.00".
std::string FormatAxis(const Eigen::Vector3d& axis) {
  std::string out = "[";
  for (int k = 0; k < 3; ++k) {
    const double c = std::abs(axis[k]) < 0.005 ? 0.0 : axis[k];
    if (k > 0) out += ", ";
    out += FormatDouble("%.2f", c);
  }
  return out + "]";
}

// The axis v with R_Bi v = u for every i: the top right singular vector of
// sum R_Bi (core/CLOSED_FORM.md §6.1), in B's source frame. Sign fixed so that the
// largest component is positive.
Eigen::Vector3d CommonAxis(const internal::AxybInput& problem) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const Eigen::Matrix3d& r : problem.rotation_b) sum += r;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullV);
  Eigen::Vector3d axis = svd.matrixV().col(0);
  Eigen::Index largest = 0;
  axis.cwiseAbs().maxCoeff(&largest);
  if (axis[largest] < 0.0) axis = -axis;
  return axis;
}

// A gap (s1 - s_k) judged like the degeneracy test of core/CLOSED_FORM.md §6.4 items
// 2-3.
bool GapIsDegenerate(double gap,
                     double noise,
                     int n,
                     const ClosedFormOptions& options) {
  const double g = gap / n;
  const double rho =
      noise > 0.0 ? gap / noise : std::numeric_limits<double>::infinity();
  return g < options.exact_degenerate_gap || rho < options.degenerate_rho;
}

// The translation limit of ClosedFormOptions::check_translation.
double TranslationLimit(const internal::AxybInput& problem, const Rigid3d& x,
                        const ClosedFormSummary& summary,
                        const ClosedFormOptions& options) {
  const int n = problem.NumPoses();
  Eigen::Vector3d mean_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_b = Eigen::Vector3d::Zero();
  double b_norm2 = 0.0;
  for (int i = 0; i < n; ++i) {
    mean_a += problem.translation_a[i];
    mean_b += problem.translation_b[i];
    b_norm2 += problem.translation_b[i].squaredNorm();
  }
  mean_a /= n;
  mean_b /= n;
  double spread2 = 0.0;
  for (int i = 0; i < n; ++i) {
    spread2 += (problem.translation_a[i] - mean_a).squaredNorm() +
               (problem.translation_b[i] - mean_b).squaredNorm();
  }
  const double spread = std::sqrt(spread2 / n);
  const double lever =
      std::sqrt(x.translation.squaredNorm() + b_norm2 / n);
  const double phi = std::max(summary.rotation_noise_rms,
                              options.expected_rotation_noise);
  return std::max(
      5.0 * std::hypot(options.expected_translation_noise, phi * lever),
      options.inconsistent_translation_fraction * spread);
}

// Rotations about one axis with translations across it: the one-axis
// solution (core/closed_form_one_axis.cc), status kUnderdetermined. False
// when the translations do not decide the turn about the axis either.
bool SolveOneAxisCase(const internal::AxybInput& problem,
                      const ClosedFormOptions& options, Rigid3d* x,
                      Rigid3d* y, ClosedFormSummary* summary) {
  Rigid3d xs, ys;
  Eigen::Matrix<double, 6, 1> null;
  if (!internal::SolveOneAxis(problem, options.one_axis_hold_y,
                              options.degenerate_rho * options.degenerate_rho,
                              &xs, &ys, &null)) {
    return false;
  }
  internal::PoseResiduals(problem, xs, ys, &summary->mean_rotation_residual,
                          &summary->mean_translation_residual);
  if (options.check_translation &&
      !(summary->mean_translation_residual <=
        TranslationLimit(problem, xs, *summary, options))) {
    return false;
  }
  summary->status = ClosedFormStatus::kUnderdetermined;
  summary->undetermined_translation = null;
  const int held = options.one_axis_hold_y ? 3 : 0;
  // Sign: the held unknown's largest component positive.
  Eigen::Index largest = 0;
  null.segment<3>(held).cwiseAbs().maxCoeff(&largest);
  if (null[held + largest] < 0.0) summary->undetermined_translation *= -1.0;
  summary->message =
      "underdetermined: all relative rotations are about one axis " +
      FormatAxis(summary->undetermined_axis) +
      " (in the source frame of B_i); the translations of X and Y along it "
      "are not determined: " +
      std::string(options.one_axis_hold_y ? "Y" : "X") +
      "'s component along it is set to 0";
  *x = xs;
  *y = ys;
  return true;
}

// 1. Consistency: an inverted A_i or B_i gives phi_rms ~ 25 degrees. Pure
// translation and parallel axes without noise have phi_rms ~ 0 and fall
// through to the degeneracy tests. False (kInconsistent) above the limit.
bool RotationsConsistent(const ClosedFormOptions& options,
                         ClosedFormSummary* summary) {
  const double inconsistent_limit = std::max(
      5.0 * options.expected_rotation_noise, options.inconsistent_rotation_rms);
  if (!(summary->rotation_noise_rms <= inconsistent_limit)) {
    summary->status = ClosedFormStatus::kInconsistent;
    summary->message =
        "inconsistent: the rotation residual phi_rms = " +
        FormatDouble("%.2f", summary->rotation_noise_rms * kRadToDeg) +
        " deg is far above the expected noise (limit " +
        FormatDouble("%.2f", inconsistent_limit * kRadToDeg) +
        " deg): the poses do not follow one convention (an inverted robot "
        "or camera pose, the other setup), are paired in different orders, "
        "or include outliers";
    return false;
  }
  return true;
}

// 2-3. The rotation gap is degenerate (exactly, or under noise): pure
// translation is refused; rotations about one common axis are solved by
// the one-axis closed form when it can (true), else refused naming the
// axis.
bool SolveOrRefuseDegenerate(const internal::AxybInput& problem,
                             const ClosedFormOptions& options, double noise,
                             int n, Rigid3d* x, Rigid3d* y,
                             ClosedFormSummary* summary) {
  const Eigen::Vector4d& s = summary->singular_values;
  summary->status = ClosedFormStatus::kDegenerate;
  // Pure translation: sv(C_r) = {n, n, n, n}, so s3 collapses onto s1 too.
  if (GapIsDegenerate(s[0] - s[2], noise, n, options)) {
    summary->message =
        "degenerate: the rotation is undetermined: all poses have the same "
        "orientation; add rotations about two different axes";
  } else {
    summary->undetermined_axis = CommonAxis(problem);
    if (SolveOneAxisCase(problem, options, x, y, summary)) return true;
    summary->status = ClosedFormStatus::kDegenerate;
    summary->message =
        "degenerate: all relative rotations are about one common axis; "
        "rotation about and translation along axis " +
        FormatAxis(summary->undetermined_axis) +
        " undetermined; add rotations about an axis perpendicular to it "
        "(the axis is in the source frame of B_i: the camera for "
        "eye_in_hand)";
  }
  return false;
}

// False (kDegenerate) when the linear solve gave non-finite transforms.
bool SolutionIsFinite(const Rigid3d& x, const Rigid3d& y,
                      const ClosedFormOptions& options,
                      ClosedFormSummary* summary) {
  if (!x.rotation.coeffs().allFinite() || !x.translation.allFinite() ||
      !y.rotation.coeffs().allFinite() || !y.translation.allFinite()) {
    summary->status = ClosedFormStatus::kDegenerate;
    summary->message =
        "degenerate: the linear system of the " +
        std::string(ClosedFormMethodName(options.method)) +
        " solver is rank deficient; add rotations about different axes";
    return false;
  }
  return true;
}

// Translation consistency (ClosedFormOptions::check_translation): false
// (kInconsistent) when the mean translation residual is above what the
// rotation residual explains.
bool TranslationsConsistent(const internal::AxybInput& problem,
                            const Rigid3d& x, const ClosedFormOptions& options,
                            ClosedFormSummary* summary) {
  if (!options.check_translation) return true;
  const double limit = TranslationLimit(problem, x, *summary, options);
  if (!(summary->mean_translation_residual <= limit)) {
    summary->status = ClosedFormStatus::kInconsistent;
    summary->message =
        "inconsistent: the translation residual " +
        FormatDouble("%.4g", summary->mean_translation_residual) +
        " (input length unit) is far above what the rotation residual "
        "explains (limit " +
        FormatDouble("%.4g", limit) +
        "): the rotations agree but the lengths do not (a length unit, "
        "an inverted pose, the other setup, mispaired poses)";
    return false;
  }
  return true;
}

// 4. Weak excitation: solved, but the user should know (kWeak); else kOk.
void GradeExcitation(const ClosedFormOptions& options,
                     ClosedFormSummary* summary) {
  if (summary->rho < options.weak_rho || summary->gap < options.weak_gap) {
    summary->status = ClosedFormStatus::kWeak;
    std::ostringstream out;
    out << "weak: the rotations are weakly excited (gap g = "
        << FormatDouble("%.3g", summary->gap)
        << ", noise-relative gap rho = " << FormatDouble("%.3g", summary->rho)
        << "); expected rotation error about "
        << FormatDouble("%.2g", summary->predicted_rotation_error * kRadToDeg)
        << " deg. Spread the poses over a wider range of orientations "
           "(tens of degrees about at least two different axes)";
    summary->message = out.str();
  } else {
    summary->status = ClosedFormStatus::kOk;
  }
}

}  // namespace

const char* ClosedFormMethodName(ClosedFormMethod method) {
  switch (method) {
    case ClosedFormMethod::kDqTwoStep:
      return "dq_two_step";
    case ClosedFormMethod::kQuatTwoStep:
      return "quat_two_step";
    case ClosedFormMethod::kDqOneStep:
      return "dq_one_step";
    case ClosedFormMethod::kLi:
      return "li";
    case ClosedFormMethod::kShah:
      return "shah";
  }
  return "unknown";
}

bool ParseClosedFormMethod(const std::string& name, ClosedFormMethod* method) {
  CHECK(method != nullptr);
  for (const ClosedFormMethod m : AllClosedFormMethods()) {
    if (name == ClosedFormMethodName(m)) {
      *method = m;
      return true;
    }
  }
  return false;
}

std::vector<ClosedFormMethod> AllClosedFormMethods() {
  return {ClosedFormMethod::kDqTwoStep,
          ClosedFormMethod::kQuatTwoStep,
          ClosedFormMethod::kDqOneStep,
          ClosedFormMethod::kLi,
          ClosedFormMethod::kShah};
}

const char* ClosedFormStatusName(ClosedFormStatus status) {
  switch (status) {
    case ClosedFormStatus::kOk:
      return "ok";
    case ClosedFormStatus::kWeak:
      return "weak";
    case ClosedFormStatus::kDegenerate:
      return "degenerate";
    case ClosedFormStatus::kInconsistent:
      return "inconsistent";
    case ClosedFormStatus::kUnderdetermined:
      return "underdetermined";
  }
  return "unknown";
}

bool ClosedFormOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  bool known_method = false;
  for (const ClosedFormMethod m : AllClosedFormMethods()) {
    if (m == method) known_method = true;
  }
  if (!known_method) return fail("unknown closed-form method");
  if (dual_shift != DualShift::kSigma1Squared &&
      dual_shift != DualShift::kNSquared) {
    return fail("unknown dual_shift");
  }
  if (!std::isfinite(expected_rotation_noise) || expected_rotation_noise < 0) {
    return fail("expected_rotation_noise must be finite and >= 0");
  }
  if (!std::isfinite(expected_translation_noise) ||
      expected_translation_noise < 0) {
    return fail("expected_translation_noise must be finite and >= 0");
  }
  if (!std::isfinite(inconsistent_translation_fraction) ||
      inconsistent_translation_fraction < 0) {
    return fail("inconsistent_translation_fraction must be finite and >= 0");
  }
  const struct {
    const char* name;
    double value;
  } positive[] = {{"inconsistent_rotation_rms", inconsistent_rotation_rms},
                  {"exact_degenerate_gap", exact_degenerate_gap},
                  {"degenerate_rho", degenerate_rho},
                  {"weak_rho", weak_rho},
                  {"weak_gap", weak_gap}};
  for (const auto& p : positive) {
    if (!std::isfinite(p.value) || p.value <= 0.0) {
      return fail(std::string(p.name) + " must be finite and > 0");
    }
  }
  if (weak_rho < degenerate_rho) {
    return fail("weak_rho must be >= degenerate_rho");
  }
  if (weak_gap < exact_degenerate_gap) {
    return fail("weak_gap must be >= exact_degenerate_gap");
  }
  return true;
}

bool SolveAxyb(const std::vector<Rigid3d>& a,
               const std::vector<Rigid3d>& b,
               const ClosedFormOptions& options,
               Rigid3d* x,
               Rigid3d* y,
               ClosedFormSummary* summary) {
  CHECK_EQ(a.size(), b.size()) << "A_i and B_i must be paired";
  CHECK(x != nullptr && y != nullptr && summary != nullptr);
  std::string options_error;
  CHECK(options.IsValid(&options_error)) << options_error;

  *summary = ClosedFormSummary();
  summary->method = options.method;
  const int n = static_cast<int>(a.size());
  summary->num_poses = n;

  if (n < 3) {
    summary->status = ClosedFormStatus::kDegenerate;
    summary->message = "degenerate: only " + std::to_string(n) +
                       " pose(s) given; at least 3 poses with non-parallel "
                       "rotation axes are needed";
    return false;
  }

  internal::AxybInput problem;
  std::string error;
  if (!internal::PrepareAxybInput(a, b, &problem, &error)) {
    summary->status = ClosedFormStatus::kInconsistent;
    summary->message = "inconsistent: " + error;
    return false;
  }
  internal::AlignSigns(problem.dq_b, &problem.dq_a);
  // Diagnostics of core/CLOSED_FORM.md §6.2 for every method, so the Kronecker
  // methods refuse degenerate motion as well.
  internal::ComputeClosedFormDiagnostics(
      internal::RealSum(problem), n, summary);
  const Eigen::Vector4d& s = summary->singular_values;
  const double noise = std::max(0.0, n - s[0]);
  if (!RotationsConsistent(options, summary)) return false;
  // Exact degeneracy (g < 1e-9) or degenerate under noise (rho < 10).
  if (GapIsDegenerate(s[0] - s[1], noise, n, options)) {
    return SolveOrRefuseDegenerate(problem, options, noise, n, x, y, summary);
  }
  Rigid3d x_solution, y_solution;
  internal::SolveUnchecked(problem, options, &x_solution, &y_solution);
  if (!SolutionIsFinite(x_solution, y_solution, options, summary)) {
    return false;
  }
  internal::PoseResiduals(problem,
                          x_solution,
                          y_solution,
                          &summary->mean_rotation_residual,
                          &summary->mean_translation_residual);
  if (!TranslationsConsistent(problem, x_solution, options, summary)) {
    return false;
  }
  GradeExcitation(options, summary);
  *x = x_solution;
  *y = y_solution;
  return true;
}

}  // namespace handeye
