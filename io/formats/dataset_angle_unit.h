// A dataset read with the other angle unit: the reading `handeye diagnose`
// tries when the file's angles (rotation vectors, joint readings) may be in
// degrees where the file says radians, or the reverse.
#ifndef HANDEYE_IO_FORMATS_DATASET_ANGLE_UNIT_H_
#define HANDEYE_IO_FORMATS_DATASET_ANGLE_UNIT_H_

#include <string>

#include "core/dataset.h"

namespace handeye {

struct OtherAngleUnitReading {
  // The file has angles its `units.angle` applies to: a `rotvec` or
  // `joints` key under `samples`. Quaternions and matrices keep no unit.
  bool applies = false;
  // The file's own unit: true when it says `units: {angle: deg}`.
  bool file_in_degrees = false;
  // The dataset read with the other unit (when applies and it reads).
  bool read = false;
  Dataset dataset;
  std::string note;  // why it did not read, when it did not
};

// Reads `path` again with `units.angle` swapped (rad <-> deg). Returns false
// with *error only when the file cannot be read at all.
bool ReadDatasetWithOtherAngleUnit(const std::string& path,
                                   OtherAngleUnitReading* out,
                                   std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_DATASET_ANGLE_UNIT_H_
