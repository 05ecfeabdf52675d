#include "tools/calib/leave_one_out.h"

#include <chrono>
#include <cmath>
#include <utility>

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
    if (index == records.size() || dataset.samples[index].corners.empty()) {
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
    for (const FoldEstimate& e : estimates) {
      const double rms =
          e.ok ? HeldOutRms(one_view, e.estimate, &sum_squares[e.method],
                            &corners[e.method])
               : -1.0;
      fold.rms_px[e.method] = rms;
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

}  // namespace handeye
