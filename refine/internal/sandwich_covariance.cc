// The sandwich covariance of the pixel-only estimate under a robot noise
// model (refine/internal/sandwich_covariance.h).
#include "refine/internal/sandwich_covariance.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <ceres/crs_matrix.h>
#include <glog/logging.h>

#include "refine/internal/covariance_report.h"

namespace handeye {
namespace internal {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

bool Failed(const std::string& status, const std::string& message,
            CovarianceReport* report) {
  report->status = status;
  report->message = message;
  return false;
}

// The parameter blocks of the sandwich: theta (the labelled free blocks
// first, in ComputeCovariance's order, then every other free block that is
// no robot correction) and each kept view's correction, by view index.
struct SandwichBlocks {
  std::vector<double*> theta;
  int labelled = 0;  // tangent dimension of the labelled blocks
  int theta_size = 0;
  std::map<int, double*> correction;
  std::map<const double*, int> column;  // first column of each block
};

SandwichBlocks CollectBlocks(RefinementProblem* rp, ceres::Problem* problem) {
  SandwichBlocks b;
  std::vector<const double*> corrections;
  for (const View& view : rp->views()) {
    if (!view.kept || view.pose_only || b.correction.count(view.robot) > 0) {
      continue;
    }
    const double* block = rp->NuisanceBlock(view);
    if (block == nullptr || !problem->HasParameterBlock(block) ||
        problem->IsParameterBlockConstant(block)) {
      continue;
    }
    b.correction[view.robot] = const_cast<double*>(block);
    corrections.push_back(block);
  }
  auto is_correction = [&](const double* block) {
    return std::find(corrections.begin(), corrections.end(), block) !=
           corrections.end();
  };
  int columns = 0;
  auto add = [&](double* block) {
    b.theta.push_back(block);
    b.column[block] = columns;
    columns += problem->ParameterBlockTangentSize(block);
  };
  for (const LabeledBlock& block : rp->Labels()) {
    if (block.NumFree() == 0 || !problem->HasParameterBlock(block.values_ptr) ||
        problem->IsParameterBlockConstant(block.values_ptr)) {
      continue;
    }
    add(block.values_ptr);
  }
  b.labelled = columns;
  std::vector<double*> all;
  problem->GetParameterBlocks(&all);
  for (double* block : all) {
    if (problem->IsParameterBlockConstant(block) || is_correction(block) ||
        b.column.count(block) > 0) {
      continue;
    }
    add(block);
  }
  b.theta_size = columns;
  for (const auto& [view, block] : b.correction) {
    b.column[block] = columns;
    columns += problem->ParameterBlockTangentSize(block);
  }
  return b;
}

// The dense Jacobian of `problem`'s residual blocks `ids` (in that order)
// in `blocks` (theta, then the corrections). False when it cannot be
// evaluated.
bool DenseJacobian(ceres::Problem* problem, const SandwichBlocks& blocks,
                   const std::vector<ceres::ResidualBlockId>& ids,
                   Eigen::MatrixXd* j, Eigen::VectorXd* residuals) {
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = blocks.theta;
  for (const auto& [view, block] : blocks.correction) {
    evaluate.parameter_blocks.push_back(block);
  }
  evaluate.residual_blocks = ids;
  ceres::CRSMatrix crs;
  double cost = 0.0;
  std::vector<double> r;
  if (!problem->Evaluate(evaluate, &cost, &r, nullptr, &crs)) {
    return false;
  }
  *residuals = Eigen::Map<const Eigen::VectorXd>(r.data(), r.size());
  *j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      (*j)(r, crs.cols[k]) = crs.values[k];
    }
  }
  return true;
}

// The whitened terms of the robot model's problem at the pixel-only
// solution: per corrected view its corner rows' J_v (in theta), r_v, D_v
// and its correction's prior covariance Sigma_v; the other rows' share of
// J^T J and J^T r.
struct ViewTerms {
  Eigen::MatrixXd j, d, sigma;
  Eigen::VectorXd r;
};
struct Terms {
  int p = 0;
  int labelled = 0;
  std::map<int, ViewTerms> views;
  Eigen::MatrixXd a_other;
  Eigen::VectorXd g_other;
};

// Appends rows [row, row + rows) of (j, r) to (*m, *v).
void AppendRows(const Eigen::MatrixXd& j, const Eigen::VectorXd& r, int row,
                int rows, int col, int cols, Eigen::MatrixXd* m,
                Eigen::VectorXd* v) {
  if (m->size() == 0) *m = Eigen::MatrixXd::Zero(0, cols);
  m->conservativeResize(m->rows() + rows, cols);
  m->bottomRows(rows) = j.block(row, col, rows, cols);
  if (v == nullptr) return;
  v->conservativeResize(v->size() + rows);
  v->tail(rows) = r.segment(row, rows);
}

// Sets up `rp` (constructed on dataset and options) as the robot model at
// the pixel-only solution, the corrections at zero, every group whitened
// by `sigmas`, builds *problem and fills *terms. False with *message.
bool CollectTerms(const RefinementProblem& solved,
                  const RobotModelSigmas& sigmas, RefinementProblem* rp,
                  ceres::Problem* problem, Terms* terms,
                  std::string* message) {
  RefineResult at;
  solved.FillResult(&at);
  const bool joints = sigmas.model == RobotNoise::kJoints;
  rp->set_sigma(kRobotJointGroup, joints ? sigmas.joint : 0.0);
  rp->set_sigma(kRobotRotationGroup, joints ? 0.0 : sigmas.rotation);
  rp->set_sigma(kRobotTranslationGroup, joints ? 0.0 : sigmas.translation);
  RefineSummary scratch;
  std::string error;
  if (!rp->Initialize(RefinementProblem::InputOf(at), &scratch,
                      &error) ||
      !rp->AdoptState(solved)) {
    *message = "the robot model could not be set up at the pixel-only "
               "solution" + (error.empty() ? "" : ": " + error);
    return false;
  }
  rp->set_corner_sigma(sigmas.pixel);
  rp->Build(/*robust=*/false, problem);
  const SandwichBlocks blocks = CollectBlocks(rp, problem);
  std::vector<ceres::ResidualBlockId> ids;
  for (const BlockTag& tag : rp->block_tags()) ids.push_back(tag.id);
  Eigen::MatrixXd j;
  Eigen::VectorXd r;
  if (!DenseJacobian(problem, blocks, ids, &j, &r)) {
    *message = "the Jacobian could not be evaluated";
    return false;
  }
  const int p = blocks.theta_size;
  terms->p = p;
  terms->labelled = blocks.labelled;
  terms->a_other = Eigen::MatrixXd::Zero(p, p);
  terms->g_other = Eigen::VectorXd::Zero(p);
  std::map<int, Eigen::MatrixXd> prior_of;  // P_v
  int row = 0;
  for (const BlockTag& tag : rp->block_tags()) {
    const int rows =
        problem->GetCostFunctionForResidualBlock(tag.id)->num_residuals();
    const auto correction = blocks.correction.find(tag.robot);
    const bool corrected = correction != blocks.correction.end();
    const int d =
        corrected ? problem->ParameterBlockTangentSize(correction->second)
                  : 0;
    const int c = corrected ? blocks.column.at(correction->second) : 0;
    if (tag.kind == kJointPriorBlock || tag.kind == kPosePriorBlock) {
      if (corrected) {
        AppendRows(j, r, row, rows, c, d, &prior_of[tag.robot], nullptr);
      }
    } else if (tag.kind == kCornerBlock && corrected) {
      ViewTerms& v = terms->views[tag.robot];
      AppendRows(j, r, row, rows, 0, p, &v.j, &v.r);
      AppendRows(j, r, row, rows, c, d, &v.d, nullptr);
    } else {
      const Eigen::MatrixXd jt = j.block(row, 0, rows, p);
      terms->a_other.noalias() += jt.transpose() * jt;
      terms->g_other.noalias() += jt.transpose() * r.segment(row, rows);
    }
    row += rows;
  }
  for (auto it = terms->views.begin(); it != terms->views.end();) {
    const auto prior = prior_of.find(it->first);
    if (prior == prior_of.end()) {
      // No prior: the view's corrections are not robot noise here.
      terms->a_other.noalias() += it->second.j.transpose() * it->second.j;
      terms->g_other.noalias() += it->second.j.transpose() * it->second.r;
      it = terms->views.erase(it);
      continue;
    }
    it->second.sigma =
        (prior->second.transpose() * prior->second).inverse();
    ++it;
  }
  return true;
}

// The inverse of a symmetric positive definite matrix; false when its
// reciprocal condition number is below ComputeCovariance's limit.
bool InverseSpd(const Eigen::MatrixXd& a, Eigen::MatrixXd* inverse) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(a);
  const Eigen::VectorXd& values = eigen.eigenvalues();
  const int p = static_cast<int>(values.size());
  if (p == 0 || !(values[0] > 0.0) ||
      values[0] / values[p - 1] <
          CovarianceOptions().min_reciprocal_condition_number) {
    return false;
  }
  *inverse = eigen.eigenvectors() * values.cwiseInverse().asDiagonal() *
             eigen.eigenvectors().transpose();
  return true;
}

}  // namespace

RobotModelSigmas SigmasOfFit(const RefineSummary& robot_fit) {
  RobotModelSigmas s;
  for (const NoiseComponent& c : robot_fit.noise) {
    // The joint sigma is radians (or metres) shown as degrees.
    const double si = c.unit == "deg"  ? c.sigma * kDegToRad
                      : c.unit == "mm" ? c.sigma * 1e-3
                                       : c.sigma;
    if (c.name == "pixel") s.pixel = si;
    if (c.name == "robot_joint") s.joint = si;
    if (c.name == "robot_rotation") s.rotation = si;
    if (c.name == "robot_translation") s.translation = si;
  }
  s.model = s.joint > 0.0                            ? RobotNoise::kJoints
            : s.rotation > 0.0 && s.translation > 0.0 ? RobotNoise::kPose
                                                      : RobotNoise::kNone;
  return s;
}

bool SandwichCovariance(const Dataset& dataset, const RefineOptions& options,
                        const RefinementProblem& solved,
                        const RobotModelSigmas& sigmas,
                        CovarianceReport* report) {
  *report = CovarianceReport();
  if (!sigmas.usable()) {
    return Failed("failed", "the robot model has no usable sigmas", report);
  }
  RefinementProblem rp(dataset, options);
  ceres::Problem problem;
  Terms terms;
  std::string message;
  if (!CollectTerms(solved, sigmas, &rp, &problem, &terms, &message)) {
    return Failed("failed", message, report);
  }
  // A = sum J_v^T J_v + others; B adds (J_v^T D_v) Sigma_v (D_v^T J_v).
  Eigen::MatrixXd a = terms.a_other;
  for (const auto& [view, v] : terms.views) a.noalias() += v.j.transpose() * v.j;
  Eigen::MatrixXd b = a;
  for (const auto& [view, v] : terms.views) {
    const Eigen::MatrixXd coupling = v.j.transpose() * v.d;
    b.noalias() += coupling * v.sigma * coupling.transpose();
  }
  Eigen::MatrixXd a_inverse;
  if (!InverseSpd(a, &a_inverse)) {
    return Failed("rank_deficient",
                  "the covariance is rank deficient: the data do not "
                  "determine every free parameter",
                  report);
  }
  const Eigen::MatrixXd covariance = a_inverse * b * a_inverse;
  const int n = terms.labelled;
  ReportCovariance(&problem, rp.Labels(), CovarianceOptions(),
                   covariance.topLeftCorner(n, n), report);
  rp.PropagateTargetOrigin(report);
  return true;
}

bool CompareHeldOut(const Dataset& dataset, const RefineOptions& options,
                    const RefinementProblem& solved,
                    const RobotModelSigmas& sigmas, HeldOutComparison* out) {
  *out = HeldOutComparison();
  if (!sigmas.usable()) return false;
  RefinementProblem rp(dataset, options);
  ceres::Problem problem;
  Terms terms;
  std::string message;
  if (!CollectTerms(solved, sigmas, &rp, &problem, &terms, &message) ||
      terms.views.size() < 3) {
    return false;
  }
  // Per view the pixel-only share (A_v, g_v) and the marginal share with
  // the correction integrated out (M_v, h_v): W_v = (I + D Sigma D^T)^-1
  // = I - D (Sigma^-1 + D^T D)^-1 D^T.
  struct Share {
    Eigen::MatrixXd a, m;
    Eigen::VectorXd g, h;
  };
  std::map<int, Share> shares;
  Eigen::MatrixXd a = terms.a_other, m = terms.a_other;
  Eigen::VectorXd g = terms.g_other, h = terms.g_other;
  for (const auto& [view, v] : terms.views) {
    Share& s = shares[view];
    s.a = v.j.transpose() * v.j;
    s.g = v.j.transpose() * v.r;
    const Eigen::MatrixXd inner =
        (v.sigma.inverse() + v.d.transpose() * v.d).inverse();
    const Eigen::MatrixXd jd = v.j.transpose() * v.d;
    s.m = s.a - jd * inner * jd.transpose();
    s.h = s.g - jd * inner * (v.d.transpose() * v.r);
    a += s.a;
    m += s.m;
    g += s.g;
    h += s.h;
  }
  double pixel_ss = 0.0, robot_ss = 0.0;
  int rows = 0;
  std::vector<double> differences;  // per view: robot minus pixel-only
  for (const auto& [view, v] : terms.views) {
    const Share& s = shares.at(view);
    // One Gauss-Newton step of each estimator on the other views from the
    // pixel-only solution; the held-out view predicted there.
    const Eigen::VectorXd pixel_step =
        -(a - s.a).ldlt().solve(g - s.g);
    const Eigen::VectorXd robot_step =
        -(m - s.m).ldlt().solve(h - s.h);
    const double pixel_v = (v.r + v.j * pixel_step).squaredNorm();
    const double robot_v = (v.r + v.j * robot_step).squaredNorm();
    pixel_ss += pixel_v;
    robot_ss += robot_v;
    differences.push_back(robot_v - pixel_v);
    rows += static_cast<int>(v.r.size());
  }
  const double n = static_cast<double>(differences.size());
  double mean = 0.0, spread = 0.0;
  for (double d : differences) mean += d / n;
  for (double d : differences) spread += (d - mean) * (d - mean);
  const double standard_error = std::sqrt(spread / (n - 1.0) / n);
  out->pixel_better_z =
      standard_error > 0.0 ? mean / standard_error
                           : (mean > 0.0 ? kPixelAnswerMinZ + 1.0 : 0.0);
  // Whitened by sigmas.pixel; two rows per corner.
  const double corners = 0.5 * rows;
  out->pixel_weights_px = sigmas.pixel * std::sqrt(pixel_ss / corners);
  out->robot_weights_px = sigmas.pixel * std::sqrt(robot_ss / corners);
  out->views = static_cast<int>(terms.views.size());
  return std::isfinite(out->pixel_weights_px) &&
         std::isfinite(out->robot_weights_px);
}

}  // namespace internal
}  // namespace handeye
