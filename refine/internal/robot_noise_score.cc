#include "refine/internal/robot_noise_score.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <memory>
#include <vector>

#include <Eigen/Dense>
#include <ceres/ceres.h>

namespace handeye {
namespace internal {

namespace {

// What one view contributes: its observation rows' products with the
// correction columns, and the correction priors' Jacobian (u = L d, u in
// units of the prior's sigma).
struct ViewTerms {
  int t = 0;
  Eigen::MatrixXd shared_cross;  // J_s^T C (p x t)
  Eigen::VectorXd cross_e;       // C^T e
  Eigen::MatrixXd gram;          // C^T C
  std::map<int, Eigen::MatrixXd> gram_by_group;
  Eigen::MatrixXd prior;         // L (t x t)
  std::vector<int> component;    // per row of L: the robot group
  int prior_rows = 0;
};

}  // namespace

bool CorrectionScore(ceres::Problem* problem,
                     const std::vector<double*>& corrections,
                     const ScoreRows& rows, double* statistic) {
  *statistic = 0.0;
  ceres::Problem::EvaluateOptions evaluate;
  std::vector<double*> blocks;
  problem->GetParameterBlocks(&blocks);
  std::vector<double*> nuisance_free;
  for (double* b : corrections) {
    if (problem->HasParameterBlock(b) &&
        !problem->IsParameterBlockConstant(b)) {
      nuisance_free.push_back(b);
    }
  }
  const std::set<double*> nuisance(nuisance_free.begin(),
                                   nuisance_free.end());
  for (double* b : blocks) {
    if (problem->IsParameterBlockConstant(b) ||
        problem->ParameterBlockTangentSize(b) == 0 || nuisance.count(b)) {
      continue;
    }
    evaluate.parameter_blocks.push_back(b);
  }
  int p = 0;
  for (double* b : evaluate.parameter_blocks) {
    p += problem->ParameterBlockTangentSize(b);
  }
  // Column ranges of the nuisance blocks.
  std::vector<int> start, size;
  int columns = p;
  for (double* b : nuisance_free) {
    evaluate.parameter_blocks.push_back(b);
    start.push_back(columns);
    size.push_back(problem->ParameterBlockTangentSize(b));
    columns += size.back();
  }
  if (nuisance_free.empty() || p == 0) return false;

  evaluate.residual_blocks = rows.residual_blocks;
  const std::vector<int>& row_group = rows.row_group;
  const std::vector<bool>& row_prior = rows.row_prior;
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  if (!problem->Evaluate(evaluate, &cost, &residuals, nullptr, &crs) ||
      residuals.size() != row_group.size()) {
    return false;
  }

  // The column of every nuisance entry: its view and offset there.
  std::vector<int> column_view(columns - p), column_offset(columns - p);
  int max_t = 0;
  for (size_t v = 0; v < start.size(); ++v) {
    for (int i = 0; i < size[v]; ++i) {
      column_view[start[v] - p + i] = static_cast<int>(v);
      column_offset[start[v] - p + i] = i;
    }
    max_t = std::max(max_t, size[v]);
  }
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(p, p);
  std::vector<ViewTerms> views(nuisance_free.size());
  for (size_t v = 0; v < views.size(); ++v) {
    const int t = size[v];
    views[v].t = t;
    views[v].shared_cross = Eigen::MatrixXd::Zero(p, t);
    views[v].cross_e = Eigen::VectorXd::Zero(t);
    views[v].gram = Eigen::MatrixXd::Zero(t, t);
    views[v].prior = Eigen::MatrixXd::Zero(t, t);
  }
  std::map<int, int> group_rows;
  // One row's shared part `a` and correction part `c` (the buffers are
  // reused: a row is a handful of entries).
  Eigen::VectorXd a = Eigen::VectorXd::Zero(p);
  Eigen::VectorXd c_buffer = Eigen::VectorXd::Zero(max_t);
  for (int r = 0; r < crs.num_rows; ++r) {
    a.setZero();
    int view = -1;
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      const int col = crs.cols[k];
      if (col < p) {
        a[col] = crs.values[k];
        continue;
      }
      const int v = column_view[col - p];
      if (view >= 0 && view != v) return false;  // two nuisance blocks
      if (view < 0) {
        view = v;
        c_buffer.head(size[v]).setZero();
      }
      c_buffer[column_offset[col - p]] = crs.values[k];
    }
    const int g = row_group[r];
    if (row_prior[r]) {
      if (view < 0) return false;
      ViewTerms& terms = views[view];
      if (terms.prior_rows >= terms.t) return false;
      terms.prior.row(terms.prior_rows++) = c_buffer.head(terms.t).transpose();
      terms.component.push_back(g);
      continue;
    }
    normal.selfadjointView<Eigen::Lower>().rankUpdate(a);
    ++group_rows[g];
    if (view < 0) continue;
    ViewTerms& terms = views[view];
    const auto c = c_buffer.head(terms.t);
    terms.shared_cross.noalias() += a * c.transpose();
    terms.cross_e += c * residuals[r];
    terms.gram.selfadjointView<Eigen::Lower>().rankUpdate(c);
    auto it = terms.gram_by_group.find(g);
    if (it == terms.gram_by_group.end()) {
      it = terms.gram_by_group
               .emplace(g, Eigen::MatrixXd::Zero(terms.t, terms.t))
               .first;
    }
    it->second.selfadjointView<Eigen::Lower>().rankUpdate(c);
  }
  // The rank updates filled the lower triangles.
  normal = normal.selfadjointView<Eigen::Lower>();
  for (ViewTerms& terms : views) {
    terms.gram = terms.gram.selfadjointView<Eigen::Lower>();
    for (auto& [g, gram_g] : terms.gram_by_group) {
      gram_g = gram_g.selfadjointView<Eigen::Lower>();
    }
  }

  // N_s^+ (directions the data leave free count for nothing).
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(normal);
  if (eigen.info() != Eigen::Success) return false;
  const Eigen::VectorXd& values = eigen.eigenvalues();
  const double tolerance = 1e-12 * values.cwiseAbs().maxCoeff();
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(p);
  for (int i = 0; i < p; ++i) {
    if (values[i] > tolerance) inverse[i] = 1.0 / values[i];
  }
  const Eigen::MatrixXd normal_inverse = eigen.eigenvectors() *
                                         inverse.asDiagonal() *
                                         eigen.eigenvectors().transpose();

  // Per robot component: the score, its information, and the terms of the
  // information that the groups' own sigmas take.
  std::map<int, double> score, information;
  std::map<int, std::map<int, double>> with_group;
  for (ViewTerms& terms : views) {
    if (terms.prior_rows != terms.t) return false;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(terms.prior);
    if (!lu.isInvertible()) return false;
    const Eigen::MatrixXd l_inverse = lu.inverse();
    // In the prior's units: C~ = C L^-1.
    const Eigen::VectorXd ce = l_inverse.transpose() * terms.cross_e;
    const Eigen::MatrixXd gram =
        l_inverse.transpose() * terms.gram * l_inverse;
    const Eigen::MatrixXd cross = terms.shared_cross * l_inverse;
    const Eigen::MatrixXd hat = cross.transpose() * normal_inverse * cross;
    std::map<int, std::vector<int>> members;
    for (int i = 0; i < terms.t; ++i) {
      members[terms.component[i]].push_back(i);
    }
    for (const auto& [k, index] : members) {
      double u = 0.0, f = 0.0;
      for (int i : index) {
        u += ce[i] * ce[i] - gram(i, i) + hat(i, i);
        for (int j : index) f += gram(i, j) * gram(i, j);
      }
      score[k] += 0.5 * u;
      information[k] += 0.5 * f;
      for (const auto& [g, gram_g] : terms.gram_by_group) {
        const Eigen::MatrixXd w = l_inverse.transpose() * gram_g * l_inverse;
        double trace = 0.0;
        for (int i : index) trace += w(i, i);
        with_group[k][g] += 0.5 * trace;
      }
    }
  }
  for (const auto& [k, u] : score) {
    double info = information[k];
    for (const auto& [g, cross_info] : with_group[k]) {
      const int n = group_rows[g];
      if (n > 0) info -= cross_info * cross_info / (0.5 * n);
    }
    if (!(info > 0.0)) return false;
    const double z = u / std::sqrt(info);
    if (z > 0.0) *statistic += z * z;
  }
  return std::isfinite(*statistic);
}


bool RobotNoiseScore(const Dataset& dataset, const RefineOptions& options,
                     const RefinementProblem& solved, double pixel_sigma,
                     RobotNoise robot, double* statistic) {
  *statistic = 0.0;
  RefinementProblem rp(dataset, options);
  if (robot == RobotNoise::kJoints) {
    rp.set_sigma(kRobotJointGroup, 1.0);
  } else {
    rp.set_sigma(kRobotRotationGroup, 1.0);
    rp.set_sigma(kRobotTranslationGroup, 1.0);
  }
  RefineSummary scratch;
  std::string error;
  RefineResult at;
  solved.FillResult(&at);
  if (!rp.Initialize({at.robot_side, at.world_side}, &scratch,
                     &error) ||
      !rp.AdoptState(solved)) {
    return false;
  }
  if (rp.has_corners()) {
    if (!(pixel_sigma > 0.0)) return false;
    rp.set_corner_sigma(pixel_sigma);
  }
  ceres::Problem problem;
  rp.Build(/*robust=*/false, &problem);

  // Per row: the observation group, or the robot group of a prior row.
  ScoreRows rows;
  for (const BlockTag& tag : rp.block_tags()) {
    rows.residual_blocks.push_back(tag.id);
    const int n =
        problem.GetCostFunctionForResidualBlock(tag.id)->num_residuals();
    std::vector<int>& row_group = rows.row_group;
    std::vector<bool>& row_prior = rows.row_prior;
    switch (tag.kind) {
      case kCornerBlock:
        row_group.insert(row_group.end(), n, kPixelGroup);
        row_prior.insert(row_prior.end(), n, false);
        break;
      case kJointPriorBlock:
        row_group.insert(row_group.end(), n, kRobotJointGroup);
        row_prior.insert(row_prior.end(), n, true);
        break;
      case kPosePriorBlock:
        row_group.insert(row_group.end(), 3, kRobotRotationGroup);
        row_group.insert(row_group.end(), 3, kRobotTranslationGroup);
        row_prior.insert(row_prior.end(), 6, true);
        break;
      case kPoseObservationBlock:
        row_group.insert(row_group.end(), 3, kPoseRotationGroup);
        row_group.insert(row_group.end(), 3, kPoseTranslationGroup);
        row_prior.insert(row_prior.end(), 6, false);
        break;
    }
  }
  return CorrectionScore(&problem, rp.NuisanceBlocks(), rows, statistic);
}

}  // namespace internal
}  // namespace handeye
