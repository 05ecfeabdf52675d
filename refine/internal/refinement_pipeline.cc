// The sequence of one refinement run for one noise model (see
// refinement.h): identifiability, robust solve, rejection, the final solve
// with the variance components, the statistics and the covariance.
#include "refine/internal/refinement_pipeline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "core/statistics.h"
#include "refine/identifiability.h"
#include "refine/internal/leave_one_out_steps.h"
#include "refine/internal/noise_estimation.h"
#include "refine/internal/outlier_rejection.h"
#include "refine/internal/problem_size.h"
#include "refine/internal/robot_noise_score.h"

namespace handeye {
namespace internal {

namespace {

bool Fail(RefineStatus status, const std::string& message,
          RefineSummary* summary) {
  summary->status = status;
  summary->message = message;
  return false;
}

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

// The relative cost change at which the first (robust) solve stops.
constexpr double kRobustFunctionTolerance = 1e-6;

// The robot groups' sigma that stands for "no robot noise" in the null
// model of the likelihood-ratio test (rad, m): far below any encoder.
constexpr double kNullRobotSigma = 1e-7;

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

}  // namespace

bool RunPipeline(const Dataset& dataset, const RefineInput& initial,
                 const RefineOptions& options, const RunConfig& config,
                 RefineResult* result, RefineSummary* summary) {
  *summary = RefineSummary();
  *result = RefineResult();
  std::string error;
  RefinementProblem rp(dataset, options);
  rp.set_sigma(kRobotJointGroup, config.joint);
  rp.set_sigma(kRobotRotationGroup, config.rotation);
  rp.set_sigma(kRobotTranslationGroup, config.translation);
  if (!rp.Initialize(initial, summary, &error)) {
    return Fail(RefineStatus::kInvalidInput, error, summary);
  }
  if (rp.NumKeptViews() < 3) {
    return Fail(RefineStatus::kDegenerate,
                "too few usable views (" + std::to_string(rp.NumKeptViews()) +
                    "); at least 3 are needed",
                summary);
  }

  // Initial RMS over every corner, at the start.
  summary->initial_rms_px = rp.CornerRms(nullptr);

  const bool robust = options.loss != LossType::kNone;
  const bool reject = options.outlier_k > 0.0;

  // Identifiability at the start, on the problem without its loss (a view's
  // corners are one residual block, so building it costs little).
  if (options.check_identifiability) {
    ceres::Problem plain;
    rp.Build(/*robust=*/false, &plain);
    IdentifiabilityOptions identifiability;
    identifiability.tolerance = options.identifiability_tolerance;
    std::vector<UnidentifiableParameter> unidentifiable;
    const std::vector<LabeledBlock> blocks = rp.Labels();
    if (!FindUnidentifiableParameters(&plain, blocks, identifiability,
                                      &unidentifiable, &error)) {
      return Fail(RefineStatus::kFailed, error, summary);
    }
    for (const UnidentifiableParameter& p : unidentifiable) {
      if (blocks[p.block].kind == LabeledBlock::Kind::kPose) {
        return Fail(RefineStatus::kDegenerate,
                    "the data do not determine " + p.name + ": " + p.reason +
                        " (degenerate motion?)",
                    summary);
      }
      rp.FixCoordinate(blocks[p.block], p.coordinate);
      summary->fixed.push_back({p.name, p.reason});
    }
  }
  // The problem of the first (robust) solve.
  auto first = std::make_unique<ceres::Problem>();
  rp.Build(robust, first.get());

  // The estimated groups: the robot's when asked, the pose-only samples'
  // unless fixed by the options, and the corners' along with them.
  NoiseConfig noise;
  if (config.estimate_robot) {
    noise.estimate[kRobotJointGroup] = rp.joint_corrections();
    noise.estimate[kRobotRotationGroup] = rp.pose_corrections();
    noise.estimate[kRobotTranslationGroup] = rp.pose_corrections();
  }
  if (options.estimate_pose_sigma && rp.has_pose_only()) {
    noise.estimate[kPoseRotationGroup] = true;
    noise.estimate[kPoseTranslationGroup] = true;
  }
  const bool vce = noise.any();
  noise.estimate[kPixelGroup] =
      vce && options.known_pixel_sigma <= 0.0 && options.estimate_pixel_sigma;

  // Robust solve, rejection, plain least-squares solve.
  std::string termination;
  auto solve = [&](ceres::Problem* problem) {
    return Solve(options, problem, rp.NuisanceBlocks(), summary,
                 &termination);
  };
  // With prior terms the corners' whitening sigma sets their weight against
  // the priors, so it must be their actual noise: the known one, or the
  // estimate below.
  const bool weigh_corners = (rp.has_priors() || vce) && rp.has_corners();
  const bool estimate_sigma = weigh_corners &&
                              options.known_pixel_sigma <= 0.0 &&
                              options.estimate_pixel_sigma;
  if (weigh_corners && options.known_pixel_sigma > 0.0 &&
      rp.corner_sigma() != options.known_pixel_sigma) {
    rp.set_corner_sigma(options.known_pixel_sigma);
    first = std::make_unique<ceres::Problem>();
    rp.Build(robust, first.get());
  }
  // When a plain solve follows (robust || reject), this one only finds the
  // outliers and the start of that solve, which brings the answer to the
  // options' tolerance: it stops at a relative cost change of
  // kRobustFunctionTolerance. Not with variance components: their
  // iteration stops at its own tolerance, so its answer would move with
  // the start (by ~1e-3 in leave-one-out folds).
  RefineOptions first_options = options;
  if ((robust || reject) && !vce) {
    first_options.function_tolerance =
        std::max(options.function_tolerance, kRobustFunctionTolerance);
  }
  if (!Solve(first_options, first.get(),
             rp.NuisanceBlocks(), summary, &termination)) {
    return Fail(RefineStatus::kFailed, "the solver failed: " + termination,
                summary);
  }
  first.reset();
  if (reject) {
    RejectCornerOutliers(options, &rp, summary);
    RejectPoseOutliers(options, &rp, summary);
  }
  if (rp.NumKeptViews() < 3) {
    return Fail(RefineStatus::kDegenerate,
                "too few views left after outlier rejection", summary);
  }
  auto problem = std::make_unique<ceres::Problem>();
  rp.Build(/*robust=*/false, problem.get());
  bool solve_again = robust || reject;
  GroupStatistics statistics;
  if (vce) {
    if (!solve(problem.get())) {
      return Fail(RefineStatus::kFailed, "the solver failed: " + termination,
                  summary);
    }
    solve_again = false;
    double null_likelihood = 0.0;
    if (config.likelihood_ratio) {
      // The pixel-only model on the same observations: the robot groups at
      // a negligible sigma.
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
      if (!Solve(options, &null_problem, null_model.NuisanceBlocks(),
                 summary, &termination) ||
          !Statistics(&null_model, &null_problem, &null_statistics)) {
        return Fail(RefineStatus::kFailed,
                    "the solver failed on the pixel-only model", summary);
      }
      null_likelihood = NullLikelihood(Sigmas(null_model).data(), null_noise,
                                       null_statistics);
    }
    VarianceSteps steps;
    steps.statistics = [&](GroupStatistics* s) {
      return Statistics(&rp, problem.get(), s);
    };
    steps.resolve = [&](const double* sigma) {
      for (int k = 0; k < kNumGroups; ++k) rp.set_sigma(Group(k), sigma[k]);
      problem = std::make_unique<ceres::Problem>();
      rp.Build(/*robust=*/false, problem.get());
      return solve(problem.get());
    };
    std::array<double, kNumGroups> sigma = Sigmas(rp);
    if (!EstimateVarianceComponents(options, noise, steps, sigma.data(),
                                    &statistics,
                                    &summary->variance_iterations)) {
      return Fail(RefineStatus::kFailed,
                  "the variance-component estimation failed: " + termination,
                  summary);
    }
    if (config.likelihood_ratio) {
      summary->robot_noise_lr =
          null_likelihood - statistics.MinusTwoLogLikelihood(sigma.data());
    }
  } else if (estimate_sigma) {
    // Variance-component estimation of the corners only (the priors are
    // fixed): re-whiten the corners by sigma_hat and solve again until it
    // settles (a 1% change moves the weights of the priors by 2%, which no
    // longer moves the estimate).
    constexpr int kMaxReweights = 5;
    for (int pass = 0; pass < kMaxReweights; ++pass) {
      const double sigma = std::max(EstimateCornerSigma(rp, problem.get()),
                                    options.min_pixel_sigma);
      if (std::abs(sigma / rp.corner_sigma() - 1.0) < 0.01) break;
      rp.set_corner_sigma(sigma);
      problem = std::make_unique<ceres::Problem>();
      rp.Build(/*robust=*/false, problem.get());
      if (!solve(problem.get())) {
        return Fail(RefineStatus::kFailed,
                    "the solver failed: " + termination, summary);
      }
      solve_again = false;
    }
  }
  if (solve_again && !solve(problem.get())) {
    return Fail(RefineStatus::kFailed, "the solver failed: " + termination,
                summary);
  }
  summary->termination = termination;

  // Residual statistics and sigma_hat.
  std::vector<double> kept_residuals;
  summary->final_rms_px = rp.CornerRms(&kept_residuals);
  summary->median_px = Quantile(kept_residuals, 0.5);
  summary->p95_px = Quantile(kept_residuals, 0.95);
  summary->samples = rp.SampleResiduals();
  double cost = 0.0;
  problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr,
                    nullptr, nullptr);
  summary->num_residuals = problem->NumResiduals();
  summary->num_parameters = NumFreeParameters(*problem);
  const int dof = summary->num_residuals - summary->num_parameters;
  if (vce) {
    // Every group is whitened by its estimate (or its fixed sigma).
    summary->sigma_px = rp.has_corners() ? rp.corner_sigma() : 0.0;
    summary->noise = Components(Sigmas(rp).data(), noise, statistics);
  } else {
    if (weigh_corners) {
      summary->sigma_px = EstimateCornerSigma(rp, problem.get());
    } else {
      summary->sigma_px =
          dof > 0 ? rp.corner_sigma() * std::sqrt(2.0 * cost / dof) : 0.0;
    }
    const bool corners_only =
        options.check_identifiability &&
        CornerOnlyStatistics(&rp, problem.get(), cost, &statistics);
    if (corners_only ||
        Statistics(&rp, problem.get(), &statistics)) {
      summary->noise = Components(Sigmas(rp).data(), noise, statistics);
      for (NoiseComponent& c : summary->noise) {
        if (c.name != "pixel" || !rp.has_corners()) continue;
        c.sigma = summary->sigma_px;
        c.estimated = options.known_pixel_sigma <= 0.0;
        if (c.estimated && c.redundancy > 0.0) {
          c.std = c.sigma / std::sqrt(2.0 * c.redundancy);
        }
      }
    }
  }
  for (const FixedParameter& f : rp.OptionFixed()) summary->fixed.push_back(f);
  if (config.score != nullptr) {
    *config.score = -1.0;
    double score = 0.0;
    if (config.score_model != RobotNoise::kNone && !rp.has_priors() &&
        RobotNoiseScore(dataset, options, rp, summary->sigma_px,
                        config.score_model, &score)) {
      *config.score = score;
    }
  }

  rp.FillResult(result);
  summary->status = termination == "NO_CONVERGENCE"
                        ? RefineStatus::kNoConvergence
                        : RefineStatus::kOk;
  summary->message = summary->status == RefineStatus::kOk
                         ? "converged"
                         : "iteration limit reached";

  if (options.leave_one_out_steps) {
    const double sigma = options.known_pixel_sigma > 0.0
                             ? options.known_pixel_sigma
                             : summary->sigma_px;
    const double scale =
        vce ? 1.0 : (sigma / rp.corner_sigma()) * (sigma / rp.corner_sigma());
    ComputeLeaveOneOutSteps(&rp, problem.get(), scale,
                            &result->leave_one_out);
  }
  if (options.compute_covariance) {
    CovarianceOptions covariance_options;
    if (vce) {
      covariance_options.variance_scale = 1.0;
    } else {
      const double sigma = options.known_pixel_sigma > 0.0
                               ? options.known_pixel_sigma
                               : summary->sigma_px;
      covariance_options.variance_scale =
          (sigma / rp.corner_sigma()) * (sigma / rp.corner_sigma());
    }
    if (dof <= 0 && options.known_pixel_sigma <= 0.0) {
      result->covariance.status = "failed";
      result->covariance.message =
          "no redundancy (residuals <= parameters): sigma_hat is undefined";
    } else if (ComputeCovariance(problem.get(), rp.Labels(),
                                 covariance_options, &result->covariance)) {
      rp.PropagateTargetOrigin(&result->covariance);
    }
  }
  return true;
}

}  // namespace internal
}  // namespace handeye
