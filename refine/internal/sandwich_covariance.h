// Internal to the refinement: the covariance of the pixel-only estimate
// under a noise model with a robot component (the sandwich, or
// Huber-White, covariance of a least-squares estimate whose weights are
// not the inverse of its residuals' covariance).
//
// robot_noise auto keeps the pixel-only fit's answer when it detects a
// robot component (refine/noise_model.h): on real robots much of the
// robot's error is systematic (it varies smoothly with the pose), and the
// answer that weighs the corners alone predicts held-out views through
// their measured poses better than the one the per-view corrections
// reweigh. Its covariance must still count the robot's error. With theta
// every free shared parameter, J_v the whitened Jacobian of view v's
// corners in theta and D_v in its robot correction (joints, or the
// base_from_flange tangent), both at the pixel-only solution with the
// corrections at zero, and Sigma_v = (P_v^T P_v)^-1 the correction's prior
// covariance from its whitened prior rows P_v:
//   A = sum_v J_v^T J_v (+ the rows of other terms, as they are whitened),
//   B = sum_v J_v^T (I + D_v Sigma_v D_v^T) J_v (+ the same other rows),
//   Cov(theta) = A^-1 B A^-1,
// the corners whitened by the robot model's pixel sigma, Sigma_v from its
// robot sigmas. O(views): one (p x d) product per view. Without a robot
// component (Sigma_v = 0) it is sigma^2 (J^T J)^-1, the usual covariance.
#ifndef HANDEYE_REFINE_INTERNAL_SANDWICH_COVARIANCE_H_
#define HANDEYE_REFINE_INTERNAL_SANDWICH_COVARIANCE_H_

#include <string>
#include <vector>

#include "core/dataset.h"
#include "refine/covariance.h"
#include "refine/internal/refinement_problem.h"
#include "refine/noise_model.h"
#include "refine/refinement.h"

namespace handeye {
namespace internal {

// The variance components of a fitted robot model, SI (rad, m; px for the
// corners): the model the sandwich counts. `pixel` > 0 makes it usable.
struct RobotModelSigmas {
  RobotNoise model = RobotNoise::kNone;
  double pixel = 0.0;
  double joint = 0.0;
  double rotation = 0.0;
  double translation = 0.0;
  bool usable() const {
    return pixel > 0.0 && (joint > 0.0 || (rotation > 0.0 &&
                                           translation > 0.0));
  }
};

// The sigmas of a robot model's fit from its summary's components (their
// units converted to SI); model kNone when the components lack one.
RobotModelSigmas SigmasOfFit(const RefineSummary& robot_fit);

// The sandwich covariance above of the solution held by `solved` (a
// pixel-only run: no corrections), the robot component from `sigmas`,
// into *report (status and message as ComputeCovariance's). False with
// report->status "failed" or "rank_deficient" and a message.
bool SandwichCovariance(const Dataset& dataset, const RefineOptions& options,
                        const RefinementProblem& solved,
                        const RobotModelSigmas& sigmas,
                        CovarianceReport* report);

// Which weights predict held-out views better: leave-one-view-out through
// the measured robot poses (the correction of the held-out view at zero),
// linearized at the pixel-only solution held by `solved`. For each view v
// one Gauss-Newton step of each estimator on the other views, from the
// pixel-only solution, with the terms above:
//   pixel weights: delta_v = -(A - A_v)^-1 (g - g_v), g = sum J_u^T r_u;
//   robot weights (the corrections integrated out, W_u = (I + D_u Sigma_u
//   D_u^T)^-1): delta_v = -(M - M_v)^-1 (h - h_v), M_u = J_u^T W_u J_u,
//   h_u = J_u^T W_u r_u;
// and the held-out residual r_v + J_v delta_v. The figures: the RMS over
// the held-out corners, px (per corner, as the leave-one-out report's
// pooled RMS). Exact for a linear model; both estimators are judged on the
// same residuals, so the held-out view's own robot error, common to both,
// does not decide. False when it cannot be formed (fewer than 3 views
// with corrections, a singular fold).
// pixel_better_z is the paired t statistic of the per-view differences of
// squared held-out residuals (robot weights minus pixel-only weights): how
// many standard errors the pixel-only weights predict better by. Under
// independent per-view robot errors (the model) the two differ by noise;
// a systematic robot error or a camera error makes it large.
struct HeldOutComparison {
  double pixel_weights_px = 0.0;
  double robot_weights_px = 0.0;
  double pixel_better_z = 0.0;
  int views = 0;
};
// The pixel-only answer replaces the robot model's weighted one only when it
// predicts the held-out views better by this many standard errors.
inline constexpr double kPixelAnswerMinZ = 2.0;
bool CompareHeldOut(const Dataset& dataset, const RefineOptions& options,
                    const RefinementProblem& solved,
                    const RobotModelSigmas& sigmas, HeldOutComparison* out);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_SANDWICH_COVARIANCE_H_
