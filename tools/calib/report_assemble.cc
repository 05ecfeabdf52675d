// BuildReportData (tools/calib/report_builder.h): the parts put together.
#include <string>
#include <vector>

#include "tools/calib/chain_evaluation.h"
#include "tools/calib/leave_one_out.h"
#include "tools/calib/report_builder.h"

namespace handeye {

ReportData BuildReportData(const ReportInputs& in,
                           const CalibrationResult& result) {
  const Dataset& dataset = *in.dataset;
  const std::vector<ViewRecord>& records = *in.records;
  const std::vector<ClosedFormRun>& runs = *in.runs;
  const ClosedFormRun& chosen = runs.front();
  ReportData report;
  report.dataset_description = in.dataset_description;
  report.target_description = dataset.target.has_value()
                                  ? DescribeTarget(*dataset.target)
                                  : "none (the samples give target poses)";
  report.views_total = static_cast<int>(dataset.samples.size());
  report.camera = in.camera;

  const Dataset used = UsedSamples(dataset, records);
  for (const ClosedFormRun& run : runs) {
    report.methods.push_back(ClosedFormRow(used, run, dataset.ground_truth));
  }
  const bool refined = in.refined != nullptr && in.summary != nullptr;
  if (refined) {
    MethodComparison row;
    row.method = "refined";
    row.status = RefineStatusName(in.summary->status);
    row.ok = true;
    row.message = in.summary->message;
    row.rms_px = in.summary->final_rms_px;
    FillTruthError(in.refined->robot_side, in.refined->world_side,
                   dataset.ground_truth, &row);
    report.methods.push_back(row);
  }

  const ChainEstimate estimate =
      refined ? EstimateOf(*in.refined)
              : EstimateOf(chosen.robot_side, chosen.world_side);
  std::vector<std::string> rejected;
  if (refined) rejected = RejectedKeys(*in.summary);
  for (const ViewRecord& r : records) {
    if (!r.used) rejected.push_back(r.id);
  }
  report.corners = ComputeCornerResiduals(dataset, estimate, rejected);

  report.motion = ComputeMotionDiversity(dataset.setup, records, chosen.summary);

  if (in.leave_one_out) {
    std::vector<std::string> held_out;
    if (refined) {
      for (const SampleResidual& s : in.summary->samples) {
        if (s.used) held_out.push_back(s.sample_id);
      }
    } else {
      for (const ViewRecord& r : records) {
        if (r.used) held_out.push_back(r.id);
      }
    }
    const LeaveOneOutResult loo =
        RunLeaveOneOut(dataset, records, held_out, chosen.method,
                       refined ? in.refine_options : nullptr,
                       in.leave_one_out_progress,
                       refined ? &in.refined->leave_one_out : nullptr);
    report.leave_one_out = loo.rows;
    if (refined && in.jackknife_std != nullptr) {
      *in.jackknife_std = JackknifeStd(dataset.setup, estimate,
                                       loo.refined_folds);
    }
    for (MethodComparison& row : report.methods) {
      const auto pooled = loo.pooled_rms_px.find(row.method);
      if (pooled != loo.pooled_rms_px.end()) row.loo_rms_px = pooled->second;
    }
  }

  if (refined) {
    report.corrections = ComputeViewCorrections(dataset, estimate);
    const CovarianceReport& covariance = in.refined->covariance;
    if (covariance.ok()) {
      report.has_target_origin = true;
      report.target_origin_semi_axes_mm = covariance.target_origin_semi_axes_mm;
      report.target_origin_axes = covariance.target_origin_axes;
    }
  }
  report.qa = EvaluateQa(result, in.qa);
  if (refined && QaFailsOnStd(report.qa)) {
    report.next_views = SuggestNextViewsForReport(
        dataset, records, *in.refined, *in.summary, in.qa, /*count=*/3);
  }
  return report;
}

}  // namespace handeye
