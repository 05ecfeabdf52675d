// The QA report's data (io/formats/report_data.h) from what the calibration
// pipeline computed: the closed forms against the refinement, per-corner
// residuals through the calibrated chain (tools/calib/chain_evaluation.h),
// the motion diversity, leave-one-view-out, the per-view robot corrections,
// the QA verdict and the next views to take. Pixels, degrees and
// millimetres as ReportData's fields say; frames named target_from_source.
#ifndef HANDEYE_TOOLS_CALIB_REPORT_BUILDER_H_
#define HANDEYE_TOOLS_CALIB_REPORT_BUILDER_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/closed_form.h"
#include "core/dataset.h"
#include "io/formats/report_data.h"
#include "io/formats/result_io.h"
#include "refine/refinement.h"
#include "tools/calib/chain_evaluation.h"
#include "tools/calib/motion_diversity.h"
#include "tools/calib/pipeline.h"
#include "tools/calib/qa_verdict.h"

namespace handeye {

// "chessboard 9x6, 25 mm" and the like.
std::string DescribeTarget(const TargetSpec& target);

// Rotation (deg) and translation (mm) errors of the two unknowns against
// `truth` into `row` (has_truth_error = false without a truth).
void FillTruthError(const Rigid3d& robot_side,
                    const Rigid3d& world_side,
                    const std::optional<GroundTruth>& truth,
                    MethodComparison* row);

// The comparison row of a closed-form run: RMS over `used` (the used
// views), errors against `truth` when given.
MethodComparison ClosedFormRow(const Dataset& used,
                               const ClosedFormRun& run,
                               const std::optional<GroundTruth>& truth);

// True when a standard-deviation check of `qa` failed on its value (not
// for want of a covariance).
bool QaFailsOnStd(const QaVerdict& qa);

// The `count` poses from the neighbourhood of the views the refinement kept
// that would most reduce the largest standard deviations (SuggestNextViews
// of tools/calib/plan.h, seed 1, the criterion normalised by `limits`),
// with the predicted stds; a plan that cannot be made is a note.
NextViews SuggestNextViewsForReport(const Dataset& dataset,
                                    const std::vector<ViewRecord>& records,
                                    const RefineResult& refined,
                                    const RefineSummary& summary,
                                    const QaLimits& limits, int count);

// Everything the report is built from (pointers owned by the caller).
struct ReportInputs {
  std::string dataset_description;  // e.g. "data/cell.yaml (20 views)"
  // All samples after detection and relabelling, and what happened to them.
  const Dataset* dataset = nullptr;
  const std::vector<ViewRecord>* records = nullptr;
  const std::vector<ClosedFormRun>* runs = nullptr;  // the chosen one first
  // The refinement (null when off) and its options (for leave-one-out).
  const RefineResult* refined = nullptr;
  const RefineSummary* summary = nullptr;
  const RefineOptions* refine_options = nullptr;
  bool leave_one_out = true;
  LeaveOneOutProgress leave_one_out_progress;  // may be empty
  ReportCamera camera;  // filled by the caller (it knows the source)
  QaLimits qa;
  // Out (may be null): the jackknife scatter of the refined unknowns by
  // uncertainty row name (leave_one_out.h's JackknifeStd); left empty when
  // leave-one-out did not run or a fold's refinement failed.
  std::map<std::string, double>* jackknife_std = nullptr;
};

// The whole ReportData: methods (closed forms in `runs` order, then
// "refined"), per-corner residuals at the final estimate (views set aside
// before the solvers and corners or views the refinement rejected have
// kept = false), motion diversity, leave-one-view-out over the views the
// final estimate kept, per-view corrections, the target-origin semi-axes
// and the QA verdict of `result` (its residuals and uncertainty); when the
// verdict fails on a standard deviation, the 3 next views that would most
// help (SuggestNextViewsForReport).
ReportData BuildReportData(const ReportInputs& in,
                           const CalibrationResult& result);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_REPORT_BUILDER_H_
