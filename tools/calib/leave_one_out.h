// Leave-one-view-out, written once for the QA report and the bench: each
// held-out view is removed from the used views in turn, the estimators are
// solved on the rest, and the held-out view's corners are predicted through
// each estimate with the view's measured robot pose (a held-out view has no
// correction) and the estimate's camera (the dataset's when not refined).
//
// The figures: per fold, the RMS over the held-out view's corners (or, for
// a pose-only sample, the held-out pose's residual: the rotation angle of
// measured^-1 * predicted camera_from_target in degrees and the length of
// its translation difference in millimetres, as the refinement's pose rows);
// per estimator, the RMS pooled over every corner of every held-out view,
// sqrt(sum of squared residuals / number of corners). Pooling weighs every
// corner once, as the in-sample reprojection RMS does, so the two are
// comparable and a view that shows few corners does not weigh as much as a
// full one.
#ifndef HANDEYE_TOOLS_CALIB_LEAVE_ONE_OUT_H_
#define HANDEYE_TOOLS_CALIB_LEAVE_ONE_OUT_H_

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "tools/calib/pipeline.h"
#include "tools/calib/chain_evaluation.h"

namespace handeye {

// One estimator's answer on one fold.
struct FoldEstimate {
  std::string method;  // e.g. "dq_two_step", "refined"
  bool ok = false;     // false: the estimator failed on this fold
  ChainEstimate estimate;
};

// Solves every estimator on one fold. `used` holds the fold's used samples
// (the held-out one removed, dataset order kept); `records` (indexed as the
// whole dataset's samples) marks the held-out view used = false. Both are
// valid only during the call.
using FoldSolver = std::function<std::vector<FoldEstimate>(
    const Dataset& used, const std::vector<ViewRecord>& records)>;

// Called after every fold: folds done, folds in all, seconds since the
// start. The library prints nothing; a caller may show progress.
using LeaveOneOutProgress =
    std::function<void(int done, int total, double elapsed_s)>;

struct LeaveOneOutFold {
  std::string id;   // the held-out sample
  int corners = 0;  // its corners
  bool pose = false;  // a pose-only sample: rot_deg / trans_mm, no rms_px
  // Held-out RMS by method, pixels; -1 where the estimator failed.
  std::map<std::string, double> rms_px;
  // Pose-only samples: the held-out pose's residual by method, deg and mm;
  // -1 where the estimator failed.
  std::map<std::string, double> rot_deg;
  std::map<std::string, double> trans_mm;
  // The fold's answer by method, for the estimators that answered.
  std::map<std::string, ChainEstimate> estimates;
};

struct LeaveOneOutFigures {
  std::vector<LeaveOneOutFold> folds;
  // By method: the RMS pooled over the corners of the held-out views of
  // the folds it answered (absent when it answered none).
  std::map<std::string, double> pooled_rms_px;
  // By method: how many folds gave an answer (of folds.size()).
  std::map<std::string, int> answered_folds;
};

// The held-out views are the sample ids of `held_out` that `records` marks
// used and that have corners or a measured camera_from_target (others are
// skipped).
LeaveOneOutFigures LeaveOneViewOut(const Dataset& dataset,
                                   const std::vector<ViewRecord>& records,
                                   const std::vector<std::string>& held_out,
                                   const FoldSolver& solve,
                                   const LeaveOneOutProgress& progress = {});

// The report's and the bench's leave-one-view-out on the fold loop above:
// each view in `held_out` (sample ids with corners) removed in turn, every
// closed form solved on the remaining used views and, when
// `refine_options` is given, the refinement seeded by the `chosen` closed
// form (covariance off, Huber loss); the held-out view's reprojection RMS
// through each chain with its measured robot pose. With `steps` (the full
// refinement's RefineResult::leave_one_out), a fold's refined answer is
// the one-step estimate of its view instead of a refit, unless the step
// was not formed or marks the view influential (refine/refinement.h,
// LeaveOneOutStep): those views, and views without a step, are refitted.
// `more` (may be null) solves further estimators on every fold (the
// bench's OpenCV solvers); they are scored as the others, under the
// method names it gives.
struct LeaveOneOutResult {
  std::vector<LeaveOneOutRow> rows;
  // By method name ("refined" too): the RMS pooled over the corners of all
  // held-out views; a method that failed on some fold is left out.
  std::map<std::string, double> pooled_rms_px;
  // By method name: how many folds it answered (of rows.size()).
  std::map<std::string, int> answered_folds;
  // The refined answer of every fold, when the refinement answered them
  // all (empty otherwise): the jackknife's sample.
  std::vector<ChainEstimate> refined_folds;
  // The folds whose refined answer came from a full refit, and from a
  // one-step estimate.
  std::vector<std::string> refitted;
  int one_step = 0;
};
LeaveOneOutResult RunLeaveOneOut(const Dataset& dataset,
                                 const std::vector<ViewRecord>& records,
                                 const std::vector<std::string>& held_out,
                                 ClosedFormMethod chosen,
                                 const RefineOptions* refine_options,
                                 const LeaveOneOutProgress& progress = {},
                                 const std::vector<LeaveOneOutStep>* steps =
                                     nullptr,
                                 const FoldSolver* more = nullptr);

// The RMS over the corners of `one_view` (a dataset holding the held-out
// sample only) through `estimate`, from ComputeCornerResiduals' residuals;
// adds the pooled terms to *sum_squares and *corners. < 0 when no corner
// projects.
double HeldOutRms(const Dataset& one_view, const ChainEstimate& estimate,
                  double* sum_squares, int* corners);

// The residual of a pose-only `sample` (its camera_from_target) through
// `estimate` and the sample's measured robot pose: the rotation angle of
// measured^-1 * predicted in degrees, the length of the translation
// difference in millimetres. False when the sample has no robot pose or no
// camera_from_target.
bool HeldOutPoseResidual(const Dataset& dataset, const Sample& sample,
                         const ChainEstimate& estimate, double* rot_deg,
                         double* trans_mm);

// The jackknife scatter of the two unknowns over the fold solutions:
// sqrt((n - 1) / n * sum_i (theta_i - mean)^2) per tangent component, with
// theta_i = PoseTangentError(fold_i, full) (refine/pose_manifold.h: the
// rotation about the transform's own axes, then the translation), keyed as
// the uncertainty rows, <robot side>.rx .. .tz then <world side>.rx .. .tz,
// in deg and mm. Empty with fewer than 2 folds.
std::map<std::string, double> JackknifeStd(
    Setup setup, const ChainEstimate& full,
    const std::vector<ChainEstimate>& folds);

// Sets jackknife_std on the rows of `uncertainty` that `jackknife` names
// (deg rows from deg, mm rows from mm; rows in other units are left).
void ApplyJackknife(const std::map<std::string, double>& jackknife,
                    Uncertainty* uncertainty);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_LEAVE_ONE_OUT_H_
