// The pipeline behind `handeye calibrate` as one function: detection (when
// needed), intrinsics (when missing), PnP, every closed form, the
// refinement and its covariance, the result file's contents and the QA
// report's data. No printing: what happened comes back as lines that the
// command prints, and a status that it maps to its exit code.
#ifndef HANDEYE_TOOLS_CALIB_CALIBRATE_H_
#define HANDEYE_TOOLS_CALIB_CALIBRATE_H_

#include <string>
#include <vector>

#include "core/closed_form.h"
#include "core/dataset.h"
#include "io/formats/result_io.h"
#include "refine/refinement.h"
#include "tools/calib/pipeline.h"
#include "tools/calib/qa_verdict.h"
#include "tools/calib/report_builder.h"

namespace handeye {

struct CalibrateOptions {
  // The dataset file: anchors relative image paths, gives the result's
  // `dataset` and its sha256. Empty for a dataset made in memory (the
  // result then names it "builtin:simulated").
  std::string dataset_path;
  // How the console and the report name a dataset without a path.
  std::string source_description = "in-memory dataset";
  // The closed form that seeds the refinement (all five are run).
  ClosedFormMethod method = ClosedFormMethod::kDqTwoStep;
  bool refine = true;
  // Loss, loss scale, refine_robot, refine_intrinsics, the joint and pose
  // correction priors (SI: radians, metres).
  RefineOptions refine_options;
  // Intrinsics calibrated from the dataset's own views (by this run, or by
  // `handeye detect`: camera.calibrated_from) are refined jointly with the
  // two unknowns even when refine_options.refine_intrinsics is false (the
  // identifiability check fixes what the views cannot separate). False:
  // refine_options.refine_intrinsics alone decides.
  bool refine_intrinsics_from_views = true;
  QaLimits qa;
  bool leave_one_out = true;
  LeaveOneOutProgress leave_one_out_progress;  // may be empty
  // Passed to DetectCorners (tools/calib/pipeline.h).
  bool show_detection_progress = false;
  // When set, detection keeps the images it decoded there (e.g. for
  // WriteOverlays, tools/calib/calibrate_outputs.h). Not owned.
  ImageStore* keep_images = nullptr;

  // False with one line naming the option when it is unusable.
  bool IsValid(std::string* error) const;
};

enum class CalibrateStatus {
  kOk,
  kBadInput,      // unusable input or options (exit code 2)
  kUndetermined,  // the data cannot determine the answer (exit code 3)
  kFailed,        // anything else (exit code 1)
};

struct CalibrateOutput {
  CalibrateStatus status = CalibrateStatus::kFailed;
  // What happened, one entry a console line (no newline): views used and
  // set aside, the method table, the refinement, the covariance, the
  // summary and the QA verdict. Filled up to the failure when it fails.
  std::vector<std::string> lines;
  // The dataset after detection and relabelling, and what happened to each
  // of its samples.
  Dataset dataset;
  std::vector<ViewRecord> records;
  IntrinsicsCalibration intrinsics;
  std::vector<ClosedFormRun> runs;  // the chosen method first
  bool refined = false;             // refine_result and summary are set
  RefineResult refine_result;
  RefineSummary refine_summary;
  // result.yaml, with its `report:` section (the ReportData).
  CalibrationResult result;
  // Non-empty when a plausibility check (tools/calib/plausibility.h) of
  // the QA verdict failed: the fix the diagnosis names (the command then
  // exits with code 3 after writing the files).
  std::string conventions_fix;
};

// Runs the pipeline on `dataset`. Returns false with *error (one line) and
// out->status saying why; true with out->status kOk. The QA verdict is in
// out->result.report->qa either way it went.
bool Calibrate(const CalibrateOptions& options, const Dataset& dataset,
               CalibrateOutput* out, std::string* error);

// The result's record of its input: the dataset's path ("builtin:simulated"
// without one) and, for a file, its SHA-256.
void RecordDatasetSource(const CalibrateOptions& options,
                         CalibrationResult* result);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_CALIBRATE_H_
