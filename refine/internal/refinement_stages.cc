// The stages of one refinement run (refine/internal/refinement_stages.h).
#include "refine/internal/refinement_stages.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <ceres/ceres.h>

#include "core/statistics.h"
#include "refine/internal/leave_one_out_steps.h"
#include "refine/internal/problem_size.h"

namespace handeye {
namespace internal {

bool Fail(RefineStatus status, const std::string& message,
          RefineSummary* summary) {
  summary->status = status;
  summary->message = message;
  return false;
}

namespace {

// The robot groups' sigma that stands for "no robot noise" in the null
// model of the likelihood-ratio test (rad, m): far below any encoder.
constexpr double kNullRobotSigma = 1e-7;

// ComputeGroupStatistics without the Jacobian for a problem whose rows are
// all corners and that has no free per-view block, solved, `cost` its
// cost: the leverages of a full-rank Jacobian sum to its columns, so the
// corners' redundancy is rows - free parameters (the identifiability check
// has fixed what the data leave free). False for any other problem.
bool CornerOnlyStatistics(RefinementProblem* rp, ceres::Problem* problem,
                          double cost, GroupStatistics* statistics) {
  for (const BlockTag& tag : rp->block_tags()) {
    if (tag.kind != kCornerBlock) return false;
  }
  for (double* b : rp->NuisanceBlocks()) {
    if (problem->HasParameterBlock(b) &&
        !problem->IsParameterBlockConstant(b)) {
      return false;
    }
  }
  *statistics = GroupStatistics();
  const int rows = problem->NumResiduals();
  statistics->ss[kPixelGroup] = 2.0 * cost;
  statistics->rows[kPixelGroup] = rows;
  statistics->redundancy[kPixelGroup] = rows - NumFreeParameters(*problem);
  return rows > 0;
}

}  // namespace

// Solves the problem as built; returns false on a solver failure.
// `nuisance`: the per-view blocks (joint corrections, freed robot poses),
// eliminated by the Schur complement when any is free.
bool Solve(const RefineOptions& options, ceres::Problem* problem,
           const std::vector<double*>& nuisance, RefineSummary* summary,
           std::string* termination) {
  int tangent = 0;
  std::vector<double*> blocks;
  problem->GetParameterBlocks(&blocks);
  for (double* b : blocks) {
    if (!problem->IsParameterBlockConstant(b)) {
      tangent += problem->ParameterBlockTangentSize(b);
    }
  }
  // Dense normal equations suit the size without nuisance blocks (tens of
  // parameters); with them the Schur complement eliminates them view by
  // view (it was ~45% of a joint-correction refinement as dense QR on the
  // whole Jacobian), and it stays small for hundreds of views.
  const ceres::LinearSolverType otherwise =
      tangent > 400 && ceres::IsSparseLinearAlgebraLibraryTypeAvailable(
                           ceres::SUITE_SPARSE)
          ? ceres::SPARSE_NORMAL_CHOLESKY
          : ceres::DENSE_NORMAL_CHOLESKY;
  const ceres::Solver::Options solver_options =
      SolverOptions(options, problem, nuisance, otherwise);
  ceres::Solver::Summary solver_summary;
  ceres::Solve(solver_options, problem, &solver_summary);
  summary->iterations += static_cast<int>(solver_summary.iterations.size());
  *termination = ceres::TerminationTypeToString(solver_summary.termination_type);
  return solver_summary.termination_type == ceres::CONVERGENCE ||
         solver_summary.termination_type == ceres::NO_CONVERGENCE;
}

// sigma_hat of a corner coordinate (pixels) at the current estimate, with
// the corners whitened by rp.corner_sigma() in `problem`. The whitened cost
// should equal the redundancy m - n; the terms of known sigma (priors, pose
// observations) contribute their own share P, so the corners carry the rest:
//   sigma_hat^2 = sum |r_corner|^2 / (m - n - P).
// Without such terms this is corner_sigma * sqrt(2 cost / (m - n)). Returns
// the current corner sigma when the redundancy left is not positive.
double EstimateCornerSigma(const RefinementProblem& rp,
                           ceres::Problem* problem) {
  double cost = 0.0;
  problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr,
                    nullptr, nullptr);
  std::vector<double> residuals;
  rp.CornerRms(&residuals);
  double sum_px2 = 0.0;
  for (double r : residuals) sum_px2 += r * r;
  const double s = rp.corner_sigma();
  const double others = std::max(0.0, 2.0 * cost - sum_px2 / (s * s));
  const double redundancy =
      problem->NumResiduals() - NumFreeParameters(*problem) - others;
  if (!(redundancy > 0.0) || sum_px2 <= 0.0) return s;
  return std::sqrt(sum_px2 / redundancy);
}

// The group statistics of rp's last Build at the solution of `problem`.
bool Statistics(RefinementProblem* rp, ceres::Problem* problem,
                GroupStatistics* statistics) {
  std::vector<TaggedBlock> blocks;
  blocks.reserve(rp->block_tags().size());
  for (const BlockTag& tag : rp->block_tags()) {
    blocks.push_back({tag.id, tag.kind});
  }
  return ComputeGroupStatistics(problem, blocks, rp->NuisanceBlocks(),
                                statistics);
}

// rp's whitening sigma of every group.
std::array<double, kNumGroups> Sigmas(const RefinementProblem& rp) {
  std::array<double, kNumGroups> sigma;
  for (int k = 0; k < kNumGroups; ++k) sigma[k] = rp.sigma(Group(k));
  return sigma;
}

namespace {

// -2 log L of the pixel-only model on rp's observations (NullLikelihood):
// the robot groups at a negligible sigma, solved. False on a failure.
bool NullModelLikelihood(const RefineOptions& options,
                         const RefinementProblem& rp, const NoiseConfig& noise,
                         RefineSummary* summary, std::string* termination,
                         double* value) {
  RefinementProblem null_model = rp;
  null_model.set_sigma(kRobotJointGroup,
                       rp.joint_corrections() ? kNullRobotSigma : 0.0);
  null_model.set_sigma(kRobotRotationGroup,
                       rp.pose_corrections() ? kNullRobotSigma : 0.0);
  null_model.set_sigma(kRobotTranslationGroup,
                       rp.pose_corrections() ? kNullRobotSigma : 0.0);
  NoiseConfig null_noise = noise;
  null_noise.estimate[kRobotJointGroup] = false;
  null_noise.estimate[kRobotRotationGroup] = false;
  null_noise.estimate[kRobotTranslationGroup] = false;
  ceres::Problem null_problem;
  null_model.Build(/*robust=*/false, &null_problem);
  GroupStatistics null_statistics;
  if (!Solve(options, &null_problem, null_model.NuisanceBlocks(), summary,
             termination) ||
      !Statistics(&null_model, &null_problem, &null_statistics)) {
    return false;
  }
  *value =
      NullLikelihood(Sigmas(null_model).data(), null_noise, null_statistics);
  return true;
}

}  // namespace

// The residual statistics, sigma_hat and the noise components of the final
// solve (`statistics`: those of the variance components when `vce`, else
// filled here). Returns the degrees of freedom.
int FillStatistics(const RefineOptions& options, const NoiseConfig& noise,
                   bool vce, bool weigh_corners, GroupStatistics* statistics,
                   RefinementProblem* rp, ceres::Problem* problem,
                   RefineSummary* summary) {
  std::vector<double> kept_residuals;
  summary->final_rms_px = rp->CornerRms(&kept_residuals);
  summary->median_px = Quantile(kept_residuals, 0.5);
  summary->p95_px = Quantile(kept_residuals, 0.95);
  summary->samples = rp->SampleResiduals();
  double cost = 0.0;
  problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr,
                    nullptr, nullptr);
  summary->num_residuals = problem->NumResiduals();
  summary->num_parameters = NumFreeParameters(*problem);
  const int dof = summary->num_residuals - summary->num_parameters;
  if (vce) {
    // Every group is whitened by its estimate (or its fixed sigma).
    summary->sigma_px = rp->has_corners() ? rp->corner_sigma() : 0.0;
    summary->noise = Components(Sigmas(*rp).data(), noise, *statistics);
    return dof;
  }
  if (weigh_corners) {
    summary->sigma_px = EstimateCornerSigma(*rp, problem);
  } else {
    summary->sigma_px =
        dof > 0 ? rp->corner_sigma() * std::sqrt(2.0 * cost / dof) : 0.0;
  }
  const bool corners_only =
      options.check_identifiability &&
      CornerOnlyStatistics(rp, problem, cost, statistics);
  if (corners_only || Statistics(rp, problem, statistics)) {
    summary->noise = Components(Sigmas(*rp).data(), noise, *statistics);
    for (NoiseComponent& c : summary->noise) {
      if (c.name != "pixel" || !rp->has_corners()) continue;
      c.sigma = summary->sigma_px;
      c.estimated = options.known_pixel_sigma <= 0.0;
      if (c.estimated && c.redundancy > 0.0) {
        c.std = c.sigma / std::sqrt(2.0 * c.redundancy);
      }
    }
  }
  return dof;
}

// The one-step leave-one-out estimates (when asked) and the covariance of
// the final solve, scaled by sigma_hat unless every group is whitened by
// its estimate (`vce`).
double CovarianceScale(const RefineOptions& options, bool vce,
                       const RefinementProblem& rp,
                       const RefineSummary& summary) {
  if (vce) return 1.0;
  const double sigma = options.known_pixel_sigma > 0.0
                           ? options.known_pixel_sigma
                           : summary.sigma_px;
  return (sigma / rp.corner_sigma()) * (sigma / rp.corner_sigma());
}

void FinishCovariance(const RefineOptions& options, bool vce, int dof,
                      RefinementProblem* rp, ceres::Problem* problem,
                      RefineResult* result, RefineSummary* summary) {
  if (options.leave_one_out_steps) {
    const double scale = CovarianceScale(options, vce, *rp, *summary);
    ComputeLeaveOneOutSteps(rp, problem, scale, &result->leave_one_out);
  }
  if (!options.compute_covariance) return;
  CovarianceOptions covariance_options;
  covariance_options.variance_scale =
      CovarianceScale(options, vce, *rp, *summary);
  if (dof <= 0 && options.known_pixel_sigma <= 0.0) {
    result->covariance.status = "failed";
    result->covariance.message =
        "no redundancy (residuals <= parameters): sigma_hat is undefined";
  } else if (ComputeCovariance(problem, rp->Labels(), covariance_options,
                               &result->covariance)) {
    rp->PropagateTargetOrigin(&result->covariance);
  }
}

// The final solve with variance components: solved once, the pixel-only
// model's likelihood (config.likelihood_ratio), the iterated estimation of
// `noise`'s groups, the likelihood-ratio statistic. *problem is left solved
// at the estimates, *statistics evaluated there. False (summary failed) on
// a failure.
bool EstimateNoiseModel(const RefineOptions& options, const RunConfig& config,
                        const NoiseConfig& noise,
                        const std::function<bool(ceres::Problem*)>& solve,
                        std::string* termination, RefinementProblem* rp,
                        std::unique_ptr<ceres::Problem>* problem,
                        GroupStatistics* statistics, RefineSummary* summary) {
  if (!solve(problem->get())) {
    return Fail(RefineStatus::kFailed, "the solver failed: " + *termination,
                summary);
  }
  // The null model's solve reports its termination there too (the last
  // solve's, when the estimation below needs no other).
  double null_likelihood = 0.0;
  if (config.likelihood_ratio &&
      !NullModelLikelihood(options, *rp, noise, summary, termination,
                           &null_likelihood)) {
    return Fail(RefineStatus::kFailed,
                "the solver failed on the pixel-only model", summary);
  }
  VarianceSteps steps;
  steps.statistics = [&](GroupStatistics* s) {
    return Statistics(rp, problem->get(), s);
  };
  steps.resolve = [&](const double* sigma) {
    for (int k = 0; k < kNumGroups; ++k) rp->set_sigma(Group(k), sigma[k]);
    *problem = std::make_unique<ceres::Problem>();
    rp->Build(/*robust=*/false, problem->get());
    return solve(problem->get());
  };
  std::array<double, kNumGroups> sigma = Sigmas(*rp);
  if (!EstimateVarianceComponents(options, noise, steps, sigma.data(),
                                  statistics,
                                  &summary->variance_iterations)) {
    return Fail(RefineStatus::kFailed,
                "the variance-component estimation failed: " + *termination,
                summary);
  }
  if (config.likelihood_ratio) {
    summary->robot_noise_lr =
        null_likelihood - statistics->MinusTwoLogLikelihood(sigma.data());
  }
  return true;
}

// Variance-component estimation of the corners only (the priors are
// fixed): re-whiten the corners by sigma_hat and solve again until it
// settles (a 1% change moves the weights of the priors by 2%, which no
// longer moves the estimate). *solved: a solve was made. False (summary
// failed) on a solver failure.
bool ReweightCorners(const RefineOptions& options,
                     const std::function<bool(ceres::Problem*)>& solve,
                     const std::string& termination, RefinementProblem* rp,
                     std::unique_ptr<ceres::Problem>* problem, bool* solved,
                     RefineSummary* summary) {
  constexpr int kMaxReweights = 5;
  for (int pass = 0; pass < kMaxReweights; ++pass) {
    const double sigma = std::max(EstimateCornerSigma(*rp, problem->get()),
                                  options.min_pixel_sigma);
    if (std::abs(sigma / rp->corner_sigma() - 1.0) < 0.01) break;
    rp->set_corner_sigma(sigma);
    *problem = std::make_unique<ceres::Problem>();
    rp->Build(/*robust=*/false, problem->get());
    if (!solve(problem->get())) {
      return Fail(RefineStatus::kFailed, "the solver failed: " + termination,
                  summary);
    }
    *solved = true;
  }
  return true;
}

}  // namespace internal
}  // namespace handeye
