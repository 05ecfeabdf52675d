// `handeye bench --speed`: wall time of every closed form and of OpenCV's
// solvers on the same A_i X = Y B_i data (core/sim/synthetic_axyb.h problems,
// 0.1 deg / 0.5 mm noise), of the refinement (X/Y, +DH offsets,
// +intrinsics) and the covariance on simulated scenes, of target detection
// in a rendered 1600 x 1200 image, and of the whole calibrate pipeline
// (simulate, PnP, closed forms, refinement, covariance) in-process.
//
// Each case runs `repeats` times, or fewer once it has used `max_seconds`
// (at least 3 runs, or 1 when a single run takes longer than that); the
// median, minimum and maximum are reported in microseconds. Single thread.
#ifndef HANDEYE_TOOLS_BENCH_BENCH_SPEED_H_
#define HANDEYE_TOOLS_BENCH_BENCH_SPEED_H_

#include <cstdint>
#include <string>
#include <vector>

#include "tools/bench/bench_progress.h"

namespace handeye {

struct SpeedOptions {
  std::vector<int> sizes = {10, 20, 100, 1000};   // closed forms, OpenCV
  std::vector<int> refine_views = {10, 20, 50, 200};
  int repeats = 51;
  double max_seconds = 2.0;
  bool detection = true;
  bool pipeline = true;
  int pipeline_views = 20;
  // With `pipeline`: PnP and `handeye diagnose`'s closed forms on a scene
  // of this many views (row diagnose/total).
  int diagnose_views = 500;
  uint64_t seed = 1;
  // A line counting the cases (rows) done.
  BenchProgress progress;

  bool IsValid(std::string* error) const;
};

struct SpeedRow {
  // closed_form/<method>, opencv/<method>, refine/{xy,xy_dh,xy_intrinsics},
  // covariance, detect/image, calibrate/total, diagnose/total.
  std::string name;
  std::string size_key;  // "n" (poses), "views", or "" (detect/image)
  int size = 0;
  int repeats = 0;
  double median_us = 0.0;
  double min_us = 0.0;
  double max_us = 0.0;
  // Closed-form and OpenCV rows: OpenCV SHAH's median over this row's at
  // the same n (> 1: faster than OpenCV SHAH); NaN for the other rows.
  double speedup_vs_opencv_shah = 0.0;
};

// Returns false with *error when a case cannot be set up (a scene that
// cannot be synthesised, a board that is not detected) or fails to run.
bool RunSpeed(const SpeedOptions& options, std::vector<SpeedRow>* rows,
              std::string* error);

std::string SpeedTable(const std::vector<SpeedRow>& rows);
std::vector<std::string> SpeedJson(const std::vector<SpeedRow>& rows);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_BENCH_BENCH_SPEED_H_
