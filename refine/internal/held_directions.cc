#include "refine/internal/held_directions.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <ceres/crs_matrix.h>
#include <glog/logging.h>

#include "core/chi_square.h"
#include "refine/internal/identifiability.h"
#include "refine/internal/refinement_stages.h"

namespace handeye {
namespace internal {

namespace {

bool InDirections(const std::vector<UnobservableDirection>& directions,
                  const std::string& name) {
  for (const UnobservableDirection& d : directions) {
    for (const std::string& p : d.parameters) {
      if (p == name) return true;
    }
  }
  return false;
}

}  // namespace

bool HoldUndetermined(const RefineOptions& options, RefinementProblem* rp,
                      RefineSummary* summary) {
  std::string error;
  std::vector<UndeterminedDirection> directions;
  {
    rp->set_release_held(true);
    ceres::Problem plain;
    rp->Build(/*robust=*/false, &plain);
    std::vector<LabeledBlock> poses = rp->Labels();
    // The pose blocks (they come first): the robot side and the world
    // side, or a rig's cameras and the shared one.
    poses.resize(rp->rig() ? rp->num_cameras() + 1 : 2);
    IdentifiabilityOptions identifiability;
    identifiability.tolerance = options.identifiability_tolerance;
    const bool ok = FindUndeterminedDirections(&plain, poses, identifiability,
                                               &directions, &error);
    rp->set_release_held(false);
    if (!ok) return Fail(RefineStatus::kFailed, error, summary);
  }
  for (const UndeterminedDirection& d : directions) {
    std::vector<LabeledBlock> poses = rp->Labels();
    UnobservableDirection u;
    int pick = -1;
    double largest = 0.0;
    for (double w : d.weights) largest = std::max(largest, std::abs(w));
    for (size_t i = 0; i < d.block.size(); ++i) {
      const std::string& name = poses[d.block[i]].names[d.coordinate[i]];
      u.parameters.push_back(name);
      u.weights.push_back(d.weights[i]);
      if (pick < 0 && rp->HeldByUser(name)) {
        pick = static_cast<int>(i);
        u.source = kFixSourceUser;
      }
    }
    u.direction = DirectionText(u.parameters, u.weights);
    if (pick < 0 && options.hold_undetermined) {
      for (size_t i = 0; i < d.block.size(); ++i) {
        if (d.coordinate[i] >= 3 && std::abs(d.weights[i]) >= 0.5 * largest) {
          pick = static_cast<int>(i);
          u.source = kFixSourceClosedForm;
          break;
        }
      }
    }
    if (pick < 0) {
      return Fail(RefineStatus::kDegenerate,
                  "the data do not determine " + u.direction +
                      " (degenerate motion?)",
                  summary);
    }
    const LabeledBlock& block = poses[d.block[pick]];
    rp->FixCoordinate(block, d.coordinate[pick]);
    const int c = d.coordinate[pick];
    u.fixed = u.parameters[pick];
    u.value = block.values[c];
    u.human_value = block.values[c] * block.to_human[c];
    u.unit = block.units[c];
    if (u.source == kFixSourceClosedForm) {
      summary->held.push_back(
          {u.fixed, u.value, u.human_value, u.unit, u.source});
    }
    summary->unobservable.push_back(u);
  }
  return true;
}

void CheckHeldValues(double variance_scale, RefinementProblem* rp,
                     RefineSummary* summary) {
  HeldValueCheck check;
  for (const std::string& name : rp->UserHeldNames()) {
    if (!InDirections(summary->unobservable, name)) check.names.push_back(name);
  }
  if (check.names.empty() || !(variance_scale > 0.0)) return;
  ceres::Problem problem;
  rp->BuildWithUserHeldFree(check.names, &problem);
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.apply_loss_function = false;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  double cost = 0.0;
  if (!problem.Evaluate(evaluate, &cost, &residuals, nullptr, &crs)) return;
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      j(r, crs.cols[k]) = crs.values[k];
    }
  }
  const Eigen::Map<const Eigen::VectorXd> r(residuals.data(),
                                            static_cast<int>(residuals.size()));
  // g^T (J^T J)^+ g = |U^T r|^2 over the columns' range (thin SVD of J).
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeThinU);
  const Eigen::VectorXd s = svd.singularValues();
  const Eigen::VectorXd projected = svd.matrixU().transpose() * r;
  double score = 0.0;
  for (int k = 0; k < s.size(); ++k) {
    if (s[k] > 1e-10 * s[0]) score += projected[k] * projected[k];
  }
  check.chi2 = score / variance_scale;
  check.dof = static_cast<int>(check.names.size());
  check.threshold = ChiSquareUpperQuantile(1e-3, check.dof);
  check.consistent = check.chi2 <= check.threshold;
  summary->held_check = check;
}

}  // namespace internal
}  // namespace handeye
