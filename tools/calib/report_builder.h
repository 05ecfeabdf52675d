// The QA report's data (io/formats/report_data.h) from what the calibration
// pipeline computed: per-corner residuals through the calibrated chain, the
// closed forms against the refinement, the motion diversity, leave-one-view-
// out, the per-view robot corrections and the QA verdict. Pixels, degrees
// and millimetres as ReportData's fields say; frames named
// target_from_source.
#ifndef HANDEYE_TOOLS_CALIB_REPORT_BUILDER_H_
#define HANDEYE_TOOLS_CALIB_REPORT_BUILDER_H_

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/closed_form.h"
#include "core/dataset.h"
#include "io/formats/report_data.h"
#include "io/formats/result_io.h"
#include "refine/refinement.h"
#include "tools/calib/motion_diversity.h"
#include "tools/calib/pipeline.h"
#include "tools/calib/qa_verdict.h"

namespace handeye {

// A calibrated chain: the two unknowns, and what the refinement changed
// beyond them (all optional: a closed form has none of these).
struct ChainEstimate {
  Rigid3d robot_side;  // flange_from_camera | flange_from_target
  Rigid3d world_side;  // base_from_target | base_from_camera
  std::optional<RobotModel> robot;    // refined kinematics
  std::optional<CameraModel> camera;  // refined intrinsics
  // Per-view robot corrections by sample id (RefineResult's).
  std::map<std::string, std::vector<double>> joint_corrections;
  std::map<std::string, Rigid3d> corrected_base_from_flange;
};
ChainEstimate EstimateOf(const RefineResult& refined);
ChainEstimate EstimateOf(const Rigid3d& robot_side, const Rigid3d& world_side);

// base_from_flange of a sample under `estimate`: the corrected pose, else
// the forward kinematics of (joints + correction) through the refined (else
// the dataset's) robot, else the measured pose. False when the sample has
// no robot pose.
bool EstimatedBaseFromFlange(const Dataset& dataset,
                             const Sample& sample,
                             const ChainEstimate& estimate,
                             Rigid3d* base_from_flange);

// Observed minus predicted pixel of every corner of every sample with
// corners, through robot pose -> estimate -> camera (the refined camera when
// there is one). `rejected` holds "sample_id/corner_id" keys and whole
// sample ids of what the refinement rejected (kept = false). Values are
// rounded to 1e-4 px (the file stays short; far below any noise). Corners
// that project behind the camera are left out.
std::vector<CornerResidual> ComputeCornerResiduals(
    const Dataset& dataset,
    const ChainEstimate& estimate,
    const std::vector<std::string>& rejected);
// The `rejected` keys of a refinement's summary.
std::vector<std::string> RejectedKeys(const RefineSummary& summary);
// Per-corner Euclidean RMS of `residuals` (kept ones only when `kept_only`).
double ResidualRms(const std::vector<CornerResidual>& residuals,
                   bool kept_only);

// Per-view corrections of the robot measurement (joint or pose
// corrections) as measured^-1 * corrected: rotation angle and translation.
std::vector<ViewCorrection> ComputeViewCorrections(
    const Dataset& dataset, const ChainEstimate& estimate);

// Called after every leave-one-out fold: folds done, folds in all, seconds
// since the start (tools/calib/leave_one_out.h).
using LeaveOneOutProgress =
    std::function<void(int done, int total, double elapsed_s)>;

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
