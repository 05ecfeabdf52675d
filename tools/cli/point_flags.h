// The working-point flags of calibrate and verify (--point_mm, repeatable,
// and --points=FILE) and calibrate's --prior.
#ifndef HANDEYE_TOOLS_CLI_POINT_FLAGS_H_
#define HANDEYE_TOOLS_CLI_POINT_FLAGS_H_

#include <string>
#include <vector>

#include "core/dataset.h"
#include "io/formats/working_point_io.h"
#include "tools/calib/calibrate.h"

namespace handeye {

// The points of --points (the file's, first) and every --point_mm. False
// with one line naming the flag or file.
bool WorkingPointSpecsFromFlags(std::vector<WorkingPointSpec>* specs,
                                std::string* error);

// --prior (empty when not given).
const std::string& PriorFlag();

// calibrate --prior=R: R read, checked against `dataset` (same setup, one
// camera, the same camera: tools/calib/stored_calibration.h) and made the
// refinement's prior; *sha256 its digest. True without doing anything
// when --prior is not given; false with one line (exit code 2).
bool ApplyPriorFlag(Dataset* dataset, CalibrateOptions* options,
                    std::string* sha256, std::string* error);

// After Calibrate: the result's `updated_from` (with --prior) and `points`
// (with --point_mm / --points, at the answer and its covariance), and
// their console lines. False with one line (exit code 2: a point's sample
// is not in the dataset; 3: the answer has no covariance).
bool AddPriorAndPoints(const std::string& prior_sha256, CalibrateOutput* out,
                       int* exit_code, std::string* error);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CLI_POINT_FLAGS_H_
