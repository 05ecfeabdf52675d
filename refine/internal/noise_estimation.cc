#include "refine/internal/noise_estimation.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <Eigen/Dense>
#include <ceres/ceres.h>

#include "core/rotation.h"
#include "core/statistics.h"

namespace handeye {
namespace internal {

namespace {

// Smallest sigma of each group (SI; px for the corners): keeps a component
// that the data drive to zero well posed.
double Floor(const RefineOptions& options, int group) {
  return group == kPixelGroup ? options.min_pixel_sigma : 1e-7;
}

// The dense form of BlockLeverages (any sparsity): N^+ from the
// eigen-decomposition of N = J^T J.
bool DenseLeverages(const ceres::CRSMatrix& crs, int shared,
                    const std::vector<int>& sizes,
                    std::vector<double>* leverage, double* log_det) {
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      jacobian(r, crs.cols[k]) = crs.values[k];
    }
  }
  // A pseudo-inverse: directions the data leave free count for nothing.
  const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(normal);
  if (eigen.info() != Eigen::Success) return false;
  const Eigen::VectorXd& values = eigen.eigenvalues();
  const double tolerance =
      values.size() > 0 ? 1e-12 * values.cwiseAbs().maxCoeff() : 0.0;
  Eigen::VectorXd inv_sqrt = Eigen::VectorXd::Zero(values.size());
  for (int i = 0; i < values.size(); ++i) {
    if (values[i] > tolerance) inv_sqrt[i] = 1.0 / std::sqrt(values[i]);
  }
  const Eigen::MatrixXd whitened =
      inv_sqrt.asDiagonal() * (eigen.eigenvectors().transpose() *
                               jacobian.transpose());
  leverage->assign(crs.num_rows, 0.0);
  for (int r = 0; r < crs.num_rows; ++r) {
    (*leverage)[r] = whitened.col(r).squaredNorm();
  }
  *log_det = 0.0;
  int column = shared;
  for (int t : sizes) {
    Eigen::LLT<Eigen::MatrixXd> llt(normal.block(column, column, t, t));
    if (llt.info() == Eigen::Success) {
      for (int i = 0; i < t; ++i) {
        *log_det += 2.0 * std::log(llt.matrixL()(i, i));
      }
    }
    column += t;
  }
  return true;
}

// The leverages h_i = j_i N^+ j_i^T of the rows of `crs` (columns: `shared`
// shared coordinates, then the nuisance blocks of `sizes`; a row touches at
// most one nuisance block) and log det of the nuisance blocks of N.
//
// N is an arrow matrix: A (shared), B_v (shared x view v), D_v (view v).
// With the Schur complement S = A - sum_v B_v D_v^-1 B_v^T, a row j = [a,
// c] of view v has h = w^T S^+ w + c^T D_v^-1 c, w = a - B_v D_v^-1 c: the
// same numbers as the dense N^+ at O(rows p^2) instead of O((p + sum
// t_v)^3 + rows (p + sum t_v)^2). Falls back to the dense pseudo-inverse
// when a view block is singular.
bool BlockLeverages(const ceres::CRSMatrix& crs, int shared,
                    const std::vector<int>& sizes,
                    std::vector<double>* leverage, double* log_det) {
  const int p = shared;
  const int views = static_cast<int>(sizes.size());
  std::vector<int> start(views);
  int columns = p;
  for (int v = 0; v < views; ++v) {
    start[v] = columns;
    columns += sizes[v];
  }
  auto view_of = [&](int col) {
    return static_cast<int>(std::upper_bound(start.begin(), start.end(),
                                             col) -
                            start.begin() - 1);
  };
  Eigen::MatrixXd a_block = Eigen::MatrixXd::Zero(p, p);
  std::vector<Eigen::MatrixXd> b(views), d(views);
  for (int v = 0; v < views; ++v) {
    b[v] = Eigen::MatrixXd::Zero(p, sizes[v]);
    d[v] = Eigen::MatrixXd::Zero(sizes[v], sizes[v]);
  }
  std::vector<int> row_view(crs.num_rows, -1);
  std::vector<Eigen::VectorXd> row_a(crs.num_rows), row_c(crs.num_rows);
  bool dense = false;
  for (int r = 0; r < crs.num_rows; ++r) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(p);
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      const int col = crs.cols[k];
      if (col < p) {
        a[col] = crs.values[k];
        continue;
      }
      const int v = view_of(col);
      if (row_view[r] >= 0 && row_view[r] != v) dense = true;
      if (row_view[r] < 0) {
        row_view[r] = v;
        row_c[r] = Eigen::VectorXd::Zero(sizes[v]);
      }
      row_c[r][col - start[v]] = crs.values[k];
    }
    a_block.noalias() += a * a.transpose();
    if (row_view[r] >= 0) {
      const int v = row_view[r];
      b[v].noalias() += a * row_c[r].transpose();
      d[v].noalias() += row_c[r] * row_c[r].transpose();
    }
    row_a[r] = std::move(a);
  }
  *log_det = 0.0;
  std::vector<Eigen::MatrixXd> d_inverse(views), gain(views);
  Eigen::MatrixXd schur = a_block;
  for (int v = 0; v < views && !dense; ++v) {
    Eigen::LLT<Eigen::MatrixXd> llt(d[v]);
    if (llt.info() != Eigen::Success) {
      dense = true;
      break;
    }
    for (int i = 0; i < sizes[v]; ++i) {
      *log_det += 2.0 * std::log(llt.matrixL()(i, i));
    }
    d_inverse[v] = llt.solve(Eigen::MatrixXd::Identity(sizes[v], sizes[v]));
    gain[v] = b[v] * d_inverse[v];
    schur.noalias() -= gain[v] * b[v].transpose();
  }
  leverage->assign(crs.num_rows, 0.0);
  if (dense) return DenseLeverages(crs, shared, sizes, leverage, log_det);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(schur);
  if (eigen.info() != Eigen::Success) return false;
  const Eigen::VectorXd& values = eigen.eigenvalues();
  const double tolerance =
      p > 0 ? 1e-12 * std::max(values.cwiseAbs().maxCoeff(),
                               a_block.diagonal().maxCoeff())
            : 0.0;
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(p);
  for (int i = 0; i < p; ++i) {
    if (values[i] > tolerance) inverse[i] = 1.0 / values[i];
  }
  const Eigen::MatrixXd schur_inverse = eigen.eigenvectors() *
                                        inverse.asDiagonal() *
                                        eigen.eigenvectors().transpose();
  for (int r = 0; r < crs.num_rows; ++r) {
    const int v = row_view[r];
    if (v < 0) {
      (*leverage)[r] = row_a[r].dot(schur_inverse * row_a[r]);
      continue;
    }
    const Eigen::VectorXd w = row_a[r] - gain[v] * row_c[r];
    (*leverage)[r] = w.dot(schur_inverse * w) +
                     row_c[r].dot(d_inverse[v] * row_c[r]);
  }
  return true;
}

}  // namespace

double GroupStatistics::MinusTwoLogLikelihood(
    const double sigma[kNumGroups]) const {
  double value = log_det_nuisance;
  for (int k = 0; k < kNumGroups; ++k) {
    if (rows[k] == 0) continue;
    value += rows[k] * std::log(sigma[k] * sigma[k]) + ss[k];
  }
  return value;
}

bool ComputeGroupStatistics(ceres::Problem* problem,
                            const std::vector<TaggedBlock>& tagged,
                            const std::vector<double*>& nuisance_list,
                            GroupStatistics* statistics) {
  *statistics = GroupStatistics();
  const std::set<double*> nuisance(nuisance_list.begin(),
                                   nuisance_list.end());
  ceres::Problem::EvaluateOptions evaluate;
  std::vector<double*> blocks;
  problem->GetParameterBlocks(&blocks);
  std::vector<double*> nuisance_free;
  for (double* b : blocks) {
    if (problem->IsParameterBlockConstant(b) ||
        problem->ParameterBlockTangentSize(b) == 0) {
      continue;
    }
    if (nuisance.count(b)) {
      nuisance_free.push_back(b);
    } else {
      evaluate.parameter_blocks.push_back(b);
    }
  }
  int shared = 0;
  for (double* b : evaluate.parameter_blocks) {
    shared += problem->ParameterBlockTangentSize(b);
  }
  std::vector<int> nuisance_sizes;
  for (double* b : nuisance_free) {
    evaluate.parameter_blocks.push_back(b);
    nuisance_sizes.push_back(problem->ParameterBlockTangentSize(b));
  }
  std::vector<int> row_group;
  for (const auto& [id, kind] : tagged) {
    evaluate.residual_blocks.push_back(id);
    switch (kind) {
      case kCornerBlock:
        row_group.insert(
            row_group.end(),
            problem->GetCostFunctionForResidualBlock(id)->num_residuals(),
            kPixelGroup);
        break;
      case kJointPriorBlock:
        row_group.insert(
            row_group.end(),
            problem->GetCostFunctionForResidualBlock(id)->num_residuals(),
            kRobotJointGroup);
        break;
      case kPosePriorBlock:
        row_group.insert(row_group.end(), 3, kRobotRotationGroup);
        row_group.insert(row_group.end(), 3, kRobotTranslationGroup);
        break;
      case kPoseObservationBlock:
        row_group.insert(row_group.end(), 3, kPoseRotationGroup);
        row_group.insert(row_group.end(), 3, kPoseTranslationGroup);
        break;
    }
  }
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  if (!problem->Evaluate(evaluate, &cost, &residuals, nullptr, &crs)) {
    return false;
  }
  if (static_cast<int>(residuals.size()) !=
      static_cast<int>(row_group.size())) {
    return false;
  }
  std::vector<double> leverage;
  if (!BlockLeverages(crs, shared, nuisance_sizes, &leverage,
                      &statistics->log_det_nuisance)) {
    return false;
  }
  for (size_t i = 0; i < row_group.size(); ++i) {
    const int k = row_group[i];
    statistics->ss[k] += residuals[i] * residuals[i];
    statistics->redundancy[k] += 1.0 - leverage[i];
    ++statistics->rows[k];
  }
  return true;
}

bool EstimateVarianceComponents(const RefineOptions& options,
                                const NoiseConfig& config,
                                const VarianceSteps& steps,
                                double sigma[kNumGroups],
                                GroupStatistics* statistics,
                                int* iterations) {
  *iterations = 0;
  for (int pass = 0;; ++pass) {
    if (!steps.statistics(statistics)) return false;
    if (pass >= options.max_variance_iterations) break;
    double largest_change = 0.0;
    double updated[kNumGroups];
    for (int k = 0; k < kNumGroups; ++k) {
      updated[k] = sigma[k];
      if (!config.estimate[k] || statistics->rows[k] == 0 ||
          !(statistics->redundancy[k] > 1e-9)) {
        continue;
      }
      const double factor =
          std::sqrt(statistics->ss[k] / statistics->redundancy[k]);
      updated[k] = std::max(updated[k] * factor, Floor(options, k));
      largest_change =
          std::max(largest_change, std::abs(updated[k] / sigma[k] - 1.0));
    }
    if (largest_change < 0.01) break;
    for (int k = 0; k < kNumGroups; ++k) sigma[k] = updated[k];
    if (!steps.resolve(sigma)) return false;
    ++*iterations;
  }
  return true;
}

double NullLikelihood(const double sigma[kNumGroups], const NoiseConfig& noise,
                      const GroupStatistics& s) {
  double value = s.log_det_nuisance;
  for (int k = 0; k < kNumGroups; ++k) {
    if (s.rows[k] == 0) continue;
    if (noise.estimate[k] && s.ss[k] > 0.0) {
      value += s.rows[k] * std::log(sigma[k] * sigma[k] * s.ss[k] / s.rows[k]) +
               s.rows[k];
    } else {
      value += s.rows[k] * std::log(sigma[k] * sigma[k]) + s.ss[k];
    }
  }
  return value;
}

std::vector<NoiseComponent> Components(const double sigma[kNumGroups],
                                       const NoiseConfig& config,
                                       const GroupStatistics& statistics) {
  static const char* const kNames[kNumGroups] = {
      "pixel",          "robot_joint",      "robot_rotation",
      "robot_translation", "pose_rotation", "pose_translation"};
  static const char* const kUnits[kNumGroups] = {"px",  "deg", "deg",
                                                 "mm",  "deg", "mm"};
  static const double kScale[kNumGroups] = {1.0,       kRadToDeg, kRadToDeg,
                                            1e3,       kRadToDeg, 1e3};
  std::vector<NoiseComponent> out;
  for (int k = 0; k < kNumGroups; ++k) {
    if (statistics.rows[k] == 0) continue;
    NoiseComponent c;
    c.name = kNames[k];
    c.unit = kUnits[k];
    c.sigma = sigma[k] * kScale[k];
    c.estimated = config.estimate[k];
    c.observations = statistics.rows[k];
    c.redundancy = statistics.redundancy[k];
    if (c.estimated && c.redundancy > 0.0) {
      c.std = c.sigma / std::sqrt(2.0 * c.redundancy);
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace internal
}  // namespace handeye
