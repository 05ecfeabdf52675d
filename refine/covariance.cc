#include "refine/covariance.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <ceres/crs_matrix.h>
#include <glog/logging.h>

#include "refine/internal/covariance_report.h"

namespace handeye {

namespace {

// Fails when (s_min / s_max)^2 of the Jacobian over every free parameter
// block (those of interest first) is below `min_reciprocal_condition`: the
// test ceres::Covariance's DENSE_SVD applies to J^T J. Otherwise fills
// *covariance with the leading `dimension` rows and columns of
// (J^T J)^-1 = V S^-2 V^T from the same SVD (what ceres::Covariance's
// DENSE_SVD computes, without evaluating and decomposing J again).
bool CheckRank(ceres::Problem* problem,
               const std::vector<const double*>& of_interest,
               const std::vector<std::string>& labels,
               double min_reciprocal_condition, int dimension,
               Eigen::MatrixXd* covariance, std::string* message) {
  ceres::Problem::EvaluateOptions evaluate_options;
  for (const double* b : of_interest) {
    evaluate_options.parameter_blocks.push_back(const_cast<double*>(b));
  }
  std::vector<double*> all;
  problem->GetParameterBlocks(&all);
  for (double* b : all) {
    if (problem->IsParameterBlockConstant(b) ||
        std::find(of_interest.begin(), of_interest.end(), b) !=
            of_interest.end()) {
      continue;
    }
    evaluate_options.parameter_blocks.push_back(b);
  }
  ceres::CRSMatrix crs;
  double cost = 0.0;
  if (!problem->Evaluate(evaluate_options, &cost, nullptr, nullptr, &crs)) {
    *message = "the Jacobian could not be evaluated";
    return false;
  }
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      j(r, crs.cols[k]) = crs.values[k];
    }
  }
  if (j.rows() < j.cols()) {
    *message = "the covariance is rank deficient: fewer residuals (" +
               std::to_string(j.rows()) + ") than free parameters (" +
               std::to_string(j.cols()) + ")";
    return false;
  }
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  const double ratio = s[s.size() - 1] / s[0];
  if (s[0] > 0.0 && ratio * ratio >= min_reciprocal_condition) {
    const Eigen::MatrixXd v = svd.matrixV().topRows(dimension);
    *covariance =
        v * s.cwiseAbs2().cwiseInverse().asDiagonal() * v.transpose();
    return true;
  }
  // Name the labelled parameter that dominates the weakest direction.
  const Eigen::VectorXd v = svd.matrixV().col(s.size() - 1);
  int top = 0;
  for (int i = 1; i < static_cast<int>(labels.size()); ++i) {
    if (std::abs(v[i]) > std::abs(v[top])) top = i;
  }
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer),
                " (reciprocal condition number %.3g)", ratio * ratio);
  *message =
      "the covariance is rank deficient: the data do not determine every "
      "free parameter" + std::string(buffer) +
      (labels.empty() ? std::string()
                      : "; the weakest direction involves " + labels[top]);
  return false;
}

// Resets *report and names its rows: the free coordinates of the blocks of
// `blocks` that are free in `problem`, in order (their values into
// report->parameters); a pose keeps the labels of its held coordinates
// (zero rows and columns), a Euclidean block lists its free ones.
// *tangent_index gets, per row, its tangent column or -1 (held). Returns
// the tangent dimension of those blocks; with none, *report says "no free
// parameters" and is complete.
int DescribeBlocks(ceres::Problem* problem,
                   const std::vector<LabeledBlock>& blocks,
                   std::vector<const double*>* parameter_blocks,
                   std::vector<const LabeledBlock*>* used,
                   std::vector<int>* tangent_index,
                   CovarianceReport* report) {
  *report = CovarianceReport();
  int dimension = 0;
  int next_tangent = 0;
  for (const LabeledBlock& block : blocks) {
    if (block.NumFree() == 0 ||
        !problem->HasParameterBlock(block.values_ptr) ||
        problem->IsParameterBlockConstant(block.values_ptr)) {
      continue;
    }
    parameter_blocks->push_back(block.values_ptr);
    used->push_back(&block);
    dimension += problem->ParameterBlockTangentSize(block.values_ptr);
    const bool pose = block.kind == LabeledBlock::Kind::kPose;
    for (size_t c = 0; c < block.free.size(); ++c) {
      if (!block.free[c] && !pose) continue;
      tangent_index->push_back(block.free[c] ? next_tangent++ : -1);
      report->labels.push_back(block.names[c]);
      ParameterUncertainty p;
      p.name = block.names[c];
      p.value = block.values[c] * block.to_human[c];
      p.unit = block.units[c];
      report->parameters.push_back(p);
    }
  }
  if (dimension == 0) {
    report->status = "ok";
    report->message = "no free parameters";
  }
  return dimension;
}

// report->covariance from the free coordinates' covariance `c` (tangent
// order) scaled by options.variance_scale, held rows and columns zero; then
// its correlations, standard deviations and high correlations (rows as
// DescribeBlocks named them); status "ok".
void FillFromCovariance(const CovarianceOptions& options,
                        const std::vector<const LabeledBlock*>& used,
                        const std::vector<int>& tangent_index,
                        const Eigen::MatrixXd& c, CovarianceReport* report);

}  // namespace

bool ComputeCovariance(ceres::Problem* problem,
                       const std::vector<LabeledBlock>& blocks,
                       const CovarianceOptions& options,
                       CovarianceReport* report) {
  CHECK(problem != nullptr);
  CHECK(report != nullptr);
  std::vector<const double*> parameter_blocks;
  std::vector<const LabeledBlock*> used;
  std::vector<int> tangent_index;
  const int dimension = DescribeBlocks(problem, blocks, &parameter_blocks,
                                       &used, &tangent_index, report);
  if (dimension == 0) return true;

  // The rank check and the covariance from one SVD of the Jacobian of every
  // free block (ours first); a rank-deficient problem names its weakest
  // direction. Dense: the problems are small (tens of parameters plus
  // per-view nuisance blocks).
  Eigen::MatrixXd c;
  std::vector<std::string> free_labels;
  for (size_t i = 0; i < tangent_index.size(); ++i) {
    if (tangent_index[i] >= 0) free_labels.push_back(report->labels[i]);
  }
  if (!CheckRank(problem, parameter_blocks, free_labels,
                 options.min_reciprocal_condition_number, dimension, &c,
                 &report->message)) {
    report->status = "rank_deficient";
    return false;
  }
  FillFromCovariance(options, used, tangent_index, c, report);
  return true;
}

bool ReportCovariance(ceres::Problem* problem,
                      const std::vector<LabeledBlock>& blocks,
                      const CovarianceOptions& options,
                      const Eigen::MatrixXd& covariance,
                      CovarianceReport* report) {
  CHECK(problem != nullptr);
  CHECK(report != nullptr);
  std::vector<const double*> parameter_blocks;
  std::vector<const LabeledBlock*> used;
  std::vector<int> tangent_index;
  const int dimension = DescribeBlocks(problem, blocks, &parameter_blocks,
                                       &used, &tangent_index, report);
  if (dimension == 0) return true;
  CHECK_EQ(covariance.rows(), dimension);
  CHECK_EQ(covariance.cols(), dimension);
  FillFromCovariance(options, used, tangent_index, covariance, report);
  return true;
}

namespace {

void FillFromCovariance(const CovarianceOptions& options,
                        const std::vector<const LabeledBlock*>& used,
                        const std::vector<int>& tangent_index,
                        const Eigen::MatrixXd& c, CovarianceReport* report) {
  const int dimension = static_cast<int>(tangent_index.size());
  report->covariance = Eigen::MatrixXd::Zero(dimension, dimension);
  for (int i = 0; i < dimension; ++i) {
    for (int j = 0; j < dimension; ++j) {
      if (tangent_index[i] >= 0 && tangent_index[j] >= 0) {
        report->covariance(i, j) =
            options.variance_scale * c(tangent_index[i], tangent_index[j]);
      }
    }
  }
  report->correlation = Eigen::MatrixXd::Identity(dimension, dimension);
  const Eigen::VectorXd variances = report->covariance.diagonal();
  for (int i = 0; i < dimension; ++i) {
    for (int j = 0; j < dimension; ++j) {
      const double d = std::sqrt(variances[i] * variances[j]);
      if (i != j && d > 0.0) {
        report->correlation(i, j) = report->covariance(i, j) / d;
      }
    }
  }
  int k = 0;
  for (const LabeledBlock* block : used) {
    const bool pose = block->kind == LabeledBlock::Kind::kPose;
    for (size_t ci = 0; ci < block->free.size(); ++ci) {
      if (!block->free[ci] && !pose) continue;
      report->parameters[k].std =
          std::sqrt(std::max(0.0, variances[k])) * block->to_human[ci];
      ++k;
    }
  }
  for (int i = 0; i < dimension; ++i) {
    for (int j = i + 1; j < dimension; ++j) {
      if (std::abs(report->correlation(i, j)) > options.correlation_threshold) {
        report->high_correlations.push_back(
            {report->labels[i], report->labels[j], report->correlation(i, j)});
      }
    }
  }
  report->status = "ok";
}

}  // namespace

Eigen::Vector3d ThreeSigmaSemiAxesMm(const Eigen::Matrix3d& covariance,
                                     Eigen::Matrix3d* axes) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(
      0.5 * (covariance + covariance.transpose()));
  // Eigen sorts ascending; report descending.
  Eigen::Vector3d semi_axes;
  Eigen::Matrix3d directions;
  for (int i = 0; i < 3; ++i) {
    semi_axes[i] =
        3.0 * std::sqrt(std::max(0.0, eigen.eigenvalues()[2 - i])) * 1e3;
    directions.col(i) = eigen.eigenvectors().col(2 - i);
  }
  if (axes != nullptr) *axes = directions;
  return semi_axes;
}

}  // namespace handeye
