#include "refine/internal/rig_noise.h"

#include <cmath>
#include <set>
#include <vector>

#include <Eigen/Dense>

#include "refine/internal/refinement_problem.h"
#include "refine/internal/robot_noise_score.h"

namespace handeye {
namespace internal {

double RigGroups::MinusTwoLogLikelihood(
    const double sigma[kRigGroups]) const {
  double value = log_det_nuisance;
  for (int g = 0; g < kRigGroups; ++g) {
    if (rows[g] > 0) value += rows[g] * std::log(sigma[g] * sigma[g]) + ss[g];
  }
  return value;
}

bool RigGroupStatistics(RigProblem& rp, ceres::Problem* problem,
                        RigGroups* groups) {
  *groups = RigGroups();
  ceres::Problem::EvaluateOptions evaluate;
  std::vector<int> row_group;
  for (const auto& [id, tag] : rp.tags()) {
    evaluate.residual_blocks.push_back(id);
    if (tag == 0) {
      row_group.insert(row_group.end(), {0, 0});
    } else if (tag == 1) {
      row_group.insert(row_group.end(), {1, 1, 1, 2, 2, 2});
    } else {
      row_group.insert(
          row_group.end(),
          problem->GetCostFunctionForResidualBlock(id)->num_residuals(), 3);
    }
  }
  std::vector<double*> blocks;
  problem->GetParameterBlocks(&blocks);
  const std::vector<double*> sample_list = rp.SampleBlocks();
  const std::set<double*> samples(sample_list.begin(), sample_list.end());
  std::vector<std::pair<int, int>> sample_columns;  // start, size
  int column = 0;
  for (double* b : blocks) {
    if (!problem->IsParameterBlockConstant(b)) {
      evaluate.parameter_blocks.push_back(b);
      const int size = problem->ParameterBlockTangentSize(b);
      if (samples.count(b)) sample_columns.push_back({column, size});
      column += size;
    }
  }
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  if (!problem->Evaluate(evaluate, nullptr, &residuals, nullptr, &crs)) {
    return false;
  }
  if (residuals.size() != row_group.size()) return false;
  // N_g = J_g^T J_g from the sparse rows (a corner row touches a few
  // blocks), N = sum N_g, and tr(N^-1 N_g) = sum_ij (N^-1)_ij (N_g)_ij.
  const int n = crs.num_cols;
  Eigen::MatrixXd n_group[kRigGroups];
  for (Eigen::MatrixXd& m : n_group) m = Eigen::MatrixXd::Zero(n, n);
  for (int r = 0; r < crs.num_rows; ++r) {
    const int g = row_group[r];
    groups->ss[g] += residuals[r] * residuals[r];
    groups->rows[g] += 1;
    for (int a = crs.rows[r]; a < crs.rows[r + 1]; ++a) {
      for (int b = crs.rows[r]; b < crs.rows[r + 1]; ++b) {
        n_group[g](crs.cols[a], crs.cols[b]) +=
            crs.values[a] * crs.values[b];
      }
    }
  }
  Eigen::MatrixXd normal = n_group[0];
  for (int g = 1; g < kRigGroups; ++g) normal += n_group[g];
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::MatrixXd inverse =
      ldlt.solve(Eigen::MatrixXd::Identity(n, n));
  for (int g = 0; g < kRigGroups; ++g) {
    groups->redundancy[g] =
        groups->rows[g] - inverse.cwiseProduct(n_group[g]).sum();
  }
  for (const auto& [start, size] : sample_columns) {
    const Eigen::LLT<Eigen::MatrixXd> llt(
        normal.block(start, start, size, size));
    if (llt.info() != Eigen::Success) return false;
    for (int i = 0; i < size; ++i) {
      groups->log_det_nuisance += 2.0 * std::log(llt.matrixL()(i, i));
    }
  }
  return true;
}

bool RigRobotNoiseScore(const RigProblem& solved, RobotNoise model,
                        double pixel_sigma, double* statistic) {
  *statistic = 0.0;
  if (!(pixel_sigma > 0.0) || solved.corrections() ||
      solved.has_pose_only() ||
      (model == RobotNoise::kJoints && !solved.joints_available()) ||
      (model != RobotNoise::kJoints && model != RobotNoise::kPose)) {
    return false;
  }
  // The corrections free at zero with unit priors (the statistic does not
  // depend on the priors' scale).
  RigProblem rp = solved;
  rp.SetCorrections(model, 1.0, 1.0);
  rp.SetWhitening(pixel_sigma, 1.0, 1.0, 1.0);
  ceres::Problem problem;
  rp.Build(/*robust=*/false, &problem);
  ScoreRows rows;
  for (const auto& [id, tag] : rp.tags()) {
    rows.residual_blocks.push_back(id);
    if (tag == 0) {
      rows.row_group.insert(rows.row_group.end(), 2, kPixelGroup);
      rows.row_prior.insert(rows.row_prior.end(), 2, false);
    } else if (tag == 1) {
      rows.row_group.insert(rows.row_group.end(), 3, kRobotRotationGroup);
      rows.row_group.insert(rows.row_group.end(), 3, kRobotTranslationGroup);
      rows.row_prior.insert(rows.row_prior.end(), 6, true);
    } else {
      const int n =
          problem.GetCostFunctionForResidualBlock(id)->num_residuals();
      rows.row_group.insert(rows.row_group.end(), n, kRobotJointGroup);
      rows.row_prior.insert(rows.row_prior.end(), n, true);
    }
  }
  return CorrectionScore(&problem, rp.SampleBlocks(), rows, statistic);
}

bool RigPixelOnlyLikelihood(const RigProblem& rp, double* value) {
  RigProblem null_model = rp;
  null_model.SetCorrections(RobotNoise::kNone, 0.0, 0.0);
  null_model.SetWhitening(rp.sigma_px(), 0.0, 0.0, 0.0);
  ceres::Problem problem;
  null_model.Build(/*robust=*/false, &problem);
  RigRefineSummary scratch;
  if (!null_model.Solve(&problem, &scratch)) return false;
  const std::vector<double> norms = null_model.KeptCornerNorms();
  double ss = 0.0;
  for (double r : norms) ss += r * r;
  const double n = 2.0 * static_cast<double>(norms.size());
  if (!(n > 0.0) || !(ss > 0.0)) return false;
  *value = n * std::log(ss / n) + n;
  return true;
}

}  // namespace internal
}  // namespace handeye
