// diagnose.yaml (`handeye-diagnose/1`, /work/shared/design formats.md
// "Third round"): the interpretations of a dataset ranked by how well the
// data fit them (core/diagnosis.h), the rank of the file as given, and the
// fix in the file's terms. Residuals in degrees and millimetres; a scale is
// what the file's lengths must be multiplied by.
#ifndef HANDEYE_IO_FORMATS_DIAGNOSE_IO_H_
#define HANDEYE_IO_FORMATS_DIAGNOSE_IO_H_

#include <string>
#include <vector>

#include "core/diagnosis.h"

namespace handeye {

inline constexpr char kDiagnoseFormat[] = "handeye-diagnose/1";

struct DiagnoseFile {
  std::string dataset_path;
  std::string dataset_sha256;
  Setup declared_setup = Setup::kEyeInHand;
  // A camera rig: the camera diagnosed; "" for one camera.
  std::string camera;
  int views = 0;
  Diagnosis diagnosis;
  std::string fix;
  std::vector<std::string> notes;  // what was not tried and why
};

// One interpretation as a YAML flow mapping of its keys
// ({robot_poses: as_given, camera_poses: ..., setup: ...,
// robot_length_scale: 1, camera_length_scale: 1, angle_unit: as_given}).
std::string InterpretationFlow(const Interpretation& interpretation);

// The text of diagnose.yaml.
std::string DiagnoseToYaml(const DiagnoseFile& file);

// Writes it to `path` atomically (io/formats/atomic_file.h).
bool WriteDiagnose(const DiagnoseFile& file, const std::string& path,
                   std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_DIAGNOSE_IO_H_
