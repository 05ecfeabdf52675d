// Candidate robot poses for `handeye plan` (io/formats/FORMATS.md,
// "Planning: plan.yaml"): a file in the dataset format (`handeye-dataset/1`,
// YAML or JSON) whose samples carry only robot data, `base_from_flange` or
// `joints`, with ids. `setup`, `camera`, `target` and observations may be
// absent (the calibrated dataset has them); `units` applies as in a
// dataset, and a `robot` here is used for the joints (else the dataset's).
#ifndef HANDEYE_IO_FORMATS_CANDIDATES_IO_H_
#define HANDEYE_IO_FORMATS_CANDIDATES_IO_H_

#include <optional>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/kinematics.h"

namespace handeye {

struct CandidatePoses {
  std::optional<Setup> setup;       // when the file names one
  std::optional<RobotModel> robot;  // when the file gives one
  // id and base_from_flange or joints (SI); nothing else.
  std::vector<Sample> samples;
};

// Reads `path`. `robot` (may be null) is the dataset's model, used for the
// joint count when the file has no `robot`. Returns false with *error (one
// line: file, line, sample id, key) for an unreadable file, a syntax error,
// a missing or wrong `format`, no samples, a sample without an id or
// without robot data, a duplicate id, joints without any robot model or of
// the wrong length. Keys a candidate does not use (image, corners,
// camera_from_target, camera, target, ground_truth, unknown keys) are
// ignored with a warning (may be null).
bool ReadCandidates(const std::string& path, const RobotModel* robot,
                    CandidatePoses* candidates,
                    std::vector<std::string>* warnings, std::string* error);

// As ReadCandidates, on the text of a file named `path` in messages.
bool ParseCandidates(const std::string& text, const std::string& path,
                     const RobotModel* robot, CandidatePoses* candidates,
                     std::vector<std::string>* warnings, std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_CANDIDATES_IO_H_
