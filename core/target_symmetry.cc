#include "core/target_symmetry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/rotation.h"
#include "core/statistics.h"

namespace handeye {

std::vector<TargetSymmetry> TargetSymmetries(const TargetSpec& target) {
  std::vector<TargetSymmetry> out;
  const int n = NumCorners(target);
  TargetSymmetry identity;
  identity.id_map.resize(n);
  for (int k = 0; k < n; ++k) identity.id_map[k] = k;
  out.push_back(identity);
  if ((target.type != TargetType::kChessboard &&
       target.type != TargetType::kCircles) ||
      HasLargeDotOrigin(target)) {  // the large dot fixes the labelling
    return out;
  }
  const int cols = target.cols, rows = target.rows;
  const double s = target.square;
  const std::vector<int> turns =
      cols == rows ? std::vector<int>{2, 1, 3} : std::vector<int>{2};
  for (int q : turns) {
    TargetSymmetry sym;
    sym.quarter_turns = q;
    sym.id_map.resize(n);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        int nc = c, nr = r;
        if (q == 2) {
          nc = cols - 1 - c;
          nr = rows - 1 - r;
        } else if (q == 1) {  // (x, y) -> (S - y, x)
          nc = cols - 1 - r;
          nr = c;
        } else {  // (x, y) -> (y, S - x)
          nc = r;
          nr = rows - 1 - c;
        }
        sym.id_map[r * cols + c] = nr * cols + nc;
      }
    }
    const Eigen::Matrix3d rz =
        Eigen::AngleAxisd(q * M_PI / 2.0, Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    if (q == 2) t = Eigen::Vector3d((cols - 1) * s, (rows - 1) * s, 0.0);
    if (q == 1) t = Eigen::Vector3d((cols - 1) * s, 0.0, 0.0);
    if (q == 3) t = Eigen::Vector3d(0.0, (rows - 1) * s, 0.0);
    sym.new_from_old = Rigid3d::FromRotationTranslation(rz, t);
    out.push_back(sym);
  }
  return out;
}

std::vector<int> ChooseTargetSymmetries(
    const std::vector<Rigid3d>& a, const std::vector<Rigid3d>& b,
    const std::vector<TargetSymmetry>& symmetries) {
  const size_t n = a.size();
  std::vector<int> choice(n, 0);
  if (symmetries.size() < 2 || n < 2) return choice;
  // B_j in the relabelled frame: new_from_old * target_from_camera.
  std::vector<Rigid3d> fixed_b = {b[0]};
  std::vector<size_t> fixed = {0};
  for (size_t j = 1; j < n; ++j) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t g = 0; g < symmetries.size(); ++g) {
      const Rigid3d bj = symmetries[g].new_from_old * b[j];
      double cost = 0.0;
      for (size_t k = 0; k < fixed.size(); ++k) {
        const size_t i = fixed[k];
        const double angle_a = RotationAngle(
            Eigen::Matrix3d((a[i].Inverse() * a[j]).RotationMatrix()));
        const double angle_b = RotationAngle(
            Eigen::Matrix3d((fixed_b[k].Inverse() * bj).RotationMatrix()));
        cost += std::abs(angle_a - angle_b);
      }
      if (cost < best) {
        best = cost;
        choice[j] = static_cast<int>(g);
      }
    }
    fixed.push_back(j);
    fixed_b.push_back(symmetries[choice[j]].new_from_old * b[j]);
  }
  return choice;
}

std::vector<double> MotionAngleResiduals(const std::vector<Rigid3d>& a,
                                         const std::vector<Rigid3d>& b) {
  const size_t n = a.size();
  std::vector<double> out(n, 0.0);
  if (n < 2) return out;
  std::vector<double> diffs;
  for (size_t j = 0; j < n; ++j) {
    diffs.clear();
    for (size_t i = 0; i < n; ++i) {
      if (i == j) continue;
      const double angle_a = RotationAngle(
          Eigen::Matrix3d((a[i].Inverse() * a[j]).RotationMatrix()));
      const double angle_b = RotationAngle(
          Eigen::Matrix3d((b[i].Inverse() * b[j]).RotationMatrix()));
      diffs.push_back(std::abs(angle_a - angle_b));
    }
    out[j] = Median(diffs);
  }
  return out;
}

namespace {

// The index of the symmetry equal to symmetries[g]^-1 * symmetries[h] (the
// layout symmetries form a group), or 0 when none matches.
int Compose(const std::vector<TargetSymmetry>& symmetries, int g, int h) {
  const Rigid3d wanted =
      symmetries[g].new_from_old.Inverse() * symmetries[h].new_from_old;
  for (size_t k = 0; k < symmetries.size(); ++k) {
    const Rigid3d d = symmetries[k].new_from_old.Inverse() * wanted;
    if (RotationAngle(Eigen::Matrix3d(d.RotationMatrix())) < 1e-6 &&
        d.translation.norm() < 1e-9) {
      return static_cast<int>(k);
    }
  }
  return 0;
}

}  // namespace

TargetLabelDecision DecideTargetLabels(
    const std::vector<Rigid3d>& a, const std::vector<Rigid3d>& b,
    const std::vector<TargetSymmetry>& symmetries) {
  const size_t n = a.size();
  TargetLabelDecision out;
  out.choice.assign(n, 0);
  out.residual_before = MotionAngleResiduals(a, b);
  out.residual_after = out.residual_before;
  if (symmetries.size() < 2 || n < 2) return out;
  std::vector<int> choice = ChooseTargetSymmetries(a, b, symmetries);
  // Re-reference to the labelling most views share.
  std::vector<int> count(symmetries.size(), 0);
  for (int c : choice) ++count[c];
  const int majority = static_cast<int>(
      std::max_element(count.begin(), count.end()) - count.begin());
  if (majority != 0) {
    for (int& c : choice) c = Compose(symmetries, majority, c);
  }
  std::vector<Rigid3d> relabelled_b(n);
  for (size_t j = 0; j < n; ++j) {
    relabelled_b[j] = symmetries[choice[j]].new_from_old * b[j];
    if (choice[j] != 0) ++out.proposed;
  }
  if (out.proposed == 0) return out;
  if (3 * out.proposed > static_cast<int>(n)) {
    out.implausible = true;
    return out;
  }
  // The residual test, against the kept views and the other turned views
  // in their relabelled frames.
  const std::vector<double> after = MotionAngleResiduals(a, relabelled_b);
  for (size_t j = 0; j < n; ++j) {
    if (choice[j] == 0) continue;
    if (after[j] <= kRelabelToleranceRad &&
        after[j] < out.residual_before[j]) {
      out.choice[j] = choice[j];
      ++out.relabelled;
    } else {
      ++out.rejected;
    }
  }
  for (size_t j = 0; j < n; ++j) {
    relabelled_b[j] = symmetries[out.choice[j]].new_from_old * b[j];
  }
  out.residual_after = MotionAngleResiduals(a, relabelled_b);
  return out;
}

}  // namespace handeye
