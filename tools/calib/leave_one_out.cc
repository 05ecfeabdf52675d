#include "tools/calib/leave_one_out.h"

#include <chrono>
#include <cmath>
#include <utility>

#include "core/axyb_mapping.h"
#include "core/rotation.h"
#include "core/pose_error.h"

namespace handeye {

double HeldOutRms(const Dataset& one_view, const ChainEstimate& estimate,
                  double* sum_squares, int* corners) {
  const std::vector<CornerResidual> residuals =
      ComputeCornerResiduals(one_view, estimate, {});
  if (residuals.empty()) return -1.0;
  double sum = 0.0;
  for (const CornerResidual& r : residuals) sum += r.du * r.du + r.dv * r.dv;
  *sum_squares += sum;
  *corners += static_cast<int>(residuals.size());
  return ResidualRms(residuals, false);
}

bool HeldOutPoseResidual(const Dataset& dataset, const Sample& sample,
                         const ChainEstimate& estimate, double* rot_deg,
                         double* trans_mm) {
  if (!sample.camera_from_target.has_value()) return false;
  // The held-out sample has no correction: its measured pose.
  ChainEstimate measured = estimate;
  measured.corrected_base_from_flange.erase(sample.id);
  measured.joint_corrections.erase(sample.id);
  Rigid3d base_from_flange;
  if (!EstimatedBaseFromFlange(dataset, sample, measured, &base_from_flange)) {
    return false;
  }
  const Rigid3d predicted =
      SceneCameraFromTarget(dataset.setup, estimate.robot_side,
                            estimate.world_side, base_from_flange);
  const Rigid3d& observed = *sample.camera_from_target;
  *rot_deg = RotationDistance(observed.RotationMatrix(),
                              predicted.RotationMatrix()) *
             180.0 / M_PI;
  *trans_mm = 1e3 * (predicted.translation - observed.translation).norm();
  return true;
}

LeaveOneOutFigures LeaveOneViewOut(const Dataset& dataset,
                                   const std::vector<ViewRecord>& records,
                                   const std::vector<std::string>& held_out,
                                   const FoldSolver& solve,
                                   const LeaveOneOutProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  // The held-out indices first, so that progress knows the total.
  std::vector<size_t> indices;
  for (const std::string& id : held_out) {
    size_t index = records.size();
    for (size_t i = 0; i < records.size(); ++i) {
      if (records[i].id == id && records[i].used) index = i;
    }
    if (index == records.size()) continue;
    const Sample& sample = dataset.samples[index];
    if (sample.corners.empty() && !sample.camera_from_target.has_value()) {
      continue;
    }
    indices.push_back(index);
  }
  // One copy of the used samples and of the records; each fold moves its
  // held-out sample out and back in (no copy of the dataset per fold).
  std::vector<ViewRecord> fold_records = records;
  Dataset used = UsedSamples(dataset, records);
  std::vector<size_t> used_index(records.size(), used.samples.size());
  for (size_t i = 0, k = 0; i < records.size(); ++i) {
    if (records[i].used) used_index[i] = k++;
  }
  Dataset one_view = used;
  one_view.samples.clear();

  LeaveOneOutFigures figures;
  std::map<std::string, double> sum_squares;
  std::map<std::string, int> corners;
  for (size_t n = 0; n < indices.size(); ++n) {
    const size_t index = indices[n];
    const size_t k = used_index[index];
    fold_records[index].used = false;
    Sample sample = std::move(used.samples[k]);
    used.samples.erase(used.samples.begin() + k);
    const std::vector<FoldEstimate> estimates = solve(used, fold_records);
    used.samples.insert(used.samples.begin() + k, std::move(sample));
    fold_records[index].used = true;

    one_view.samples.assign(1, dataset.samples[index]);
    LeaveOneOutFold fold;
    fold.id = dataset.samples[index].id;
    fold.corners = static_cast<int>(dataset.samples[index].corners.size());
    fold.pose = fold.corners == 0;
    for (const FoldEstimate& e : estimates) {
      if (fold.pose) {
        double rot = -1.0, trans = -1.0;
        if (e.ok && !HeldOutPoseResidual(dataset, dataset.samples[index],
                                         e.estimate, &rot, &trans)) {
          rot = trans = -1.0;
        }
        fold.rot_deg[e.method] = rot;
        fold.trans_mm[e.method] = trans;
        if (e.ok) fold.estimates[e.method] = e.estimate;
        int& answered = figures.answered_folds[e.method];
        if (rot >= 0.0) ++answered;
        continue;
      }
      const double rms =
          e.ok ? HeldOutRms(one_view, e.estimate, &sum_squares[e.method],
                            &corners[e.method])
               : -1.0;
      fold.rms_px[e.method] = rms;
      if (e.ok) fold.estimates[e.method] = e.estimate;
      int& answered = figures.answered_folds[e.method];
      if (rms >= 0.0) ++answered;
    }
    figures.folds.push_back(std::move(fold));
    if (progress) {
      progress(static_cast<int>(n + 1), static_cast<int>(indices.size()),
               std::chrono::duration<double>(
                   std::chrono::steady_clock::now() - start)
                   .count());
    }
  }
  for (const auto& [method, sum] : sum_squares) {
    if (corners[method] > 0) {
      figures.pooled_rms_px[method] = std::sqrt(sum / corners[method]);
    }
  }
  return figures;
}

std::map<std::string, double> JackknifeStd(
    Setup setup, const ChainEstimate& full,
    const std::vector<ChainEstimate>& folds) {
  std::map<std::string, double> out;
  const size_t n = folds.size();
  if (n < 2) return out;
  // Per fold: [robot side rotation (3), translation (3), world side ...].
  std::vector<Eigen::Matrix<double, 12, 1>> theta(n);
  Eigen::Matrix<double, 12, 1> mean = Eigen::Matrix<double, 12, 1>::Zero();
  for (size_t i = 0; i < n; ++i) {
    theta[i] << PoseTangentError(folds[i].robot_side, full.robot_side),
        PoseTangentError(folds[i].world_side, full.world_side);
    mean += theta[i] / static_cast<double>(n);
  }
  Eigen::Matrix<double, 12, 1> sum = Eigen::Matrix<double, 12, 1>::Zero();
  for (const auto& t : theta) sum += (t - mean).cwiseAbs2();
  const Eigen::Matrix<double, 12, 1> std =
      (sum * (static_cast<double>(n) - 1.0) / static_cast<double>(n))
          .cwiseSqrt();
  const std::string frames[2] = {RobotSideName(setup), WorldSideName(setup)};
  const char* const axes[6] = {"rx", "ry", "rz", "tx", "ty", "tz"};
  for (int f = 0; f < 2; ++f) {
    for (int k = 0; k < 6; ++k) {
      const double scale = k < 3 ? 180.0 / M_PI : 1e3;  // deg, mm
      out[frames[f] + "." + axes[k]] = std(6 * f + k) * scale;
    }
  }
  return out;
}

void ApplyJackknife(const std::map<std::string, double>& jackknife,
                    Uncertainty* uncertainty) {
  for (ResultParameter& p : uncertainty->parameters) {
    const auto it = jackknife.find(p.name);
    if (it == jackknife.end()) continue;
    const bool rotation = p.name.size() > 3 &&
                          p.name[p.name.size() - 2] == 'r';
    if (p.unit == (rotation ? "deg" : "mm")) p.jackknife_std = it->second;
  }
}

}  // namespace handeye
