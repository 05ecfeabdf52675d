// Leave-one-view-out for the QA report (tools/calib/report_builder.h).
#include <cmath>
#include <string>
#include <vector>

#include "tools/calib/report_builder.h"

namespace handeye {
namespace {

// Reprojection RMS of one sample's corners through `estimate` (its measured
// robot pose: a held-out view has no correction); < 0 when it has none.
double HeldOutRms(const Dataset& dataset,
                  const Sample& sample,
                  const ChainEstimate& estimate) {
  Dataset one = dataset;
  one.samples = {sample};
  const std::vector<CornerResidual> residuals =
      ComputeCornerResiduals(one, estimate, {});
  return residuals.empty() ? -1.0 : ResidualRms(residuals, false);
}

}  // namespace

LeaveOneOutResult RunLeaveOneOut(const Dataset& dataset,
                                 const std::vector<ViewRecord>& records,
                                 const std::vector<std::string>& held_out,
                                 ClosedFormMethod chosen,
                                 const RefineOptions* refine_options) {
  LeaveOneOutResult result;
  std::map<std::string, double> sums;
  std::map<std::string, int> counts;
  std::map<std::string, bool> failed;
  RefineOptions options;
  if (refine_options != nullptr) {
    // Only the estimate is needed: no covariance, a convex loss.
    options = *refine_options;
    options.compute_covariance = false;
    if (options.loss != LossType::kNone) options.loss = LossType::kHuber;
  }
  auto add = [&](const std::string& method, double rms) {
    if (rms < 0.0) {
      failed[method] = true;
      return;
    }
    sums[method] += rms;
    counts[method] += 1;
  };
  for (const std::string& id : held_out) {
    size_t index = records.size();
    for (size_t i = 0; i < records.size(); ++i) {
      if (records[i].id == id && records[i].used) index = i;
    }
    if (index == records.size() || dataset.samples[index].corners.empty()) {
      continue;
    }
    const Sample& sample = dataset.samples[index];
    std::vector<ViewRecord> rest = records;
    rest[index].used = false;
    const std::vector<ClosedFormRun> runs =
        RunClosedForms(dataset.setup, rest, chosen);
    LeaveOneOutRow row;
    row.id = id;
    row.closed_form_rms_px = -1.0;
    for (const ClosedFormRun& run : runs) {
      const double rms =
          run.ok ? HeldOutRms(dataset, sample,
                              EstimateOf(run.robot_side, run.world_side))
                 : -1.0;
      add(ClosedFormMethodName(run.method), rms);
      if (run.method == chosen) row.closed_form_rms_px = rms;
    }
    if (refine_options != nullptr) {
      double rms = -1.0;
      const ClosedFormRun& seed = runs.front();
      if (seed.ok) {
        RefineResult refined;
        RefineSummary summary;
        if (Refine(UsedSamples(dataset, rest),
                   RefineInput{seed.robot_side, seed.world_side}, options,
                   &refined, &summary)) {
          rms = HeldOutRms(dataset, sample, EstimateOf(refined));
        }
      }
      add("refined", rms);
      row.refined_rms_px = rms;
    }
    result.rows.push_back(row);
  }
  for (const auto& [method, sum] : sums) {
    if (!failed[method] && counts[method] > 0) {
      result.mean_rms_px[method] = sum / counts[method];
    }
  }
  return result;
}

}  // namespace handeye
