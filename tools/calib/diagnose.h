// `handeye diagnose` as a library: the dataset's robot and camera poses (PnP
// on the corners where the samples give images or corners, as calibrate
// obtains them: tools/calib/pipeline.h), the closed form under every
// interpretation of its conventions (core/diagnosis.h), and the fix in the
// file's terms. A camera rig is diagnosed on its first camera (the
// convention mistakes of a file are shared by its cameras). No printing.
#ifndef HANDEYE_TOOLS_CALIB_DIAGNOSE_H_
#define HANDEYE_TOOLS_CALIB_DIAGNOSE_H_

#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/diagnosis.h"
#include "io/formats/diagnose_io.h"
#include "tools/calib/pipeline.h"

namespace handeye {

struct DiagnoseOptions {
  // The dataset file: anchors images, and is read again with the other
  // angle unit. Empty for a dataset made in memory (no angle reading).
  std::string dataset_path;
  bool show_progress = false;
  DiagnosisOptions fit;
};

// What DiagnoseDataset found: the file diagnose.yaml holds, plus what the
// console needs.
struct DatasetDiagnosis {
  DiagnoseFile file;
  bool images = false;  // camera poses from PnP on the corners
  bool joints = false;  // robot poses from the joints
};

// Prepares the views (detection, intrinsics when missing, PnP) and
// diagnoses them. False with *error and *undetermined (as
// PrepareCameraViews) when the views cannot be prepared, or fewer than 3
// views have both poses (undetermined).
bool DiagnoseDataset(const DiagnoseOptions& options, const Dataset& dataset,
                     DatasetDiagnosis* out, std::string* error,
                     bool* undetermined);

// The diagnosis of views already prepared (`dataset` after detection,
// `records` from ComputeViewPoses), e.g. by calibrate.
DatasetDiagnosis DiagnoseViews(const DiagnoseOptions& options,
                               const Dataset& dataset,
                               const std::vector<ViewRecord>& records);

// The best interpretation's changes in the file's terms, e.g. "the robot
// poses are flange_from_base: give base_from_flange (...)"; "" for as
// given. `images`: the camera lengths are the target's size.
std::string ChangesSentence(const Interpretation& interpretation,
                            Setup declared, bool images, bool joints);

// One sentence: the fix (the best interpretation's changes, and an
// equivalent one the data cannot tell apart), "none: ..." when the file
// fits as given, or that no interpretation fits and the likely causes.
std::string FixSentence(const Diagnosis& diagnosis, Setup declared,
                        bool images, bool joints);

// `dataset` (read with the interpretation's angle unit) with the
// interpretation's pose directions, setup and length scales applied: robot
// poses inverted and scaled, or the robot model's lengths scaled for
// joints; camera_from_target inverted and scaled, or the target's size
// scaled for corners.
Dataset ApplyInterpretationToDataset(const Dataset& dataset,
                                     const Interpretation& interpretation);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_DIAGNOSE_H_
