// Internal to the refinement: the stages of one run of the sequence
// (refine/internal/refinement_pipeline.cc, RunPipeline): the solve, the
// final solve's noise estimation, the statistics and the covariance.
#ifndef HANDEYE_REFINE_INTERNAL_REFINEMENT_STAGES_H_
#define HANDEYE_REFINE_INTERNAL_REFINEMENT_STAGES_H_

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <ceres/problem.h>

#include "refine/internal/noise_estimation.h"
#include "refine/internal/refinement_pipeline.h"
#include "refine/internal/refinement_problem.h"
#include "refine/refinement.h"

namespace handeye {
namespace internal {

// Sets summary's status and message; returns false.
bool Fail(RefineStatus status, const std::string& message,
          RefineSummary* summary);

// Solves the problem as built; false on a solver failure (*termination
// says how it ended, summary->iterations counts). `nuisance`: the per-view
// blocks, eliminated by the Schur complement when any is free.
bool Solve(const RefineOptions& options, ceres::Problem* problem,
           const std::vector<double*>& nuisance, RefineSummary* summary,
           std::string* termination);

// sigma_hat of a corner coordinate (px) at the solution of `problem`, the
// corners whitened by rp.corner_sigma(), the share of the terms of known
// sigma taken out of the redundancy.
double EstimateCornerSigma(const RefinementProblem& rp,
                           ceres::Problem* problem);

// The group statistics of rp's last Build at the solution of `problem`.
bool Statistics(RefinementProblem* rp, ceres::Problem* problem,
                GroupStatistics* statistics);

// rp's whitening sigma of every group.
std::array<double, kNumGroups> Sigmas(const RefinementProblem& rp);

// The final solve with variance components (the likelihood ratio against
// the pixel-only model with config.likelihood_ratio); *problem left solved
// at the estimates and *statistics evaluated there. False (summary
// failed) on a failure.
bool EstimateNoiseModel(const RefineOptions& options, const RunConfig& config,
                        const NoiseConfig& noise,
                        const std::function<bool(ceres::Problem*)>& solve,
                        std::string* termination, RefinementProblem* rp,
                        std::unique_ptr<ceres::Problem>* problem,
                        GroupStatistics* statistics, RefineSummary* summary);

// The corners re-whitened by sigma_hat until it settles (fixed priors);
// *solved: a solve was made. False (summary failed) on a solver failure.
bool ReweightCorners(const RefineOptions& options,
                     const std::function<bool(ceres::Problem*)>& solve,
                     const std::string& termination, RefinementProblem* rp,
                     std::unique_ptr<ceres::Problem>* problem, bool* solved,
                     RefineSummary* summary);

// The residual statistics, sigma_hat and the noise components of the final
// solve; returns its degrees of freedom.
int FillStatistics(const RefineOptions& options, const NoiseConfig& noise,
                   bool vce, bool weigh_corners, GroupStatistics* statistics,
                   RefinementProblem* rp, ceres::Problem* problem,
                   RefineSummary* summary);

// The scale of the covariance: 1 with variance components (the residuals
// whitened by their estimates), else (sigma_hat / whitening sigma)^2.
double CovarianceScale(const RefineOptions& options, bool vce,
                       const RefinementProblem& rp,
                       const RefineSummary& summary);
// The one-step leave-one-out estimates (when asked) and the covariance.
void FinishCovariance(const RefineOptions& options, bool vce, int dof,
                      RefinementProblem* rp, ceres::Problem* problem,
                      RefineResult* result, RefineSummary* summary);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_REFINEMENT_STAGES_H_
