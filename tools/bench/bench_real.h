// `handeye bench --real_data=DIR`: the closed forms, OpenCV's solvers and
// the refinement on recorded datasets, which have no ground truth. Each is
// scored by leave-one-view-out reprojection: solve on all views but one,
// predict the left-out view's corners through the chain robot pose ->
// (robot side, world side) -> camera, and take the RMS over every corner of
// every left-out view (pixels; tools/calib/leave_one_out.h, RunLeaveOneOut,
// the leave-one-out of the QA report: the refinement's folds are the full
// fit's one-step estimates except for the influential views, which are
// refitted). A method that failed on some fold has no pooled figure (NaN),
// only its count of answered folds. The in-sample RMS on all views is given
// too. Then the noise models side by side (noise_model/<model>): the
// default (auto), the pixel-only fit (none) and the robot model, each
// refitted on every fold, with std / jackknife of its full fit.
//
// DIR is searched (three levels deep) for layouts io/import/importers.h reads:
// ViSP hand-eye folders (*pose_rPe_*.yaml) and ROS-Industrial
// cal_data.yaml files, imported in memory with ImportDataset, and
// dataset.yaml files (`handeye import`'s output, read as they are). A dataset
// whose target cannot be detected here (ChArUco, AprilTag) or that has too
// few usable views is skipped with a note.
#ifndef HANDEYE_TOOLS_BENCH_BENCH_REAL_H_
#define HANDEYE_TOOLS_BENCH_BENCH_REAL_H_

#include <string>
#include <vector>

#include "tools/bench/bench_progress.h"

namespace handeye {

struct RealRow {
  std::string dataset;  // the folder, relative to DIR
  std::string name;     // closed_form/<method>, opencv/<method>, refined
  std::string setup;
  int views = 0;        // usable views
  int folds = 0;        // left-out views that gave an answer
  double loo_rms_px = 0.0;
  double fit_rms_px = 0.0;  // all views, in-sample
  // Rows noise_model/<auto|none|pose|joints> (tools/calib/noise_model_loo.h):
  // every fold refitted with that model; the geometric mean and smallest
  // of std / jackknife over X and Y's 12 components (NaN elsewhere), and
  // the model auto chose.
  double std_over_jackknife = 0.0;
  double min_std_over_jackknife = 0.0;
  std::string chosen;
};

// Fills rows for every dataset found under `dir`; `notes` says what was
// found, skipped and why; `progress`: a line counting the datasets done.
// Returns false with *error only when `dir` cannot be listed.
bool RunRealData(const std::string& dir, const BenchProgress& progress,
                 std::vector<RealRow>* rows, std::vector<std::string>* notes,
                 std::string* error);

std::string RealTable(const std::vector<RealRow>& rows);
std::vector<std::string> RealJson(const std::vector<RealRow>& rows);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_BENCH_BENCH_REAL_H_
