#include "refine/internal/leave_one_out_steps.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <Eigen/Dense>
#include <ceres/ceres.h>

namespace handeye {
namespace internal {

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

  ceres::Problem::EvaluateOptions evaluate;
  std::vector<double*> blocks;
  problem->GetParameterBlocks(&blocks);
  std::vector<int> offsets;
  int n = 0;
  for (double* b : blocks) {
    if (problem->IsParameterBlockConstant(b)) continue;
    const int size = problem->ParameterBlockTangentSize(b);
    if (size == 0) continue;
    evaluate.parameter_blocks.push_back(b);
    offsets.push_back(n);
    n += size;
  }
  if (n == 0) return;
  std::vector<int> row_view;
  for (const BlockTag& tag : tags) {
    evaluate.residual_blocks.push_back(tag.id);
    const int rows =
        problem->GetCostFunctionForResidualBlock(tag.id)->num_residuals();
    row_view.insert(row_view.end(), rows, tag.view);
  }
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  if (!problem->Evaluate(evaluate, &cost, &residuals, nullptr, &crs) ||
      static_cast<int>(row_view.size()) != crs.num_rows) {
    return;
  }

  // H, and per view H_v and g_v = J_v^T r_v.
  const size_t num_steps = steps->size();
  std::vector<Eigen::MatrixXd> h_view(num_steps,
                                      Eigen::MatrixXd::Zero(n, n));
  std::vector<Eigen::VectorXd> g_view(num_steps, Eigen::VectorXd::Zero(n));
  Eigen::VectorXd a(n);
  for (int r = 0; r < crs.num_rows; ++r) {
    const int view = row_view[r];
    if (view < 0 || step_of[view] < 0) return;
    a.setZero();
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      a[crs.cols[k]] = crs.values[k];
    }
    const int s = step_of[view];
    h_view[s].selfadjointView<Eigen::Lower>().rankUpdate(a);
    g_view[s] += a * residuals[r];
  }
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::MatrixXd& hv : h_view) {
    const Eigen::MatrixXd symmetric = hv.selfadjointView<Eigen::Lower>();
    hv = symmetric;
    h += hv;
  }
  if (Eigen::LLT<Eigen::MatrixXd>(h).info() != Eigen::Success) return;
  const int kept = static_cast<int>(num_steps);

  // The parameters as solved, restored after each step is read out.
  std::vector<std::vector<double>> saved;
  for (double* b : evaluate.parameter_blocks) {
    saved.emplace_back(b, b + problem->ParameterBlockSize(b));
  }
  for (size_t s = 0; s < num_steps; ++s) {
    LeaveOneOutStep& step = (*steps)[s];
    const Eigen::MatrixXd rest = h - h_view[s];
    const Eigen::LLT<Eigen::MatrixXd> llt(rest);
    if (llt.info() != Eigen::Success) continue;
    // Leverage: the largest eigenvalue of H^-1 H_v (generalised symmetric
    // problem H_v x = lambda H x).
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eigen(
        h_view[s], h, Eigen::EigenvaluesOnly);
    if (eigen.info() != Eigen::Success) continue;
    step.leverage = eigen.eigenvalues().maxCoeff();
    const Eigen::VectorXd delta = llt.solve(g_view[s]);
    if (!delta.allFinite()) continue;
    step.cook = delta.dot(h * delta) / (n * std::max(variance_scale, 1e-300));
    step.influential = !(step.leverage <= kLeaveOneOutMaxLeverage) ||
                       !(step.cook <= std::max(kLeaveOneOutMaxCook / kept,
                                               kLeaveOneOutMinCook));
    bool applied = true;
    for (size_t b = 0; b < evaluate.parameter_blocks.size(); ++b) {
      double* values = evaluate.parameter_blocks[b];
      const ceres::Manifold* manifold = problem->GetManifold(values);
      std::vector<double> plus(saved[b].size());
      if (manifold != nullptr) {
        applied &= manifold->Plus(saved[b].data(), delta.data() + offsets[b],
                                  plus.data());
      } else {
        for (size_t i = 0; i < plus.size(); ++i) {
          plus[i] = saved[b][i] + delta[offsets[b] + i];
        }
      }
      std::copy(plus.begin(), plus.end(), values);
    }
    if (applied) {
      RefineResult at;
      rp->FillResult(&at);
      step.ok = true;
      step.robot_side = at.robot_side;
      step.world_side = at.world_side;
      step.robot = at.robot;
      step.dh_offsets = at.dh_offsets;
      step.camera = at.camera;
    }
    for (size_t b = 0; b < evaluate.parameter_blocks.size(); ++b) {
      std::copy(saved[b].begin(), saved[b].end(),
                evaluate.parameter_blocks[b]);
    }
  }
}

}  // namespace internal
}  // namespace handeye
