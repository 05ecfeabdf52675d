#include "refine/internal/rig_noise.h"

#include <vector>

#include <Eigen/Dense>

namespace handeye {
namespace internal {

bool RigGroupStatistics(const RigProblem& rp, ceres::Problem* problem,
                        RigGroups* groups) {
  *groups = RigGroups();
  ceres::Problem::EvaluateOptions evaluate;
  std::vector<int> row_group;
  for (const auto& [id, tag] : rp.tags()) {
    evaluate.residual_blocks.push_back(id);
    if (tag == 0) {
      row_group.insert(row_group.end(), {0, 0});
    } else {
      row_group.insert(row_group.end(), {1, 1, 1, 2, 2, 2});
    }
  }
  std::vector<double*> blocks;
  problem->GetParameterBlocks(&blocks);
  for (double* b : blocks) {
    if (!problem->IsParameterBlockConstant(b)) {
      evaluate.parameter_blocks.push_back(b);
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
  Eigen::MatrixXd n_group[3];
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
  const Eigen::MatrixXd normal = n_group[0] + n_group[1] + n_group[2];
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::MatrixXd inverse =
      ldlt.solve(Eigen::MatrixXd::Identity(n, n));
  for (int g = 0; g < 3; ++g) {
    groups->redundancy[g] =
        groups->rows[g] - inverse.cwiseProduct(n_group[g]).sum();
  }
  return true;
}

}  // namespace internal
}  // namespace handeye
