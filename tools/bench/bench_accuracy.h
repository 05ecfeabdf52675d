// `handeye bench --accuracy`: a seeded Monte Carlo on simulated data (the
// paper's arm, core/sim/synthetic_scene.h) comparing every closed form, OpenCV's
// seven solvers on the same data, the refinement (X, Y), the refinement with
// DH offsets, and the Cramer-Rao bound.
//
// One scene per (setup, views, robot error): noise-free corners and true
// joints, with the true arm perturbed from the nominal when robot error is
// on. Each trial redraws the pixel noise (and the joint noise) from its own
// SceneRandom stream seeded from (seed, configuration, trial), so the result
// does not depend on the number of threads. The bound (`crlb`,
// refine/crlb.h) is evaluated at the truth (true arm, true joints) for the
// pixel noise and, with robot error, the encoder noise: it is the bound of
// an estimator that knows the true arm and models the joint noise, a lower
// bound for every estimator here. With robot error `crlb_dh` is the bound of
// the DH refinement's own model (the offsets it keeps free estimated, the
// others at the nominal) at its identifiable truth; refined_dh's error
// against that identifiable truth is compared with it.
//
// Errors are reported for the unknown on the robot ("x": flange_from_camera
// or flange_from_target) and the unknown in the world ("y": base_from_target
// or base_from_camera), rotation angle in degrees and translation distance
// in millimetres.
#ifndef HANDEYE_TOOLS_BENCH_BENCH_ACCURACY_H_
#define HANDEYE_TOOLS_BENCH_BENCH_ACCURACY_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/sim/synthetic_scene.h"
#include "refine/refinement.h"
#include "tools/bench/bench_progress.h"

namespace handeye {

struct AccuracyOptions {
  int trials = 100;
  // Trials of the configurations with robot error, where the
  // joint-correction and DH refinements make a trial dearer.
  int robot_error_trials = 20;
  uint64_t seed = 1;
  std::vector<Setup> setups = {Setup::kEyeInHand, Setup::kEyeToHand};
  std::vector<int> views = {10, 20, 40};
  std::vector<double> pixel_noise = {0.1, 0.3, 1.0};
  std::vector<bool> robot_error = {false, true};
  // Robot error: encoder noise on the reported joints (rad) and the true
  // arm's DH parameters drawn around the nominal (m, rad).
  double joint_noise = 0.005 * M_PI / 180.0;
  double dh_noise_length = 0.2e-3;
  double dh_noise_angle = 0.02 * M_PI / 180.0;
  // refined_dh also estimates a per-view joint correction with the
  // simulated joint noise as its prior (RefineOptions::
  // joint_correction_sigma_rad): the model that matches the data. Off:
  // refined_dh takes the joints as exact.
  bool dh_joint_prior = true;
  int threads = 0;  // 0: all cores
  // A line counting the trials done over the whole grid.
  BenchProgress progress;

  bool IsValid(std::string* error) const;
};

// Rotation (deg) and translation (mm) of the robot-side ("x") and the
// world-side ("y") unknown.
struct ErrorComponents {
  double x_rot_deg = 0.0;
  double x_trans_mm = 0.0;
  double y_rot_deg = 0.0;
  double y_trans_mm = 0.0;
};

struct AccuracyRow {
  // closed_form/<method>, opencv/<method>, refined, refined_joints,
  // refined_dh, crlb, crlb_dh.
  std::string name;
  Setup setup = Setup::kEyeInHand;
  int views = 0;
  double pixel_noise = 0.0;
  bool robot_error = false;
  int trials = 0;    // trials that gave an answer
  int failures = 0;  // trials that did not
  ErrorComponents rmse;
  // rmse over the bound's sqrt(E|e|^2) per component; NaN without noise.
  ErrorComponents crlb_ratio;
  // refined_dh only (NaN otherwise): the RMSE against the identifiable
  // equivalent of the truth (X and Y of the DH refinement on noise-free
  // data: the true arm's deviations in the DH offsets that are held fixed
  // as inseparable from X and Y move into X and Y), and how far that
  // equivalent is from the truth.
  ErrorComponents rmse_vs_identifiable;
  ErrorComponents identifiable_offset;
  // refined_dh only: rmse_vs_identifiable over the crlb_dh bound.
  ErrorComponents identifiable_crlb_ratio;
  // Refinement rows: mean e^T P^-1 e of the reported 12 x 12 X/Y covariance
  // and the fraction of trials below chi2_12(0.95) = 21.03; NaN otherwise.
  double nees_mean = 0.0;
  double coverage95 = 0.0;
  // refined_dh only (NaN otherwise): the same against the identifiable
  // truth.
  double nees_vs_identifiable = 0.0;
  double coverage95_vs_identifiable = 0.0;
  // The paper's metric, means over trials of the mean per-pose residual of
  // A_i X = Y B_i on the measured poses: rotation (deg), translation (mm).
  double residual_rot_deg = 0.0;
  double residual_trans_mm = 0.0;
};

// Runs the whole grid. Returns false with *error when options are invalid
// or a scene cannot be synthesised.
bool RunAccuracy(const AccuracyOptions& options,
                 std::vector<AccuracyRow>* rows, std::string* error);

// Formatting: one table per configuration, or one JSON object per row.
std::string AccuracyTable(const std::vector<AccuracyRow>& rows);
std::vector<std::string> AccuracyJson(const std::vector<AccuracyRow>& rows);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_BENCH_BENCH_ACCURACY_H_
