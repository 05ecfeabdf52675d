// The calibration pipeline that joins io/ and refine/: observations from
// the dataset (detection and PnP where needed), every closed form, the
// refinement and its covariance, and the result file's contents.
#ifndef HANDEYE_TOOLS_CALIB_PIPELINE_H_
#define HANDEYE_TOOLS_CALIB_PIPELINE_H_

#include <string>
#include <vector>

#include "core/closed_form.h"
#include "core/dataset.h"
#include "io/formats/report_data.h"
#include "io/formats/result_io.h"
#include "refine/refinement.h"

namespace handeye {

class ImageStore;  // io/vision/image_store.h

// What happened to one sample before the solvers saw it.
struct ViewRecord {
  std::string id;
  bool used = false;
  std::string reason;  // why it was set aside
  int corners = 0;
  bool detected = false;  // corners found in the image by this run
  Rigid3d base_from_flange;
  Rigid3d camera_from_target;
  double pnp_rms_px = 0.0;  // 0 when the sample gave camera_from_target
  int relabel_quarter_turns = 0;  // target labelling turned by this many 90°
};

// Fills in corners for samples that carry an image and no corners (target
// detection, in parallel on all cores; each image decoded once, each
// view's result in its own slot, so the outcome is that of a serial run).
// `dataset_path` anchors relative image paths. With `show_progress`, once
// detection has run for 2 s a line "detect: 40/200 views (3 s)" on stderr
// (tools/calib/progress.h). A sample whose image has no board keeps no corners and is
// reported in *records (used = false). Returns false with *error for an
// unreadable or corrupt image file (naming its path; the first such sample
// in the dataset's order) or a dataset whose
// images cannot be used (no target).
// With `keep`, the decoded images of the views detected are kept there by
// sample id (within its budget) for a later stage of the run.
// The camera's size must be that of every image (else false, naming the
// sample, both sizes). Images are decoded and detected at most
// ImagesWithinBudget(width, height) at a time.
bool DetectCorners(const std::string& dataset_path, Dataset* dataset,
                   std::vector<ViewRecord>* records, bool show_progress,
                   std::string* error, ImageStore* keep = nullptr);

// How many images of width x height fit kImageMemoryBudgetBytes at
// kImageBytesPerPixel (core/limits.h): at least 1.
unsigned ImagesWithinBudget(int width, int height);

// Intrinsics calibrated by this run from the dataset's own views (io/
// intrinsics.h), for a dataset that gives none.
struct IntrinsicsCalibration {
  bool performed = false;
  double rms_px = 0;
  std::vector<IntrinsicUncertainty> parameters;
};

// When dataset->camera has no intrinsics, calibrates them from the corners
// of the samples (those DetectCorners found, or the file's) and sets
// dataset->camera; *out says what was done. Returns true without doing
// anything when the camera has intrinsics. Fails (false, *error: the data
// cannot determine the intrinsics, exit code 3) with too few views with
// corners, a non-planar target or no image size.
bool CalibrateIntrinsicsIfMissing(Dataset* dataset,
                                  const std::vector<ViewRecord>& records,
                                  IntrinsicsCalibration* out,
                                  std::string* error);

// The robot pose and the target pose of every sample (PnP on the corners
// when the sample has no camera_from_target). Samples that cannot give both
// are set aside with the reason; a PnP residual far above the others (over
// 5x the median and over 1 px) sets a view aside too.
void ComputeViewPoses(const Dataset& dataset, std::vector<ViewRecord>* records);

// For targets whose corner layout is symmetric (a chessboard or circle grid
// seen half-turned from one view to the next), relabels the corners of the
// views whose labelling disagrees with the robot motion
// (core/target_symmetry.h DecideTargetLabels), updating their corners in
// `dataset` and their camera_from_target in `records`, and notes it in the
// record. A view is relabelled only when the turn makes it agree with the
// others (its motion-angle residual falls to kRelabelToleranceRad); the
// others keep their labels. Sets *relabelled to the number of views
// relabelled. Returns false, changing nothing, with *error set (one line;
// exit code 2) when more than a third of the views disagree: a wrong robot
// model or inverted poses are then the likelier cause.
bool UnifyTargetLabels(Dataset* dataset, std::vector<ViewRecord>* records,
                       int* relabelled, std::string* error);
// As above, for callers that go on regardless: returns the number of views
// relabelled (0 when refused).
int UnifyTargetLabels(Dataset* dataset, std::vector<ViewRecord>* records);

// One camera's observations, the four steps above in order: DetectCorners,
// CalibrateIntrinsicsIfMissing, ComputeViewPoses, UnifyTargetLabels. False
// with *error and *undetermined (true: the data cannot determine the
// intrinsics, exit code 3; false: unusable input, exit code 2).
bool PrepareCameraViews(const std::string& dataset_path, bool show_progress,
                        ImageStore* keep, Dataset* dataset,
                        std::vector<ViewRecord>* records,
                        IntrinsicsCalibration* intrinsics, int* relabelled,
                        bool* undetermined, std::string* error);

struct ClosedFormRun {
  ClosedFormMethod method = ClosedFormMethod::kDqTwoStep;
  bool ok = false;
  Rigid3d robot_side;
  Rigid3d world_side;
  ClosedFormSummary summary;
};

// Every closed form on the used views. The first entry is `chosen`.
std::vector<ClosedFormRun> RunClosedForms(Setup setup,
                                          const std::vector<ViewRecord>& records,
                                          ClosedFormMethod chosen);

// When fewer than 3 views are usable (a closed form needs 3): the counts
// and the reason the first view set aside gave, so that the message names
// the cause (a target not found, ...) rather than what the closed form
// makes of the views left; "" otherwise.
std::string TooFewViewsMessage(const std::vector<ViewRecord>& records);

// Per-corner Euclidean reprojection RMS (pixels) of the samples' corners
// through the chain robot pose -> (robot_side, world_side) -> camera, and
// per sample (indexed as dataset.samples; 0 for samples without corners).
double ChainReprojectionRms(const Dataset& dataset, const Rigid3d& robot_side,
                            const Rigid3d& world_side,
                            std::vector<double>* per_sample);

// The dataset restricted to the used views.
Dataset UsedSamples(const Dataset& dataset,
                    const std::vector<ViewRecord>& records);

// Converts a closed-form run for the result file.
ClosedFormSolution ToSolution(const ClosedFormRun& run);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_PIPELINE_H_
