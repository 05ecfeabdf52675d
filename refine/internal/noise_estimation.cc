#include "refine/internal/noise_estimation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include <Eigen/Dense>
#include <ceres/ceres.h>

#include "core/statistics.h"

namespace handeye {
namespace internal {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// Smallest sigma of each group (SI; px for the corners): keeps a component
// that the data drive to zero well posed.
double Floor(const RefineOptions& options, int group) {
  return group == kPixelGroup ? options.min_pixel_sigma : 1e-7;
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

bool ComputeGroupStatistics(RefinementProblem* rp, ceres::Problem* problem,
                            GroupStatistics* statistics) {
  *statistics = GroupStatistics();
  const std::vector<double*> nuisance_list = rp->NuisanceBlocks();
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
  for (double* b : nuisance_free) evaluate.parameter_blocks.push_back(b);
  std::vector<int> row_group;
  for (const BlockTag& tag : rp->block_tags()) {
    evaluate.residual_blocks.push_back(tag.id);
    switch (tag.kind) {
      case kCornerBlock:
        row_group.insert(row_group.end(), 2, kPixelGroup);
        break;
      case kJointPriorBlock:
        row_group.insert(
            row_group.end(),
            problem->GetCostFunctionForResidualBlock(tag.id)->num_residuals(),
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
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      jacobian(r, crs.cols[k]) = crs.values[k];
    }
  }
  // h_i = j_i N^+ j_i^T from the eigen-decomposition of N (a pseudo-inverse:
  // directions the data leave free count for nothing).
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
  for (size_t i = 0; i < row_group.size(); ++i) {
    const int k = row_group[i];
    const double leverage = whitened.col(static_cast<int>(i)).squaredNorm();
    statistics->ss[k] += residuals[i] * residuals[i];
    statistics->redundancy[k] += 1.0 - leverage;
    ++statistics->rows[k];
  }
  int column = shared;
  for (double* b : nuisance_free) {
    const int t = problem->ParameterBlockTangentSize(b);
    Eigen::LLT<Eigen::MatrixXd> llt(normal.block(column, column, t, t));
    if (llt.info() == Eigen::Success) {
      for (int i = 0; i < t; ++i) {
        statistics->log_det_nuisance +=
            2.0 * std::log(llt.matrixL()(i, i));
      }
    }
    column += t;
  }
  return true;
}

bool EstimateVarianceComponents(const RefineOptions& options,
                                const NoiseConfig& config,
                                const SolveFunction& solve,
                                RefinementProblem* rp,
                                std::unique_ptr<ceres::Problem>* problem,
                                GroupStatistics* statistics,
                                int* iterations) {
  *iterations = 0;
  for (int pass = 0;; ++pass) {
    if (!ComputeGroupStatistics(rp, problem->get(), statistics)) return false;
    if (pass >= options.max_variance_iterations) break;
    double largest_change = 0.0;
    double updated[kNumGroups];
    for (int k = 0; k < kNumGroups; ++k) {
      updated[k] = rp->sigma(static_cast<Group>(k));
      if (!config.estimate[k] || statistics->rows[k] == 0 ||
          !(statistics->redundancy[k] > 1e-9)) {
        continue;
      }
      const double factor =
          std::sqrt(statistics->ss[k] / statistics->redundancy[k]);
      updated[k] = std::max(updated[k] * factor, Floor(options, k));
      largest_change = std::max(
          largest_change,
          std::abs(updated[k] / rp->sigma(static_cast<Group>(k)) - 1.0));
    }
    if (largest_change < 0.01) break;
    for (int k = 0; k < kNumGroups; ++k) {
      rp->set_sigma(static_cast<Group>(k), updated[k]);
    }
    *problem = std::make_unique<ceres::Problem>();
    rp->Build(/*robust=*/false, problem->get());
    if (!solve(problem->get())) return false;
    ++*iterations;
  }
  return true;
}

std::vector<NoiseComponent> Components(const RefinementProblem& rp,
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
    c.sigma = rp.sigma(static_cast<Group>(k)) * kScale[k];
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

void RejectPoseOutliers(const RefineOptions& options, RefinementProblem* rp,
                        RefineSummary* summary) {
  const double k = options.outlier_k;
  std::vector<int> index;
  std::vector<double> rotations, translations;
  for (size_t v = 0; v < rp->views().size(); ++v) {
    const View& view = rp->views()[v];
    if (!view.kept || !view.pose_only) continue;
    double rotation = 0.0, translation = 0.0;
    rp->PoseResidual(view, &rotation, &translation);
    index.push_back(static_cast<int>(v));
    rotations.push_back(rotation * kRadToDeg);
    translations.push_back(translation * 1e3);
  }
  if (index.size() < 3) return;
  // The median norm of a 3-D Gaussian residual with sigma s per axis is
  // 1.538 s; as for the corners, the limit is k sqrt(3) s.
  auto threshold = [&](const std::vector<double>& x, double floor,
                       double* sigma) {
    *sigma = Median(x) / 1.538;
    return std::max(k * std::sqrt(3.0) * *sigma, floor);
  };
  double rs = 0, ts = 0;
  const double rotation_limit =
      threshold(rotations, options.min_rejection_deg, &rs);
  const double translation_limit =
      threshold(translations, options.min_rejection_mm, &ts);
  for (size_t i = 0; i < index.size(); ++i) {
    char buffer[192];
    if (rotations[i] > rotation_limit) {
      std::snprintf(buffer, sizeof(buffer),
                    "outlier pose pair: rotation residual %.3g deg > %.3g "
                    "deg (k %.3g x sigma %.3g x sqrt 3)",
                    rotations[i], rotation_limit, k, rs);
    } else if (translations[i] > translation_limit) {
      std::snprintf(buffer, sizeof(buffer),
                    "outlier pose pair: translation residual %.3g mm > %.3g "
                    "mm (k %.3g x sigma %.3g x sqrt 3)",
                    translations[i], translation_limit, k, ts);
    } else {
      continue;
    }
    View& view = rp->mutable_views()[index[i]];
    view.kept = false;
    view.reason = buffer;
    summary->rejected_views.push_back({view.id, buffer});
  }
}

}  // namespace internal
}  // namespace handeye
