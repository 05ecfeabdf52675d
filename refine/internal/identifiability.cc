#include "refine/internal/identifiability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <Eigen/Dense>
#include <ceres/crs_matrix.h>
#include <glog/logging.h>

namespace handeye {

namespace {

struct Column {
  int block;
  int coordinate;
};

Eigen::MatrixXd DenseFromCrs(const ceres::CRSMatrix& crs) {
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      dense(r, crs.cols[k]) = crs.values[k];
    }
  }
  return dense;
}

// The Jacobian of `problem` (without its robust loss) over the free
// coordinates of `blocks` and the coordinate behind each column. False
// (with `error`) when the evaluation fails.
bool EvaluateJacobian(ceres::Problem* problem,
                      const std::vector<LabeledBlock>& blocks,
                      Eigen::MatrixXd* jacobian, std::vector<Column>* out,
                      std::string* error) {
  std::vector<Column>& columns = *out;
  columns.clear();
  ceres::Problem::EvaluateOptions evaluate_options;
  evaluate_options.apply_loss_function = false;
  for (int b = 0; b < static_cast<int>(blocks.size()); ++b) {
    const LabeledBlock& block = blocks[b];
    if (block.NumFree() == 0 ||
        !problem->HasParameterBlock(block.values_ptr) ||
        problem->IsParameterBlockConstant(block.values_ptr)) {
      continue;
    }
    const int tangent = problem->ParameterBlockTangentSize(block.values_ptr);
    CHECK_EQ(tangent, block.NumFree()) << block.block_name;
    evaluate_options.parameter_blocks.push_back(block.values_ptr);
    for (int c = 0; c < static_cast<int>(block.free.size()); ++c) {
      if (block.free[c]) columns.push_back({b, c});
    }
  }
  if (columns.empty()) {
    *jacobian = Eigen::MatrixXd();
    return true;
  }
  ceres::CRSMatrix crs;
  double cost = 0.0;
  if (!problem->Evaluate(evaluate_options, &cost, nullptr, nullptr, &crs)) {
    if (error != nullptr) *error = "the Jacobian could not be evaluated";
    return false;
  }
  *jacobian = DenseFromCrs(crs);
  CHECK_EQ(jacobian->cols(), static_cast<int>(columns.size()));
  return true;
}

}  // namespace

bool FindUndeterminedDirections(ceres::Problem* problem,
                                const std::vector<LabeledBlock>& blocks,
                                const IdentifiabilityOptions& options,
                                std::vector<UndeterminedDirection>* out,
                                std::string* error) {
  CHECK(problem != nullptr);
  CHECK(out != nullptr);
  out->clear();
  Eigen::MatrixXd jacobian;
  std::vector<Column> columns;
  if (!EvaluateJacobian(problem, blocks, &jacobian, &columns, error)) {
    return false;
  }
  if (columns.empty()) return true;
  Eigen::VectorXd norms(jacobian.cols());
  for (int j = 0; j < jacobian.cols(); ++j) {
    norms[j] = jacobian.col(j).norm();
    if (norms[j] > 0.0) jacobian.col(j) /= norms[j];
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian, Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  for (int k = 0; k < s.size(); ++k) {
    if (!(s[k] <= options.tolerance)) continue;
    // Back to SI: a unit step along normalised column j is 1 / norm_j.
    Eigen::VectorXd w = svd.matrixV().col(k);
    for (int j = 0; j < w.size(); ++j) {
      if (norms[j] > 0.0) w[j] /= norms[j];
    }
    w.normalize();
    const double largest = w.cwiseAbs().maxCoeff();
    UndeterminedDirection d;
    d.singular_value = s[k];
    for (int j = 0; j < w.size(); ++j) {
      if (std::abs(w[j]) < 0.1 * largest) continue;
      d.block.push_back(columns[j].block);
      d.coordinate.push_back(columns[j].coordinate);
      d.weights.push_back(w[j]);
    }
    out->push_back(d);
  }
  return true;
}

bool FindUnidentifiableParameters(ceres::Problem* problem,
                                  const std::vector<LabeledBlock>& blocks,
                                  const IdentifiabilityOptions& options,
                                  std::vector<UnidentifiableParameter>* out,
                                  std::string* error) {
  CHECK(problem != nullptr);
  CHECK(out != nullptr);
  out->clear();
  Eigen::MatrixXd jacobian;
  std::vector<Column> columns;
  if (!EvaluateJacobian(problem, blocks, &jacobian, &columns, error)) {
    return false;
  }
  if (columns.empty()) return true;

  // Column normalisation: the test is then about directions, not units. A
  // column of zeros is a parameter no residual depends on.
  const int m = static_cast<int>(jacobian.rows());
  std::vector<int> kept;
  Eigen::MatrixXd basis(m, 0);
  std::vector<int> dependent;
  std::vector<double> sines;
  for (int j = 0; j < jacobian.cols(); ++j) {
    const double norm = jacobian.col(j).norm();
    if (norm > 0.0) jacobian.col(j) /= norm;
    Eigen::VectorXd r = jacobian.col(j);
    double sine = 0.0;
    if (norm > 0.0) {
      // Two passes of classical Gram-Schmidt ("twice is enough").
      for (int pass = 0; pass < 2 && basis.cols() > 0; ++pass) {
        r -= basis * (basis.transpose() * r);
      }
      sine = r.norm();
    }
    if (sine > options.tolerance) {
      basis.conservativeResize(Eigen::NoChange, basis.cols() + 1);
      basis.col(basis.cols() - 1) = r / sine;
      kept.push_back(j);
    } else {
      dependent.push_back(j);
      sines.push_back(sine);
    }
  }
  if (dependent.empty()) return true;

  // What each dependent column trades against: its least-squares expansion
  // on the kept (normalised) columns; the large coefficients name them.
  Eigen::MatrixXd kept_columns(m, static_cast<int>(kept.size()));
  for (int k = 0; k < static_cast<int>(kept.size()); ++k) {
    kept_columns.col(k) = jacobian.col(kept[k]);
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(kept_columns);
  for (size_t d = 0; d < dependent.size(); ++d) {
    const Column& column = columns[dependent[d]];
    UnidentifiableParameter p;
    p.block = column.block;
    p.coordinate = column.coordinate;
    p.name = blocks[column.block].names[column.coordinate];
    const double sine = std::min(1.0, sines[d]);
    p.correlation = std::sqrt(std::max(0.0, 1.0 - sine * sine));
    if (jacobian.col(dependent[d]).norm() == 0.0) {
      p.correlation = 0.0;
      p.reason = "no residual depends on it";
      out->push_back(p);
      continue;
    }
    Eigen::VectorXd coefficients(0);
    if (!kept.empty()) coefficients = qr.solve(jacobian.col(dependent[d]));
    const double largest =
        coefficients.size() > 0 ? coefficients.cwiseAbs().maxCoeff() : 0.0;
    // Group the partners by block, preserving the order of first mention.
    std::vector<std::string> partner_blocks;
    std::map<std::string, std::vector<std::string>> partner_coordinates;
    for (int k = 0; k < coefficients.size(); ++k) {
      if (std::abs(coefficients[k]) < 0.1 * largest) continue;
      const Column& partner = columns[kept[k]];
      const LabeledBlock& block = blocks[partner.block];
      std::string short_name = block.names[partner.coordinate];
      if (short_name.rfind(block.block_name + ".", 0) == 0) {
        short_name = short_name.substr(block.block_name.size() + 1);
      }
      if (partner_coordinates.find(block.block_name) ==
          partner_coordinates.end()) {
        partner_blocks.push_back(block.block_name);
      }
      partner_coordinates[block.block_name].push_back(short_name);
    }
    std::string reason = "trades against ";
    for (size_t i = 0; i < partner_blocks.size(); ++i) {
      if (i > 0) reason += " and ";
      reason += partner_blocks[i] + " (";
      const auto& names = partner_coordinates[partner_blocks[i]];
      for (size_t k = 0; k < names.size(); ++k) {
        if (k > 0) reason += ", ";
        reason += names[k];
      }
      reason += ")";
    }
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), " (correlation %.3f)",
                  p.correlation);
    p.reason = reason + buffer;
    out->push_back(p);
  }
  return true;
}

}  // namespace handeye
