#include "refine/internal/leave_one_out_steps.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <ceres/ceres.h>

namespace handeye {
namespace internal {
namespace {

// The free parameter blocks of the problem (constant and zero-tangent
// blocks left out) and where each one's tangent starts in the stacked
// parameter vector of `size` coordinates.
struct FreeParameters {
  std::vector<double*> blocks;
  std::vector<int> offsets;
  int size = 0;
};

FreeParameters FreeParametersOf(ceres::Problem* problem) {
  FreeParameters free;
  std::vector<double*> blocks;
  problem->GetParameterBlocks(&blocks);
  for (double* b : blocks) {
    if (problem->IsParameterBlockConstant(b)) continue;
    const int size = problem->ParameterBlockTangentSize(b);
    if (size == 0) continue;
    free.blocks.push_back(b);
    free.offsets.push_back(free.size);
    free.size += size;
  }
  return free;
}

// The whitened normal equations at the solution: H = J^T J over the free
// parameters and, per step (kept view), its share H_v = J_v^T J_v and
// g_v = J_v^T r_v. All from one evaluation of the Jacobian.
struct ViewNormalEquations {
  Eigen::MatrixXd h;
  std::vector<Eigen::MatrixXd> h_view;
  std::vector<Eigen::VectorXd> g_view;
};

// One evaluation of the residual blocks of `tags` (every residual block of
// the problem) and the per-view accumulation, each Jacobian row adding the
// products of its non-zero entries only. `step_of` maps a view index to
// its step (-1: not a kept view). False when a row belongs to no kept view
// or the evaluation fails.
bool AccumulateViewNormalEquations(const std::vector<BlockTag>& tags,
                                   const std::vector<int>& step_of,
                                   int num_steps, const FreeParameters& free,
                                   ceres::Problem* problem,
                                   ViewNormalEquations* normal) {
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = free.blocks;
  std::vector<int> row_step;
  for (const BlockTag& tag : tags) {
    evaluate.residual_blocks.push_back(tag.id);
    const int rows =
        problem->GetCostFunctionForResidualBlock(tag.id)->num_residuals();
    const bool in_view = tag.view >= 0 &&
                         tag.view < static_cast<int>(step_of.size()) &&
                         step_of[tag.view] >= 0;
    if (!in_view) return false;
    row_step.insert(row_step.end(), rows, step_of[tag.view]);
  }
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  if (!problem->Evaluate(evaluate, &cost, &residuals, nullptr, &crs) ||
      static_cast<int>(row_step.size()) != crs.num_rows) {
    return false;
  }
  const int n = free.size;
  normal->h_view.assign(num_steps, Eigen::MatrixXd::Zero(n, n));
  normal->g_view.assign(num_steps, Eigen::VectorXd::Zero(n));
  for (int r = 0; r < crs.num_rows; ++r) {
    Eigen::MatrixXd& hv = normal->h_view[row_step[r]];
    Eigen::VectorXd& gv = normal->g_view[row_step[r]];
    for (int i = crs.rows[r]; i < crs.rows[r + 1]; ++i) {
      const double a = crs.values[i];
      gv[crs.cols[i]] += a * residuals[r];
      for (int j = crs.rows[r]; j < crs.rows[r + 1]; ++j) {
        hv(crs.cols[i], crs.cols[j]) += a * crs.values[j];
      }
    }
  }
  normal->h = Eigen::MatrixXd::Zero(n, n);
  for (const Eigen::MatrixXd& hv : normal->h_view) normal->h += hv;
  return true;
}

// One fold's step from the factor L L^T = H: the leverage, the largest
// eigenvalue of H^-1 H_v (that of L^-1 H_v L^-T, the same problem made
// symmetric), the update delta_v = (H - H_v)^-1 g_v, Cook's distance and
// the influence criterion of refine/refinement.h. False when H - H_v is
// not positive definite or a figure is not finite.
bool FormStep(const Eigen::LLT<Eigen::MatrixXd>& h_factor,
              const Eigen::MatrixXd& h, const Eigen::MatrixXd& h_view,
              const Eigen::VectorXd& g_view, int kept, double variance_scale,
              LeaveOneOutStep* step, Eigen::VectorXd* delta) {
  const int n = static_cast<int>(h.rows());
  const auto lower = h_factor.matrixL();
  const Eigen::MatrixXd half = lower.solve(h_view);  // L^-1 H_v
  const Eigen::MatrixXd whitened = lower.solve(half.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(
      whitened, Eigen::EigenvaluesOnly);
  if (eigen.info() != Eigen::Success) return false;
  const Eigen::LLT<Eigen::MatrixXd> rest(h - h_view);
  if (rest.info() != Eigen::Success) return false;
  step->leverage = eigen.eigenvalues().maxCoeff();
  *delta = rest.solve(g_view);
  if (!delta->allFinite() || !std::isfinite(step->leverage)) return false;
  step->cook = delta->dot(h * *delta) / (n * std::max(variance_scale, 1e-300));
  step->influential = !(step->leverage <= kLeaveOneOutMaxLeverage) ||
                      !(step->cook <= std::max(kLeaveOneOutMaxCook / kept,
                                               kLeaveOneOutMinCook));
  return true;
}

// Applies `delta` to the solved parameters `saved` on their manifolds,
// reads the estimate out of `rp` into `step` (ok true) and puts the solved
// parameters back.
void ReadOutStep(const FreeParameters& free,
                 const std::vector<std::vector<double>>& saved,
                 const Eigen::VectorXd& delta, RefinementProblem* rp,
                 ceres::Problem* problem, LeaveOneOutStep* step) {
  bool applied = true;
  std::vector<double> plus;
  for (size_t b = 0; b < free.blocks.size(); ++b) {
    const ceres::Manifold* manifold = problem->GetManifold(free.blocks[b]);
    plus.resize(saved[b].size());
    if (manifold != nullptr) {
      applied &= manifold->Plus(saved[b].data(),
                                delta.data() + free.offsets[b], plus.data());
    } else {
      for (size_t i = 0; i < plus.size(); ++i) {
        plus[i] = saved[b][i] + delta[free.offsets[b] + i];
      }
    }
    std::copy(plus.begin(), plus.end(), free.blocks[b]);
  }
  if (applied) {
    RefineResult at;
    rp->FillResult(&at);
    step->ok = true;
    step->robot_side = at.robot_side;
    step->world_side = at.world_side;
    step->robot = at.robot;
    step->dh_offsets = at.dh_offsets;
    step->camera = at.camera;
  }
  for (size_t b = 0; b < free.blocks.size(); ++b) {
    std::copy(saved[b].begin(), saved[b].end(), free.blocks[b]);
  }
}

}  // namespace

void ComputeLeaveOneOutSteps(RefinementProblem* rp, ceres::Problem* problem,
                             double variance_scale,
                             std::vector<LeaveOneOutStep>* steps) {
  steps->clear();
  const std::vector<View>& views = rp->views();
  std::vector<int> step_of(views.size(), -1);
  for (size_t v = 0; v < views.size(); ++v) {
    if (!views[v].kept) continue;
    step_of[v] = static_cast<int>(steps->size());
    LeaveOneOutStep step;
    step.sample_id = views[v].id;
    steps->push_back(step);
  }
  // Free per-view nuisance blocks would have to be eliminated view by view:
  // left to full refits, as residuals that belong to no view.
  for (double* b : rp->NuisanceBlocks()) {
    if (problem->HasParameterBlock(b) &&
        !problem->IsParameterBlockConstant(b)) {
      return;
    }
  }
  const std::vector<BlockTag>& tags = rp->block_tags();
  if (static_cast<int>(tags.size()) != problem->NumResidualBlocks()) return;
  const FreeParameters free = FreeParametersOf(problem);
  if (free.size == 0) return;
  const int kept = static_cast<int>(steps->size());
  ViewNormalEquations normal;
  if (!AccumulateViewNormalEquations(tags, step_of, kept, free, problem,
                                     &normal)) {
    return;
  }
  const Eigen::LLT<Eigen::MatrixXd> h_factor(normal.h);
  if (h_factor.info() != Eigen::Success) return;

  // The parameters as solved, restored after each step is read out.
  std::vector<std::vector<double>> saved;
  for (double* b : free.blocks) {
    saved.emplace_back(b, b + problem->ParameterBlockSize(b));
  }
  Eigen::VectorXd delta;
  for (int s = 0; s < kept; ++s) {
    LeaveOneOutStep& step = (*steps)[s];
    if (!FormStep(h_factor, normal.h, normal.h_view[s], normal.g_view[s],
                  kept, variance_scale, &step, &delta)) {
      continue;
    }
    ReadOutStep(free, saved, delta, rp, problem, &step);
  }
}

}  // namespace internal
}  // namespace handeye
