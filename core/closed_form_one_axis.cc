// The closed form for rotations about one common axis (a SCARA, a
// palletiser): A_i X = Y B_i then determines everything but one
// translation, the shift of X and Y together along the axis
// (core/closed_form.h, ClosedFormStatus::kUnderdetermined).
//
// Rotation: C_r has two equal top singular values; every unit q_X in the
// span of its top two right singular vectors, q_X(phi) = cos(phi) v1 +
// sin(phi) v2, with q_Y = C_r q_X / |C_r q_X|, satisfies the rotation
// equations. The angle phi (a turn of both unknowns about the axis) is what
// the translations decide: for each phi the 3n x 6 system [R_Ai, -I]
// [t_X; t_Y] = R_Y t_Bi - t_Ai (rank 5: its null vector is the undetermined
// translation) is solved in least squares, and phi minimises its residual
// (a grid over [0, pi), then golden-section search in the best cell).
// Translation: the least-squares solution with the held unknown's component
// along the null direction set to zero.
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/SVD>
#include <glog/logging.h>

#include "core/internal/closed_form_internal.h"

namespace handeye {
namespace internal {

namespace {

constexpr int kGridSteps = 360;
constexpr int kGoldenSteps = 60;

struct OneAxisTrial {
  double cost = std::numeric_limits<double>::infinity();
  Eigen::Quaterniond qx, qy;
  Eigen::Matrix<double, 6, 1> t;     // [t_X; t_Y], minimum norm
  Eigen::Matrix<double, 6, 1> null;  // unit null vector of the system
};

OneAxisTrial Evaluate(const AxybInput& problem, const Eigen::Matrix4d& cr,
                      const Eigen::Vector4d& v1, const Eigen::Vector4d& v2,
                      double phi) {
  OneAxisTrial trial;
  const Eigen::Vector4d qx = std::cos(phi) * v1 + std::sin(phi) * v2;
  const Eigen::Vector4d qy = (cr * qx).normalized();
  trial.qx = WxyzToQuaternion(qx).normalized();
  trial.qy = WxyzToQuaternion(qy).normalized();
  const Eigen::Matrix3d ry = trial.qy.toRotationMatrix();
  Eigen::MatrixXd lhs;
  Eigen::VectorXd rhs;
  TranslationSystem(problem, ry, &lhs, &rhs);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(
      lhs, Eigen::ComputeThinU | Eigen::ComputeThinV);
  // Rank 5: drop the smallest singular value (the null direction).
  const Eigen::VectorXd s = svd.singularValues();
  const Eigen::VectorXd projected = svd.matrixU().transpose() * rhs;
  trial.t.setZero();
  for (int k = 0; k < 5; ++k) {
    trial.t += svd.matrixV().col(k) * (projected[k] / s[k]);
  }
  trial.null = svd.matrixV().col(5);
  trial.cost = (lhs * trial.t - rhs).squaredNorm();
  return trial;
}

}  // namespace

bool SolveOneAxis(const AxybInput& problem, bool hold_y, double min_rise,
                  Rigid3d* x, Rigid3d* y,
                  Eigen::Matrix<double, 6, 1>* null_direction) {
  CHECK(x != nullptr && y != nullptr && null_direction != nullptr);
  const Eigen::Matrix4d cr = RealSum(problem);
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(cr, Eigen::ComputeFullV);
  const Eigen::Vector4d v1 = svd.matrixV().col(0);
  const Eigen::Vector4d v2 = svd.matrixV().col(1);
  const double step = M_PI / kGridSteps;
  int best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  double worst_cost = 0.0;
  for (int k = 0; k < kGridSteps; ++k) {
    const double cost = Evaluate(problem, cr, v1, v2, k * step).cost;
    if (cost < best_cost) {
      best_cost = cost;
      best = k;
    }
    worst_cost = std::max(worst_cost, cost);
  }
  // Golden-section search in the cells either side of the best point.
  double lo = (best - 1) * step, hi = (best + 1) * step;
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int k = 0; k < kGoldenSteps; ++k) {
    const double a = hi - golden * (hi - lo), b = lo + golden * (hi - lo);
    if (Evaluate(problem, cr, v1, v2, a).cost <
        Evaluate(problem, cr, v1, v2, b).cost) {
      hi = b;
    } else {
      lo = a;
    }
  }
  OneAxisTrial trial = Evaluate(problem, cr, v1, v2, 0.5 * (lo + hi));
  // What the translations say about phi: the rise of the residual over the
  // whole turn must exceed min_rise times the residual per degree of
  // freedom, and round-off (1e-12 of the translations' spread): else the
  // translations do not vary across the axis and phi is undetermined.
  const int n = problem.NumPoses();
  const int dof = std::max(1, 3 * n - 6);
  Eigen::Vector3d mean_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_b = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    mean_a += problem.translation_a[i] / n;
    mean_b += problem.translation_b[i] / n;
  }
  // The translations' own scale: their spread plus their size.
  double spread2 = 0.0;
  for (int i = 0; i < n; ++i) {
    spread2 += (problem.translation_a[i] - mean_a).squaredNorm() +
               (problem.translation_b[i] - mean_b).squaredNorm() +
               problem.translation_a[i].squaredNorm() +
               problem.translation_b[i].squaredNorm();
  }
  const double rise = worst_cost - trial.cost;
  if (!std::isfinite(rise) || !(rise > 1e-12 * spread2) ||
      !(rise > min_rise * trial.cost / dof)) {
    return false;
  }
  // The held unknown's component along the null direction set to zero.
  const int held = hold_y ? 3 : 0;
  const Eigen::Vector3d n_held = trial.null.segment<3>(held);
  if (n_held.squaredNorm() > 0.0) {
    const double alpha =
        -trial.t.segment<3>(held).dot(n_held) / n_held.squaredNorm();
    trial.t += alpha * trial.null;
  }
  *x = Rigid3d(trial.qx, trial.t.head<3>());
  *y = Rigid3d(trial.qy, trial.t.tail<3>());
  *null_direction = trial.null;
  return x->translation.allFinite() && y->translation.allFinite() &&
         x->rotation.coeffs().allFinite() && y->rotation.coeffs().allFinite();
}

}  // namespace internal
}  // namespace handeye
