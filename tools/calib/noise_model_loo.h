// The noise models side by side: for the default (robot_noise auto), the
// pixel-only fit (none) and the robot model the data admit (pose, or
// joints when every sample has joints), each refitted on every
// leave-one-view-out fold (tools/calib/leave_one_out.h, one refit per fold
// and model, seeded by the fold's dq_two_step closed form) and scored by
// the held-out views' reprojection RMS through their measured robot poses,
// pooled over their corners; and how honest each model's reported sigma
// is: the geometric mean over the 12 components of X and Y of the full
// fit's std over the jackknife scatter of its folds (JackknifeStd).
#ifndef HANDEYE_TOOLS_CALIB_NOISE_MODEL_LOO_H_
#define HANDEYE_TOOLS_CALIB_NOISE_MODEL_LOO_H_

#include <string>
#include <vector>

#include "core/dataset.h"
#include "refine/refinement.h"
#include "tools/calib/pipeline.h"

namespace handeye {

struct NoiseModelLoo {
  std::string model;  // "auto", "none", "pose", "joints"
  std::string chosen;  // the model the full fit reports (auto's choice)
  int folds = 0;       // folds answered (of the held-out views)
  double loo_rms_px = -1.0;   // pooled; -1 when a fold failed
  double fit_rms_px = -1.0;   // in-sample, all used views
  // Geometric mean and smallest of std / jackknife over the 12
  // components; -1 when the covariance or a fold is missing.
  double std_over_jackknife = -1.0;
  double min_std_over_jackknife = -1.0;
};

// `dataset` with `records` (the used views) and `held_out` (sample ids
// with corners); `base` the refinement options (robot_noise is set per
// model, the covariance on for the full fit and off in the folds).
// The robot model is left out when the data admit none.
std::vector<NoiseModelLoo> CompareNoiseModels(
    const Dataset& dataset, const std::vector<ViewRecord>& records,
    const std::vector<std::string>& held_out, const RefineOptions& base);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_NOISE_MODEL_LOO_H_
