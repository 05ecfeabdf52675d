#include "io/formats/diagnose_io.h"

#include "core/rotation.h"
#include "io/formats/atomic_file.h"
#include "io/formats/internal/yaml_writer.h"

namespace handeye {
namespace {

using internal::FormatNumber;
using internal::QuoteString;

std::string ScaleText(double scale) {
  return scale == 1000.0 ? "1000" : scale == 0.001 ? "0.001" : "1";
}

// The keys of one interpretation, without braces.
std::string InterpretationKeys(const Interpretation& in) {
  return std::string("robot_poses: ") +
         (in.robot_inverted ? "inverted" : "as_given") +
         ", camera_poses: " + (in.camera_inverted ? "inverted" : "as_given") +
         ", setup: " + SetupName(in.setup) +
         ", robot_length_scale: " + ScaleText(in.robot_length_scale) +
         ", camera_length_scale: " + ScaleText(in.camera_length_scale) +
         ", angle_unit: " + (in.angles_other_unit ? "deg_as_rad" : "as_given");
}

}  // namespace

std::string InterpretationFlow(const Interpretation& in) {
  return "{" + InterpretationKeys(in) + "}";
}

std::string DiagnoseToYaml(const DiagnoseFile& file) {
  internal::YamlWriter w;
  w.Comment(
      "handeye diagnose: the closed form A_i X = Y B_i under every "
      "interpretation of the file's\nconventions, best fit first "
      "(residuals: RMS over the views; a scale multiplies the file's "
      "lengths)");
  w.Field("format", QuoteString(kDiagnoseFormat));
  w.Field("dataset", "{path: " + QuoteString(file.dataset_path) +
                         ", sha256: " + QuoteString(file.dataset_sha256) +
                         "}");
  w.Field("declared_setup", SetupName(file.declared_setup));
  if (!file.camera.empty()) w.Field("camera", QuoteString(file.camera));
  w.Field("views", std::to_string(file.views));
  const Diagnosis& d = file.diagnosis;
  w.Field("noise_scale",
          "{rotation_deg: " + FormatNumber(d.rotation_noise * kRadToDeg) +
              ", relative_translation: " +
              FormatNumber(d.relative_translation_noise) + "}");
  w.Open("interpretations");
  for (size_t i = 0; i < d.ranked.size(); ++i) {
    const InterpretationFit& f = d.ranked[i];
    std::string row = "{rank: " + std::to_string(i + 1) + ", " +
                      InterpretationKeys(f.interpretation);
    if (f.solved) {
      row += ", rotation_residual_deg: " +
             FormatNumber(f.rotation_rms * kRadToDeg) +
             ", translation_residual_mm: " +
             FormatNumber(f.translation_rms * 1e3) +
             ", relative_translation: " +
             FormatNumber(f.relative_translation) +
             ", score: " + FormatNumber(f.score);
    } else {
      row += ", solved: false";
    }
    row += std::string(", consistent: ") + (f.consistent ? "true" : "false");
    if (!f.implausible.empty()) {
      row += ", implausible: " + QuoteString(f.implausible);
    }
    row += ", equivalent: [";
    for (size_t k = 0; k < f.equivalent.size(); ++k) {
      row += (k == 0 ? "" : ", ") +
             InterpretationFlow(d.ranked[f.equivalent[k]].interpretation);
    }
    w.Item(row + "]}");
  }
  w.Close();
  w.Field("as_given_rank", std::to_string(d.as_given_index + 1));
  w.Field("fix", QuoteString(file.fix));
  if (!file.notes.empty()) {
    w.Open("notes");
    for (const std::string& n : file.notes) w.Item(QuoteString(n));
    w.Close();
  }
  return w.Text();
}

bool WriteDiagnose(const DiagnoseFile& file, const std::string& path,
                   std::string* error) {
  return WriteFileAtomically(path, DiagnoseToYaml(file), error);
}

}  // namespace handeye
