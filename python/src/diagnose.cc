// handeye.diagnose(): `handeye diagnose` on a Dataset (tools/calib/diagnose.h),
// returned as plain Python values: the ranked interpretations with their
// residuals (degrees, millimetres), the rank of the file as given, the fix
// sentence and the text diagnose.yaml would hold.
#include <cmath>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "io/formats/diagnose_io.h"
#include "python/src/convert.h"
#include "python/src/pipeline.h"
#include "tools/calib/diagnose.h"

namespace handeye {
namespace python {

namespace {

py::dict InterpretationDict(const Interpretation& i) {
  py::dict out;
  out["robot_poses"] = i.robot_inverted ? "inverted" : "as_given";
  out["camera_poses"] = i.camera_inverted ? "inverted" : "as_given";
  out["setup"] = SetupName(i.setup);
  out["robot_length_scale"] = i.robot_length_scale;
  out["camera_length_scale"] = i.camera_length_scale;
  out["angle_unit"] = i.angles_other_unit ? "deg_as_rad" : "as_given";
  return out;
}

py::dict FitDict(const InterpretationFit& fit, const Diagnosis& diagnosis) {
  py::dict out = InterpretationDict(fit.interpretation);
  out["rotation_residual_deg"] = fit.rotation_rms * 180.0 / M_PI;
  out["translation_residual_mm"] = fit.translation_rms * 1e3;
  out["consistent"] = fit.consistent;
  out["plausible"] = fit.implausible.empty();
  py::list equivalent;
  for (int k : fit.equivalent) {
    equivalent.append(
        InterpretationDict(diagnosis.ranked[k].interpretation));
  }
  out["equivalent"] = equivalent;
  return out;
}

py::dict Diagnose(const PyDataset& d) {
  DiagnoseOptions options;
  options.dataset_path = d.path;
  DatasetDiagnosis diagnosis;
  std::string error;
  bool undetermined = false;
  bool ok = false;
  {
    py::gil_scoped_release release;
    ok = DiagnoseDataset(options, d.dataset, &diagnosis, &error,
                         &undetermined);
  }
  if (!ok) throw Error("diagnose: " + error);
  DiagnoseFile& file = diagnosis.file;
  if (file.dataset_path.empty()) file.dataset_path = d.description;
  py::list ranked;
  for (const InterpretationFit& fit : file.diagnosis.ranked) {
    ranked.append(FitDict(fit, file.diagnosis));
  }
  py::dict out;
  out["interpretations"] = ranked;
  out["as_given_rank"] = file.diagnosis.as_given_index + 1;
  out["fix"] = file.fix;
  out["views"] = file.views;
  out["notes"] = file.notes;
  out["yaml"] = DiagnoseToYaml(file);
  return out;
}

}  // namespace

void DefineDiagnose(py::module_& m) {
  m.def("_diagnose", &Diagnose, py::arg("dataset"));
}

}  // namespace python
}  // namespace handeye
