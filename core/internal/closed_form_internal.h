// Building blocks of the closed-form A_i X = Y B_i solvers
// (core/closed_form.h): input preparation, quaternion sign alignment and the
// five solvers without any degeneracy or consistency check. Exposed for the
// tests and for callers that know their data are well conditioned; everyone
// else calls SolveAxyb.
//
// Quaternions are [w x y z] 4-vectors (core/dual_quaternion.h).
#ifndef HANDEYE_CORE_INTERNAL_CLOSED_FORM_INTERNAL_H_
#define HANDEYE_CORE_INTERNAL_CLOSED_FORM_INTERNAL_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/closed_form.h"
#include "core/dual_quaternion.h"
#include "core/rigid3.h"

namespace handeye {
namespace internal {

// The poses of one A_i X = Y B_i problem, in the forms the solvers use.
// Rotations are exact rotation matrices; dual quaternions are unit and,
// after AlignSigns, share one sign across poses.
struct AxybInput {
  std::vector<Eigen::Matrix3d> rotation_a, rotation_b;
  std::vector<Eigen::Vector3d> translation_a, translation_b;
  std::vector<DualQuaternion> dq_a, dq_b;

  int NumPoses() const { return static_cast<int>(rotation_a.size()); }
};

// Re-orthonormalises every input rotation (nearest rotation by SVD), then
// converts each pose to a dual quaternion with the branch-safe conversion
// (core/CLOSED_FORM.md §2). Does not align signs. Returns false, with `error` naming
// the pose, when a pose has a non-finite entry or a zero quaternion. Units of
// the translations are kept as given.
bool PrepareAxybInput(const std::vector<Rigid3d>& a,
                      const std::vector<Rigid3d>& b,
                      AxybInput* problem,
                      std::string* error);

// M_i = Q_R(q_Bi)^T Q_L(q_Ai) (paper eqs. 11-16): M_i q_X = +-q_Y without
// noise.
Eigen::Matrix4d PoseRealMatrix(const DualQuaternion& a,
                               const DualQuaternion& b);

// core/CLOSED_FORM.md §3: chooses s_i in {+1, -1} so that the sum of s_i M_i has the
// largest top singular value (greedy pass on tr(S^T M_i), then refinement on
// sign(u1^T M_i v1) until nothing changes) and multiplies the whole dual
// quaternion of A_i by s_i. Returns the signs applied (s_i, one per pose).
// The result is independent of the input signs of q_Ai and q_Bi up to one
// global sign.
std::vector<int> AlignSigns(const std::vector<DualQuaternion>& dq_b,
                            std::vector<DualQuaternion>* dq_a);

// C_r = sum_i Q_R(q_Bi)^T Q_L(q_Ai) (core/CLOSED_FORM.md §4.1 step 2) and
// C_d = sum_i Q_R(q'_Bi)^T Q_L(q_Ai) + Q_R(q_Bi)^T Q_L(q'_Ai) (step 3).
// Both assume aligned signs.
Eigen::Matrix4d RealSum(const AxybInput& problem);
Eigen::Matrix4d DualSum(const AxybInput& problem);

// The solvers of core/CLOSED_FORM.md §4.1-4.5 on a prepared problem whose signs are
// aligned. No checks: on degenerate data they return some member of the
// solution family (or non-finite values). `problem` needs n >= 1.
void SolveDqTwoStep(const AxybInput& problem,
                    ClosedFormOptions::DualShift dual_shift,
                    Rigid3d* x,
                    Rigid3d* y);
void SolveQuatTwoStep(const AxybInput& problem, Rigid3d* x, Rigid3d* y);
void SolveDqOneStep(const AxybInput& problem, Rigid3d* x, Rigid3d* y);
void SolveLi(const AxybInput& problem, Rigid3d* x, Rigid3d* y);
void SolveShah(const AxybInput& problem, Rigid3d* x, Rigid3d* y);
// Dispatches on options.method.
void SolveUnchecked(const AxybInput& problem,
                    const ClosedFormOptions& options,
                    Rigid3d* x,
                    Rigid3d* y);

// Rotations about one common axis (core/closed_form_one_axis.cc): X and Y
// with the held unknown's (Y when hold_y, else X) translation component
// along the undetermined direction set to zero, and that direction, the
// unit null vector [d_X; d_Y] of the translation system. False when the
// translations do not decide the turn about the axis either (its residual
// rises by less than min_rise times the residual variance over the turn).
bool SolveOneAxis(const AxybInput& problem, bool hold_y, double min_rise,
                  Rigid3d* x, Rigid3d* y,
                  Eigen::Matrix<double, 6, 1>* null_direction);
// The stacked translation equations R_A,i t_X - t_Y = R_Y t_B,i - t_A,i of
// every pose: lhs (3n x 6) [t_X; t_Y] = rhs.
void TranslationSystem(const AxybInput& problem,
                       const Eigen::Matrix3d& rotation_y, Eigen::MatrixXd* lhs,
                       Eigen::VectorXd* rhs);
// The Dornaika-Horaud translation (core/CLOSED_FORM.md §4.2): least squares of
// [R_Ai, -I] [t_X; t_Y] = R_Y t_Bi - t_Ai (3n x 6) for the given R_Y.
void SolveTranslationsLeastSquares(const AxybInput& problem,
                                   const Eigen::Matrix3d& rotation_y,
                                   Eigen::Vector3d* translation_x,
                                   Eigen::Vector3d* translation_y);

// The nearest rotation to `m` after scaling by sign(det)/|det|^(1/3)
// (core/CLOSED_FORM.md §4.4): used for the Kronecker methods' 3x3 blocks.
Eigen::Matrix3d ProjectToRotation(const Eigen::Matrix3d& m);

// Means over poses of the per-pose residuals of core/CLOSED_FORM.md §5:
// angle((R_Y R_Bi)^T R_Ai R_X) [rad] and |R_Ai t_X + t_Ai - R_Y t_Bi - t_Y|.
void PoseResiduals(const AxybInput& problem,
                   const Rigid3d& x,
                   const Rigid3d& y,
                   double* mean_rotation,
                   double* mean_translation);

// Fills num_poses, singular_values, gap, rho, rotation_noise_rms and
// predicted_rotation_error of `summary` from C_r of n aligned poses
// (core/CLOSED_FORM.md §6.2): g = (s1 - s2) / n, rho = (s1 - s2) / (n - s1),
// phi_rms = sqrt(8 (n - s1) / n), predicted error 0.6 phi_rms / sqrt(s1 - s2).
void ComputeClosedFormDiagnostics(const Eigen::Matrix4d& real_sum,
                                  int n,
                                  ClosedFormSummary* summary);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_CORE_INTERNAL_CLOSED_FORM_INTERNAL_H_
