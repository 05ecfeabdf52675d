#include "core/internal/closed_form_internal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <glog/logging.h>

#include "core/rotation.h"

namespace handeye {
namespace internal {
namespace {

// kron(a, b) for 3x3 factors.
Eigen::Matrix<double, 9, 9> Kron(const Eigen::Matrix3d& a,
                                 const Eigen::Matrix3d& b) {
  Eigen::Matrix<double, 9, 9> k;
  for (Eigen::Index r = 0; r < 3; ++r) {
    for (Eigen::Index c = 0; c < 3; ++c) {
      k.block<3, 3>(3 * r, 3 * c) = a(r, c) * b;
    }
  }
  return k;
}

// A 9-vector read as a 3x3 matrix, column-major (vec^-1).
Eigen::Matrix3d Unvec(const Eigen::Matrix<double, 9, 1>& v) {
  return Eigen::Map<const Eigen::Matrix3d>(v.data());
}

bool AllFinite(const Rigid3d& t) {
  return t.rotation.coeffs().allFinite() && t.translation.allFinite();
}

}  // namespace

bool PrepareAxybInput(const std::vector<Rigid3d>& a,
                      const std::vector<Rigid3d>& b,
                      AxybInput* problem,
                      std::string* error) {
  CHECK_EQ(a.size(), b.size());
  CHECK(problem != nullptr);
  *problem = AxybInput();
  const int n = static_cast<int>(a.size());
  for (int i = 0; i < n; ++i) {
    for (int side = 0; side < 2; ++side) {
      const Rigid3d& pose = side == 0 ? a[i] : b[i];
      const char* name = side == 0 ? "A" : "B";
      if (!AllFinite(pose) || pose.rotation.norm() < 1e-12) {
        if (error != nullptr) {
          std::ostringstream out;
          out << "pose " << i << ": " << name
              << " has a non-finite entry or a zero rotation quaternion";
          *error = out.str();
        }
        return false;
      }
      // Robot controllers print rotations to a few decimals: take the
      // nearest exact rotation before converting (core/CLOSED_FORM.md §10).
      const Eigen::Matrix3d rotation =
          Orthonormalize(pose.rotation.normalized().toRotationMatrix());
      const Eigen::Vector4d q =
          QuaternionToWxyz(QuaternionFromMatrix(rotation));
      const Eigen::Vector4d t(0.0,
                              pose.translation.x(),
                              pose.translation.y(),
                              pose.translation.z());
      const DualQuaternion dq(q, 0.5 * QuatMultiply(t, q));
      if (side == 0) {
        problem->rotation_a.push_back(rotation);
        problem->translation_a.push_back(pose.translation);
        problem->dq_a.push_back(dq);
      } else {
        problem->rotation_b.push_back(rotation);
        problem->translation_b.push_back(pose.translation);
        problem->dq_b.push_back(dq);
      }
    }
  }
  return true;
}

Eigen::Matrix4d PoseRealMatrix(const DualQuaternion& a,
                               const DualQuaternion& b) {
  return QuatRight(b.real).transpose() * QuatLeft(a.real);
}

std::vector<int> AlignSigns(const std::vector<DualQuaternion>& dq_b,
                            std::vector<DualQuaternion>* dq_a) {
  CHECK(dq_a != nullptr);
  CHECK_EQ(dq_a->size(), dq_b.size());
  const int n = static_cast<int>(dq_b.size());
  std::vector<int> signs(n, 1);
  if (n == 0) return signs;
  std::vector<Eigen::Matrix4d> m(n);
  for (int i = 0; i < n; ++i) m[i] = PoseRealMatrix((*dq_a)[i], dq_b[i]);

  // Greedy pass: without noise tr(M_j^T M_i) = 2 + 2 cos(theta_ji) >= 0 for
  // the right sign, and the running sum only hesitates near 180 degrees.
  Eigen::Matrix4d sum = m[0];
  for (int i = 1; i < n; ++i) {
    signs[i] = sum.cwiseProduct(m[i]).sum() >= 0.0 ? 1 : -1;
    sum += signs[i] * m[i];
  }
  // Refinement against the top singular pair of the current sum. The pair
  // (u1, v1) comes out of one SVD, so the sign of u1^T M_i v1 does not depend
  // on the SVD's arbitrary sign choice. 1-2 iterations suffice; the cap only
  // guards against cycling on pathological input.
  for (int iteration = 0; iteration < 20; ++iteration) {
    const Eigen::JacobiSVD<Eigen::Matrix4d> svd(
        sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector4d u = svd.matrixU().col(0);
    const Eigen::Vector4d v = svd.matrixV().col(0);
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      const int s = u.dot(m[i] * v) >= 0.0 ? 1 : -1;
      if (s != signs[i]) changed = true;
      signs[i] = s;
    }
    if (!changed) break;
    sum.setZero();
    for (int i = 0; i < n; ++i) sum += signs[i] * m[i];
  }
  for (int i = 0; i < n; ++i) {
    if (signs[i] < 0) (*dq_a)[i] = -(*dq_a)[i];
  }
  return signs;
}

Eigen::Matrix4d RealSum(const AxybInput& problem) {
  Eigen::Matrix4d c = Eigen::Matrix4d::Zero();
  for (int i = 0; i < problem.NumPoses(); ++i) {
    c += PoseRealMatrix(problem.dq_a[i], problem.dq_b[i]);
  }
  return c;
}

Eigen::Matrix4d DualSum(const AxybInput& problem) {
  Eigen::Matrix4d c = Eigen::Matrix4d::Zero();
  for (int i = 0; i < problem.NumPoses(); ++i) {
    const DualQuaternion& a = problem.dq_a[i];
    const DualQuaternion& b = problem.dq_b[i];
    c += QuatRight(b.dual).transpose() * QuatLeft(a.real) +
         QuatRight(b.real).transpose() * QuatLeft(a.dual);
  }
  return c;
}

void SolveDqTwoStep(const AxybInput& problem,
                    ClosedFormOptions::DualShift dual_shift,
                    Rigid3d* x,
                    Rigid3d* y) {
  CHECK(x != nullptr && y != nullptr);
  const int n = problem.NumPoses();
  const Eigen::Matrix4d cr = RealSum(problem);
  const Eigen::Matrix4d cd = DualSum(problem);
  // Real part: C_r q_X = sigma_1 q_Y with the sign pair of one SVD.
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(
      cr, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector4d qx = svd.matrixV().col(0);
  const Eigen::Vector4d qy = svd.matrixU().col(0);
  const double s1 = svd.singularValues()[0];
  // mu = sigma_1^2 makes C_r C_r^T - mu I exactly rank 3 with null vector
  // q_Y (the first-order dual SVD); the paper writes n^2 (core/CLOSED_FORM.md §4.1,
  // §9.2).
  const double mu = dual_shift == ClosedFormOptions::DualShift::kSigma1Squared
                        ? s1 * s1
                        : static_cast<double>(n) * n;
  const Eigen::Matrix4d identity = Eigen::Matrix4d::Identity();

  // Eq. 31: [C_r C_r^T - mu I; q_Y^T] q'_Y = [-(C_d C_r^T + C_r C_d^T) q_Y; 0].
  Eigen::Matrix<double, 5, 4> lhs;
  Eigen::Matrix<double, 5, 1> rhs;
  lhs.topRows<4>() = cr * cr.transpose() - mu * identity;
  lhs.row(4) = qy.transpose();
  rhs.head<4>() = -(cd * cr.transpose() + cr * cd.transpose()) * qy;
  rhs(4) = 0.0;
  Eigen::Vector4d dy = lhs.colPivHouseholderQr().solve(rhs);
  // Reading (a) of core/CLOSED_FORM.md §4.1 step 5: the same system with the roles
  // of X and Y transposed.
  lhs.topRows<4>() = cr.transpose() * cr - mu * identity;
  lhs.row(4) = qx.transpose();
  rhs.head<4>() = -(cd.transpose() * cr + cr.transpose() * cd) * qx;
  Eigen::Vector4d dx = lhs.colPivHouseholderQr().solve(rhs);
  // q' <- q' - (q.q') q only touches the discarded scalar part of t.
  dx -= qx.dot(dx) * qx;
  dy -= qy.dot(dy) * qy;
  *x = DualQuaternion(qx, dx).ToRigid();
  *y = DualQuaternion(qy, dy).ToRigid();
}

void TranslationSystem(const AxybInput& problem,
                       const Eigen::Matrix3d& rotation_y, Eigen::MatrixXd* lhs,
                       Eigen::VectorXd* rhs) {
  const Eigen::Index n = problem.NumPoses();
  lhs->resize(3 * n, 6);
  rhs->resize(3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    lhs->block<3, 3>(3 * i, 0) = problem.rotation_a[i];
    lhs->block<3, 3>(3 * i, 3) = -Eigen::Matrix3d::Identity();
    rhs->segment<3>(3 * i) =
        rotation_y * problem.translation_b[i] - problem.translation_a[i];
  }
}

void SolveTranslationsLeastSquares(const AxybInput& problem,
                                   const Eigen::Matrix3d& rotation_y,
                                   Eigen::Vector3d* translation_x,
                                   Eigen::Vector3d* translation_y) {
  CHECK(translation_x != nullptr && translation_y != nullptr);
  Eigen::MatrixXd lhs;
  Eigen::VectorXd rhs;
  TranslationSystem(problem, rotation_y, &lhs, &rhs);
  const Eigen::VectorXd t = lhs.colPivHouseholderQr().solve(rhs);
  *translation_x = t.head<3>();
  *translation_y = t.tail<3>();
}

void SolveQuatTwoStep(const AxybInput& problem, Rigid3d* x, Rigid3d* y) {
  CHECK(x != nullptr && y != nullptr);
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(
      RealSum(problem), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Quaterniond qx =
      WxyzToQuaternion(svd.matrixV().col(0)).normalized();
  const Eigen::Quaterniond qy =
      WxyzToQuaternion(svd.matrixU().col(0)).normalized();
  Eigen::Vector3d tx, ty;
  SolveTranslationsLeastSquares(problem, qy.toRotationMatrix(), &tx, &ty);
  *x = Rigid3d(qx, tx);
  *y = Rigid3d(qy, ty);
}

void SolveDqOneStep(const AxybInput& problem, Rigid3d* x, Rigid3d* y) {
  CHECK(x != nullptr && y != nullptr);
  const Eigen::Index n = problem.NumPoses();
  // H (8n x 16) acting on [q_X; q_Y; q'_X; q'_Y]: the real and dual parts of
  // q_Ai q_X - q_Y q_Bi = 0.
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(8 * n, 16);
  for (Eigen::Index i = 0; i < n; ++i) {
    const DualQuaternion& a = problem.dq_a[i];
    const DualQuaternion& b = problem.dq_b[i];
    h.block<4, 4>(8 * i, 0) = QuatLeft(a.real);
    h.block<4, 4>(8 * i, 4) = -QuatRight(b.real);
    h.block<4, 4>(8 * i + 4, 0) = QuatLeft(a.dual);
    h.block<4, 4>(8 * i + 4, 4) = -QuatRight(b.dual);
    h.block<4, 4>(8 * i + 4, 8) = QuatLeft(a.real);
    h.block<4, 4>(8 * i + 4, 12) = -QuatRight(b.real);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(h, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 16, 1> v1 = svd.matrixV().col(14);
  const Eigen::Matrix<double, 16, 1> v2 = svd.matrixV().col(15);
  const Eigen::Matrix<double, 8, 1> u1 = v1.head<8>(), w1 = v1.tail<8>();
  const Eigen::Matrix<double, 8, 1> u2 = v2.head<8>(), w2 = v2.tail<8>();
  // Daniilidis eqs. 34-35: x = l1 v1 + l2 v2 with real . dual = 0, i.e.
  // a l1^2 + b l1 l2 + c l2^2 = 0. The quadratic is solved in whichever
  // ratio (l1/l2 or l2/l1) keeps the leading coefficient the larger one, so
  // the case |a| ~ 0 (v1 alone) needs no special branch.
  const double a = u1.dot(w1);
  const double b = u1.dot(w2) + u2.dot(w1);
  const double c = u2.dot(w2);
  const double disc = std::sqrt(std::max(0.0, b * b - 4.0 * a * c));
  Eigen::Vector2d candidates[2];
  if (std::abs(a) >= std::abs(c)) {
    if (a == 0.0) {  // a = b = c = 0 can only come from a zero matrix.
      candidates[0] = candidates[1] = Eigen::Vector2d(1.0, 0.0);
    } else {
      const double q = -0.5 * (b + std::copysign(disc, b));
      // Roots s = l1 / l2 of a s^2 + b s + c: q / a and c / q.
      candidates[0] = Eigen::Vector2d(q / a, 1.0);
      candidates[1] =
          q != 0.0 ? Eigen::Vector2d(c / q, 1.0) : Eigen::Vector2d(q / a, 1.0);
    }
  } else {
    const double q = -0.5 * (b + std::copysign(disc, b));
    // Roots r = l2 / l1 of c r^2 + b r + a: q / c and a / q.
    candidates[0] = Eigen::Vector2d(1.0, q / c);
    candidates[1] =
        q != 0.0 ? Eigen::Vector2d(1.0, a / q) : Eigen::Vector2d(1.0, q / c);
  }
  Eigen::Matrix2d gram;
  gram << u1.dot(u1), u1.dot(u2), u1.dot(u2), u2.dot(u2);
  // Pick the root with the larger real part per unit coefficient norm.
  Eigen::Vector2d best = candidates[0].normalized();
  double best_val = best.dot(gram * best);
  const Eigen::Vector2d other = candidates[1].normalized();
  if (other.dot(gram * other) > best_val) {
    best = other;
    best_val = other.dot(gram * other);
  }
  // |q_X|^2 + |q_Y|^2 = 2. The per-transform normalisation below makes
  // the scale irrelevant; it keeps the vector readable when debugging.
  const double scale = best_val > 0.0 ? std::sqrt(2.0 / best_val) : 1.0;
  const Eigen::Matrix<double, 16, 1> sol =
      scale * (best[0] * v1 + best[1] * v2);
  *x = DualQuaternion(sol.segment<4>(0), sol.segment<4>(8)).ToRigid();
  *y = DualQuaternion(sol.segment<4>(4), sol.segment<4>(12)).ToRigid();
}

Eigen::Matrix3d ProjectToRotation(const Eigen::Matrix3d& m) {
  // Scaling by 1/|det|^(1/3) does not change the nearest rotation; the sign
  // of det does (an SVD-based null vector has an arbitrary sign).
  return Orthonormalize(m.determinant() < 0.0 ? Eigen::Matrix3d(-m) : m);
}

void SolveLi(const AxybInput& problem, Rigid3d* x, Rigid3d* y) {
  CHECK(x != nullptr && y != nullptr);
  const Eigen::Index n = problem.NumPoses();
  // Unknowns [vec R_X; vec R_Y; t_X; t_Y], vec column-major.
  Eigen::MatrixXd lhs = Eigen::MatrixXd::Zero(12 * n, 24);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(12 * n);
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Matrix3d& ra = problem.rotation_a[i];
    const Eigen::Matrix3d& rb = problem.rotation_b[i];
    const Eigen::Vector3d& tb = problem.translation_b[i];
    // (I (x) R_A) vec R_X - (R_B^T (x) I) vec R_Y = 0.
    lhs.block<9, 9>(12 * i, 0) = Kron(identity, ra);
    lhs.block<9, 9>(12 * i, 9) = -Kron(rb.transpose(), identity);
    // -(t_B^T (x) I) vec R_Y + R_A t_X - t_Y = -t_A.
    for (Eigen::Index c = 0; c < 3; ++c) {
      lhs.block<3, 3>(12 * i + 9, 9 + 3 * c) = -tb[c] * identity;
    }
    lhs.block<3, 3>(12 * i + 9, 18) = ra;
    lhs.block<3, 3>(12 * i + 9, 21) = -identity;
    rhs.segment<3>(12 * i + 9) = -problem.translation_a[i];
  }
  const Eigen::VectorXd sol = lhs.completeOrthogonalDecomposition().solve(rhs);
  const Eigen::Matrix3d rx = ProjectToRotation(Unvec(sol.segment<9>(0)));
  const Eigen::Matrix3d ry = ProjectToRotation(Unvec(sol.segment<9>(9)));
  // Li and OpenCV keep the translations of the linear solve.
  *x = Rigid3d::FromRotationTranslation(rx, sol.segment<3>(18));
  *y = Rigid3d::FromRotationTranslation(ry, sol.segment<3>(21));
}

void SolveShah(const AxybInput& problem, Rigid3d* x, Rigid3d* y) {
  CHECK(x != nullptr && y != nullptr);
  // K vec R_X = sum vec(R_A R_X R_B^T) = n vec R_Y.
  Eigen::Matrix<double, 9, 9> k = Eigen::Matrix<double, 9, 9>::Zero();
  for (int i = 0; i < problem.NumPoses(); ++i) {
    k += Kron(problem.rotation_b[i], problem.rotation_a[i]);
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, 9, 9>> svd(
      k, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d rx = ProjectToRotation(Unvec(svd.matrixV().col(0)));
  const Eigen::Matrix3d ry = ProjectToRotation(Unvec(svd.matrixU().col(0)));
  Eigen::Vector3d tx, ty;
  SolveTranslationsLeastSquares(problem, ry, &tx, &ty);
  *x = Rigid3d::FromRotationTranslation(rx, tx);
  *y = Rigid3d::FromRotationTranslation(ry, ty);
}

void SolveUnchecked(const AxybInput& problem,
                    const ClosedFormOptions& options,
                    Rigid3d* x,
                    Rigid3d* y) {
  switch (options.method) {
    case ClosedFormMethod::kDqTwoStep:
      SolveDqTwoStep(problem, options.dual_shift, x, y);
      return;
    case ClosedFormMethod::kQuatTwoStep:
      SolveQuatTwoStep(problem, x, y);
      return;
    case ClosedFormMethod::kDqOneStep:
      SolveDqOneStep(problem, x, y);
      return;
    case ClosedFormMethod::kLi:
      SolveLi(problem, x, y);
      return;
    case ClosedFormMethod::kShah:
      SolveShah(problem, x, y);
      return;
  }
  LOG(FATAL) << "unknown closed-form method "
             << static_cast<int>(options.method);
}

void PoseResiduals(const AxybInput& problem,
                   const Rigid3d& x,
                   const Rigid3d& y,
                   double* mean_rotation,
                   double* mean_translation) {
  CHECK(mean_rotation != nullptr && mean_translation != nullptr);
  const int n = problem.NumPoses();
  const Eigen::Matrix3d rx = x.RotationMatrix();
  const Eigen::Matrix3d ry = y.RotationMatrix();
  double rotation_sum = 0.0, translation_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    rotation_sum += RotationDistance(ry * problem.rotation_b[i],
                                     problem.rotation_a[i] * rx);
    translation_sum +=
        (problem.rotation_a[i] * x.translation + problem.translation_a[i] -
         ry * problem.translation_b[i] - y.translation)
            .norm();
  }
  *mean_rotation = n > 0 ? rotation_sum / n : 0.0;
  *mean_translation = n > 0 ? translation_sum / n : 0.0;
}

void ComputeClosedFormDiagnostics(const Eigen::Matrix4d& real_sum,
                                  int n,
                                  ClosedFormSummary* summary) {
  CHECK(summary != nullptr);
  CHECK_GT(n, 0);
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(real_sum);
  const Eigen::Vector4d& s = svd.singularValues();
  summary->num_poses = n;
  summary->singular_values = s;
  const double gap = s[0] - s[1];
  // n - s1 = sum_i (1 - cos(phi_i / 2)) >= 0 up to rounding.
  const double noise = std::max(0.0, n - s[0]);
  summary->gap = gap / n;
  summary->rho =
      noise > 0.0 ? gap / noise : std::numeric_limits<double>::infinity();
  summary->rotation_noise_rms = std::sqrt(8.0 * noise / n);
  summary->predicted_rotation_error =
      gap > 0.0 ? 0.6 * summary->rotation_noise_rms / std::sqrt(gap)
                : std::numeric_limits<double>::infinity();
}

}  // namespace internal
}  // namespace handeye
