// dataset.yaml in and out (io/formats/FORMATS.md, `handeye-dataset/1`).
//
// Reading accepts YAML and JSON, every pose encoding (matrix, t + q_wxyz,
// t + q_xyzw, t + rotvec) and the file's `units` (m | mm, rad | deg; applied
// to every length and angle: pose translations, rotation vectors, joints, DH
// a/d/alpha/theta, board square/marker, target points), and returns the
// dataset in SI units (core/dataset.h). Writing produces SI (units m/rad),
// poses as {t, q_wxyz}, numbers that read back exactly.
//
// Input errors are one line a user can act on:
//   <file>:<line>: sample "003": key 'joints': expected 6 values (robot has
//   6 joints), got 5
// The table of every refusal is in README.md ("Bad input").
#ifndef HANDEYE_IO_FORMATS_DATASET_IO_H_
#define HANDEYE_IO_FORMATS_DATASET_IO_H_

#include <string>
#include <vector>

#include "core/dataset.h"

namespace handeye {

inline constexpr char kDatasetFormat[] = "handeye-dataset/1";

// How far (pixels) a corner may lie outside the image [-0.5, size - 0.5]
// and still be read, with a warning; further out it is refused.
inline constexpr double kCornerMarginPx = 2.0;

// Reads and validates `path`. Returns false with *error set (one line,
// naming the file, the line, the sample id and the key) at the first fatal
// problem: an unreadable file, a YAML syntax error, a missing or unsupported
// `format`, an unknown setup, unit, camera model or target type, a pose that
// is not a rigid transform, a duplicate or missing sample id, joints of the
// wrong length or without a robot, a sample without a robot pose, a missing
// image (relative to the directory of `path`) when it is the sample's only
// observation, a corner id outside the board, a corner more than
// kCornerMarginPx outside the image, corners without a camera and target, a
// non-finite number. *dataset is then unspecified.
// Non-fatal findings (unknown keys, re-orthonormalised rotations, a
// non-unit quaternion, a missing image next to corners, a corner outside the
// image by at most kCornerMarginPx) are appended to *warnings (may be null),
// each naming file:line.
bool ReadDataset(const std::string& path,
                 Dataset* dataset,
                 std::vector<std::string>* warnings,
                 std::string* error);

// As ReadDataset, on the text of a file; `path` names it in messages and
// anchors relative image paths.
bool ParseDataset(const std::string& text,
                  const std::string& path,
                  Dataset* dataset,
                  std::vector<std::string>* warnings,
                  std::string* error);

// Writes `dataset` to `path` atomically (io/formats/atomic_file.h). Returns false
// with *error when the file cannot be written; an existing file is then
// left untouched.
bool WriteDataset(const Dataset& dataset,
                  const std::string& path,
                  std::string* error);

// The text WriteDataset writes.
std::string DatasetToYaml(const Dataset& dataset);

// A dataset's time offset for people: "37.02 ms +- 0.41 ms (method)".
std::string TimeOffsetText(const TimeOffset& offset);

// A path written in the dataset (an image), resolved against the directory
// of the dataset file; absolute paths are returned unchanged.
std::string ResolveDatasetPath(const std::string& dataset_path,
                               const std::string& relative);

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_DATASET_IO_H_
