// How a calibration treats the camera's intrinsics (issue: "camera or
// robot?"): intrinsics calibrated from the same views are refined jointly
// with the two unknowns by default; intrinsics given from elsewhere are held
// fixed, and when their covariance is known (dataset.yaml camera.covariance)
// it enters the answer's covariance.
#ifndef HANDEYE_TOOLS_CALIB_INTRINSICS_PLAN_H_
#define HANDEYE_TOOLS_CALIB_INTRINSICS_PLAN_H_

#include <string>

#include "core/dataset.h"
#include "io/formats/result_io.h"
#include "refine/refinement.h"
#include "tools/calib/pipeline.h"

namespace handeye {

struct CalibrateOptions;  // tools/calib/calibrate.h

struct IntrinsicsPlan {
  bool applies = false;     // a single camera with intrinsics and corners
  bool from_views = false;  // calibrated from this dataset's views
  bool refine = false;      // refined jointly with the two unknowns
  std::string reason;       // one sentence, for the console and result.yaml
};

// `dataset` after PrepareCameraViews (intrinsics calibrated by this run are
// in it, with their provenance); `performed` what this run calibrated.
// refine_options.refine_intrinsics set refines them whatever their source;
// else refine_intrinsics_from_views refines those from the views.
IntrinsicsPlan PlanIntrinsics(const CalibrateOptions& options,
                              const Dataset& dataset,
                              const IntrinsicsCalibration& performed);

// result.yaml's `intrinsics:` from the plan.
IntrinsicsInfo ToIntrinsicsInfo(const IntrinsicsPlan& plan);

// Held intrinsics of known covariance (`used.camera_provenance`): adds
// their share S Sigma_K S^T to the covariance of the two unknowns in
// `refined->covariance` (its first 12 rows; the parameters' std and the
// correlation follow). S, the answer's sensitivity to the intrinsics, by
// central differences along the eigenvectors of Sigma_K (+-1 sigma each):
// the refinement again from `refined` with the intrinsics moved, the noise
// model and its sigmas of `summary` fixed, no loss and the corners
// `summary` rejected left out. False (nothing changed, *why says it) when
// the covariance names a parameter the camera does not have, or a solve
// fails. The target origin's semi-axes are left as they were.
bool PropagateIntrinsicsCovariance(const Dataset& used,
                                   const RefineOptions& options,
                                   const RefineSummary& summary,
                                   RefineResult* refined, std::string* why);

// Intrinsics refined jointly from few or distant views may leave the
// higher distortion terms (k3 .. k6) undetermined: the covariance is then
// rank deficient. Refines again from `start` with those terms held at their
// calibrated values, noting them in summary->fixed. True when it refitted
// (and the refit succeeded).
bool RefitWithoutWeakDistortion(const Dataset& used, const RefineInput& start,
                                RefineOptions* options, RefineResult* refined,
                                RefineSummary* summary);

struct CalibrateOutput;  // tools/calib/calibrate.h
struct DistortionCheck;  // tools/calib/calibrate_noise.h

// After the refinement (out->refine_result / refine_summary on `used` with
// *options): with the intrinsics held, the camera-or-robot test
// (tools/calib/camera_or_robot.h), whose camera answer replaces the fit and
// sets options->refine_intrinsics (and out->dataset's camera model) when
// it wins; then, still held and of known covariance, its propagation;
// result.yaml's `intrinsics:` in out->result. *check gets the test's
// sentence for the report (else the camera-model check of
// calibrate_noise.h). Returns the console lines, each ending in '\n'.
std::string SettleIntrinsics(const IntrinsicsPlan& plan, const Dataset& used,
                             RefineOptions* options, CalibrateOutput* out,
                             DistortionCheck* check);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_INTRINSICS_PLAN_H_
