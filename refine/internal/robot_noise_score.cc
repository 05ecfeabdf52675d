#include "refine/internal/robot_noise_score.h"

#include <algorithm>
#include <cmath>
#include <map>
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

using RowMajor =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Where each free block's tangent columns go: the correction block of a
// view (its index, and its tangent size), or the shared columns of A at an
// offset (p of them).
struct BlockColumns {
  const std::map<const double*, int>* correction_view;
  const std::map<const double*, int>* shared_offset;
  const std::vector<int>* size;
  int p = 0;
};

// One residual block's Jacobian in the tangent spaces (each manifold's
// PlusJacobian applied): *a_rows its shared columns, *c_rows its
// correction's (when *view >= 0), *e its residuals. False when it touches
// two corrections or cannot be evaluated.
bool BlockRows(ceres::Problem* problem, ceres::ResidualBlockId id,
               const BlockColumns& columns, Eigen::VectorXd* e,
               RowMajor* a_rows, RowMajor* c_rows, int* view) {
  const ceres::CostFunction* cost =
      problem->GetCostFunctionForResidualBlock(id);
  std::vector<double*> parameters;
  problem->GetParameterBlocksForResidualBlock(id, &parameters);
  const int m = cost->num_residuals();
  const int n_blocks = static_cast<int>(parameters.size());
  std::vector<RowMajor> ambient(n_blocks);
  std::vector<double*> jacobian_ptrs(n_blocks, nullptr);
  *view = -1;
  for (int j = 0; j < n_blocks; ++j) {
    const bool is_shared = columns.shared_offset->count(parameters[j]) > 0;
    const auto c = columns.correction_view->find(parameters[j]);
    if (c != columns.correction_view->end()) {
      if (*view >= 0 && *view != c->second) return false;  // two corrections
      *view = c->second;
    } else if (!is_shared) {
      continue;  // constant
    }
    ambient[j].resize(m, problem->ParameterBlockSize(parameters[j]));
    jacobian_ptrs[j] = ambient[j].data();
  }
  e->resize(m);
  if (!cost->Evaluate(parameters.data(), e->data(), jacobian_ptrs.data())) {
    return false;
  }
  a_rows->setZero(m, columns.p);
  if (*view >= 0) c_rows->setZero(m, (*columns.size)[*view]);
  RowMajor plus;
  for (int j = 0; j < n_blocks; ++j) {
    if (jacobian_ptrs[j] == nullptr) continue;
    const int tangent = problem->ParameterBlockTangentSize(parameters[j]);
    const ceres::Manifold* manifold = problem->GetManifold(parameters[j]);
    RowMajor in_tangent;
    if (manifold != nullptr) {
      plus.resize(ambient[j].cols(), tangent);
      if (!manifold->PlusJacobian(parameters[j], plus.data())) return false;
      in_tangent.noalias() = ambient[j] * plus;
    } else {
      in_tangent = ambient[j];
    }
    const auto s = columns.shared_offset->find(parameters[j]);
    if (s != columns.shared_offset->end()) {
      a_rows->middleCols(s->second, tangent) += in_tangent;
    } else {
      *c_rows += in_tangent;
    }
  }
  return true;
}

// The sums the statistic is formed from: the shared parameters' normal
// matrix N_s (p x p), each correction block's terms, and the rows of each
// observation group.
struct ScoreTerms {
  int p = 0;
  Eigen::MatrixXd normal;
  std::vector<ViewTerms> views;
  std::map<int, int> group_rows;
};

// Block by block over `rows`: false when a row touches two corrections, a
// prior row none, or the rows do not match the problem.
bool AccumulateScoreTerms(ceres::Problem* problem,
                          const std::vector<double*>& corrections,
                          const ScoreRows& rows, ScoreTerms* out) {
  // Where each free block's tangent columns go: the correction block of a
  // view (and its tangent size), or the shared columns of A at an offset.
  std::map<const double*, int> correction_view, shared_offset;
  std::vector<int> size;
  for (double* b : corrections) {
    if (problem->HasParameterBlock(b) &&
        !problem->IsParameterBlockConstant(b)) {
      correction_view[b] = static_cast<int>(size.size());
      size.push_back(problem->ParameterBlockTangentSize(b));
    }
  }
  std::vector<double*> blocks;
  problem->GetParameterBlocks(&blocks);
  int p = 0;
  for (double* b : blocks) {
    if (problem->IsParameterBlockConstant(b) ||
        problem->ParameterBlockTangentSize(b) == 0 ||
        correction_view.count(b)) {
      continue;
    }
    shared_offset[b] = p;
    p += problem->ParameterBlockTangentSize(b);
  }
  if (size.empty() || p == 0) return false;

  const std::vector<int>& row_group = rows.row_group;
  const std::vector<bool>& row_prior = rows.row_prior;
  out->p = p;
  out->normal = Eigen::MatrixXd::Zero(p, p);
  Eigen::MatrixXd& normal = out->normal;
  std::vector<ViewTerms>& views = out->views;
  views.resize(size.size());
  for (size_t v = 0; v < views.size(); ++v) {
    const int t = size[v];
    views[v].t = t;
    views[v].shared_cross = Eigen::MatrixXd::Zero(p, t);
    views[v].cross_e = Eigen::VectorXd::Zero(t);
    views[v].gram = Eigen::MatrixXd::Zero(t, t);
    views[v].prior = Eigen::MatrixXd::Zero(t, t);
  }
  std::map<int, int>& group_rows = out->group_rows;

  // Block by block, its rows as the dense A (shared columns) and C (its
  // correction's columns), so that the sums below are matrix products.
  const BlockColumns columns{&correction_view, &shared_offset, &size, p};
  Eigen::VectorXd e;
  RowMajor a_rows, c_rows;
  int row = 0;
  for (ceres::ResidualBlockId id : rows.residual_blocks) {
    const int m = problem->GetCostFunctionForResidualBlock(id)->num_residuals();
    if (row + m > static_cast<int>(row_group.size())) return false;
    int view = -1;
    if (!BlockRows(problem, id, columns, &e, &a_rows, &c_rows, &view)) {
      return false;
    }
    if (row_prior[row]) {
      if (view < 0) return false;
      ViewTerms& terms = views[view];
      for (int i = 0; i < m; ++i) {
        if (!row_prior[row + i] || terms.prior_rows >= terms.t) return false;
        terms.prior.row(terms.prior_rows++) = c_rows.row(i);
        terms.component.push_back(row_group[row + i]);
      }
      row += m;
      continue;
    }
    normal.selfadjointView<Eigen::Lower>().rankUpdate(a_rows.transpose());
    if (view >= 0) {
      ViewTerms& terms = views[view];
      terms.shared_cross.noalias() += a_rows.transpose() * c_rows;
      terms.cross_e.noalias() += c_rows.transpose() * e;
      terms.gram.selfadjointView<Eigen::Lower>().rankUpdate(
          c_rows.transpose());
    }
    // The block's rows by group (a pose observation has two).
    for (int i = 0; i < m;) {
      const int g = row_group[row + i];
      int end = i;
      while (end < m && row_group[row + end] == g) ++end;
      group_rows[g] += end - i;
      if (view >= 0) {
        ViewTerms& terms = views[view];
        auto it = terms.gram_by_group.find(g);
        if (it == terms.gram_by_group.end()) {
          it = terms.gram_by_group
                   .emplace(g, Eigen::MatrixXd::Zero(terms.t, terms.t))
                   .first;
        }
        it->second.selfadjointView<Eigen::Lower>().rankUpdate(
            c_rows.middleRows(i, end - i).transpose());
      }
      i = end;
    }
    row += m;
  }
  if (row != static_cast<int>(row_group.size())) return false;
  // The rank updates filled the lower triangles.
  normal = normal.selfadjointView<Eigen::Lower>();
  for (ViewTerms& terms : views) {
    terms.gram = terms.gram.selfadjointView<Eigen::Lower>();
    for (auto& [g, gram_g] : terms.gram_by_group) {
      gram_g = gram_g.selfadjointView<Eigen::Lower>();
    }
  }
  return true;
}

}  // namespace

bool CorrectionScore(ceres::Problem* problem,
                     const std::vector<double*>& corrections,
                     const ScoreRows& rows, double* statistic) {
  *statistic = 0.0;
  ScoreTerms sums;
  if (!AccumulateScoreTerms(problem, corrections, rows, &sums)) return false;
  const int p = sums.p;
  const Eigen::MatrixXd& normal = sums.normal;
  std::vector<ViewTerms>& views = sums.views;
  const std::map<int, int>& group_rows = sums.group_rows;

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
      const auto found = group_rows.find(g);
      const int n = found == group_rows.end() ? 0 : found->second;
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
  if (!rp.Initialize(RefinementProblem::InputOf(at), &scratch,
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
