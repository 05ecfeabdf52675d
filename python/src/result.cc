// calibrate(dataset, options) and its Result.
#include <memory>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "io/formats/result_io.h"
#include "python/src/convert.h"
#include "python/src/pipeline.h"
#include "tools/calib/calibrate.h"
#include "tools/calib/calibrate_settings.h"
#include "tools/calib/result_files.h"

namespace handeye {
namespace python {

namespace {

// What calibrate() returns: the run's whole output.
struct PyResult {
  std::shared_ptr<const CalibrateOutput> out;
  const CalibrationResult& result() const { return out->result; }
};

// The keyword options of calibrate(): the command line's flag names.
CalibrateSettings SettingsFromOptions(const py::dict& options) {
  CalibrateSettings s;
  const struct {
    const char* name;
    double* value;
  } numbers[] = {
      {"loss_scale_px", &s.loss_scale_px},
      {"joint_sigma_deg", &s.joint_sigma_deg},
      {"pose_sigma_deg", &s.pose_sigma_deg},
      {"pose_sigma_mm", &s.pose_sigma_mm},
      {"pose_loss_scale_deg", &s.pose_loss_scale_deg},
      {"pose_loss_scale_mm", &s.pose_loss_scale_mm},
      {"qa_max_rms_px", &s.qa_max_rms_px},
      {"qa_max_rotation_std_deg", &s.qa_max_rotation_std_deg},
      {"qa_max_translation_std_mm", &s.qa_max_translation_std_mm},
      {"qa_min_sigma_ratio", &s.qa_min_sigma_ratio},
      {"qa_max_pose_rotation_deg", &s.qa_max_pose_rotation_deg},
      {"qa_max_pose_translation_mm", &s.qa_max_pose_translation_mm},
      {"qa_max_robot_rotation_deg", &s.qa_max_robot_rotation_deg},
      {"qa_max_robot_translation_mm", &s.qa_max_robot_translation_mm},
      {"qa_max_robot_joint_deg", &s.qa_max_robot_joint_deg},
      {"qa_max_robot_deg", &s.qa_max_robot_deg},
      {"qa_max_robot_mm", &s.qa_max_robot_mm}};
  const struct {
    const char* name;
    bool* value;
  } flags[] = {{"refine", &s.refine},
               {"refine_robot", &s.refine_robot},
               {"refine_intrinsics", &s.refine_intrinsics},
               {"loo", &s.loo}};
  const struct {
    const char* name;
    std::string* value;
  } strings[] = {{"method", &s.method},
                 {"loss", &s.loss},
                 {"robot_noise", &s.robot_noise}};
  for (const auto& item : options) {
    const std::string key = py::str(item.first);
    const py::handle value = item.second;
    const std::string what = "option " + key;
    bool known = false;
    for (const auto& n : numbers) {
      if (key != n.name) continue;
      known = true;
      if (py::isinstance<py::bool_>(value) ||
          !(py::isinstance<py::int_>(value) ||
            py::isinstance<py::float_>(value))) {
        throw Error(what + ": expected a number");
      }
      *n.value = value.cast<double>();
    }
    for (const auto& f : flags) {
      if (key != f.name) continue;
      known = true;
      if (!py::isinstance<py::bool_>(value)) {
        throw Error(what + ": expected True or False");
      }
      *f.value = value.cast<bool>();
      if (key == "refine_intrinsics") s.refine_intrinsics_given = true;
    }
    for (const auto& t : strings) {
      if (key != t.name) continue;
      known = true;
      if (!py::isinstance<py::str>(value)) {
        throw Error(what + ": expected a string");
      }
      *t.value = value.cast<std::string>();
    }
    if (!known) {
      throw Error("calibrate: unknown option '" + key +
                  "' (the options are handeye calibrate's flags: method, "
                  "refine, refine_robot, refine_intrinsics, loss, "
                  "loss_scale_px, robot_noise, joint_sigma_deg, "
                  "pose_sigma_deg, pose_sigma_mm, pose_loss_scale_deg, "
                  "pose_loss_scale_mm, loo, qa_max_*, qa_min_sigma_ratio)");
    }
  }
  return s;
}

PyResult Calibrate(const PyDataset& dataset, const py::dict& options) {
  CalibrateOptions calibrate;
  std::string error;
  OptionStyle style;
  style.one = "option ";
  style.several = "options ";
  style.dash = "";
  if (!CalibrateOptionsFromSettings(SettingsFromOptions(options), style,
                                    &calibrate, &error)) {
    throw Error(error);
  }
  calibrate.dataset_path = dataset.path;
  calibrate.source_description = dataset.description;
  auto out = std::make_shared<CalibrateOutput>();
  bool ok = false;
  {
    py::gil_scoped_release release;
    ok = handeye::Calibrate(calibrate, dataset.dataset, out.get(), &error);
  }
  if (!ok) throw Error(error);
  return PyResult{out};
}

py::object Covariance(const PyResult& r) {
  if (!r.result().uncertainty.has_value()) return py::none();
  return ToArray(r.result().uncertainty->covariance);
}

py::object Labels(const PyResult& r) {
  if (!r.result().uncertainty.has_value()) return py::none();
  return py::cast(r.result().uncertainty->covariance_labels);
}

py::object Std(const PyResult& r) {
  if (!r.result().uncertainty.has_value()) return py::none();
  const Eigen::VectorXd std =
      r.result().uncertainty->covariance.diagonal().cwiseSqrt();
  py::array_t<double> out(std.size());
  for (Eigen::Index i = 0; i < std.size(); ++i) out.mutable_at(i) = std[i];
  return out;
}

py::list Parameters(const PyResult& r) {
  py::list out;
  if (!r.result().uncertainty.has_value()) return out;
  for (const ResultParameter& p : r.result().uncertainty->parameters) {
    py::dict d;
    d["name"] = p.name;
    d["value"] = p.value;
    d["std"] = p.stddev;
    d["unit"] = p.unit;
    d["jackknife_std"] = p.jackknife_std.has_value()
                             ? py::object(py::float_(*p.jackknife_std))
                             : py::none();
    out.append(d);
  }
  return out;
}

py::object Noise(const PyResult& r) {
  if (!r.result().noise.has_value()) return py::none();
  const NoiseModelInfo& n = *r.result().noise;
  py::dict out;
  out["model"] = n.model;
  out["chosen_by"] = n.chosen_by;
  py::list components;
  for (const ResultNoiseComponent& c : n.components) {
    py::dict d;
    d["name"] = c.name;
    d["sigma"] = c.sigma;
    d["std"] = c.stddev;
    d["unit"] = c.unit;
    d["estimated"] = c.estimated;
    components.append(d);
  }
  out["components"] = components;
  return out;
}

py::object Qa(const PyResult& r) {
  if (!r.result().report.has_value()) return py::none();
  const QaVerdict& qa = r.result().report->qa;
  py::dict out;
  out["pass"] = qa.pass;
  out["summary"] = qa.summary;
  py::list checks;
  for (const QaCheck& c : qa.checks) {
    py::dict d;
    d["name"] = c.name;
    d["value"] = c.value;
    d["limit"] = c.limit;
    d["unit"] = c.unit;
    d["pass"] = c.pass;
    d["applies"] = c.applies;
    d["note"] = c.note;
    checks.append(d);
  }
  out["checks"] = checks;
  return out;
}

// Views set aside before the solvers, views and corners the refinement
// rejected, each with its reason.
py::list Rejected(const PyResult& r) {
  py::list out;
  for (const ViewRecord& v : r.out->records) {
    if (v.used) continue;
    py::dict d;
    d["kind"] = "set_aside";
    d["sample"] = v.id;
    d["reason"] = v.reason;
    out.append(d);
  }
  if (!r.out->refined) return out;
  for (const RejectedView& v : r.out->refine_summary.rejected_views) {
    py::dict d;
    d["kind"] = "view";
    d["sample"] = v.sample_id;
    d["reason"] = v.reason;
    out.append(d);
  }
  for (const RejectedCorner& c : r.out->refine_summary.rejected_corners) {
    py::dict d;
    d["kind"] = "corner";
    d["sample"] = c.sample_id;
    d["corner"] = c.corner_id;
    d["residual_px"] = c.residual_px;
    d["reason"] = c.reason;
    out.append(d);
  }
  return out;
}

py::list ClosedForms(const PyResult& r) {
  py::list out;
  const CalibrationResult& res = r.result();
  std::vector<const ClosedFormSolution*> all = {&res.closed_form};
  for (const ClosedFormSolution& a : res.alternatives) all.push_back(&a);
  for (const ClosedFormSolution* s : all) {
    py::dict d;
    d["method"] = s->method;
    d["status"] = s->diagnostics.status;
    d["message"] = s->diagnostics.message;
    d[RobotSideName(res.setup)] = ToArray4x4(s->robot_side);
    d[WorldSideName(res.setup)] = ToArray4x4(s->world_side);
    out.append(d);
  }
  return out;
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

py::tuple Save(const PyResult& r, const std::string& dir) {
  std::string result_path, html_path, error;
  bool ok = false;
  {
    py::gil_scoped_release release;
    ok = WriteResultFiles(r.result(), dir, &result_path, &html_path, &error);
  }
  if (!ok) throw Error(error);
  return py::make_tuple(result_path, html_path);
}

// The answer under one of its frame names, or AttributeError when the
// setup has no such frame.
py::object Named(const PyResult& r, const char* name) {
  const Setup setup = r.result().setup;
  if (std::string(RobotSideName(setup)) == name) {
    return ToArray4x4(r.result().RobotSide());
  }
  if (std::string(WorldSideName(setup)) == name) {
    return ToArray4x4(r.result().WorldSide());
  }
  throw py::attribute_error(std::string("a ") + SetupName(setup) +
                            " result has no " + name + " (it has " +
                            RobotSideName(setup) + " and " +
                            WorldSideName(setup) + ")");
}

}  // namespace

void DefineCalibrate(py::module_& m) {
  py::class_<PyResult> result(m, "Result");
  result.def_property_readonly(
      "setup", [](const PyResult& r) { return SetupName(r.result().setup); });
  for (const char* name : {"flange_from_camera", "base_from_target",
                           "flange_from_target", "base_from_camera"}) {
    result.def_property_readonly(
        name, [name](const PyResult& r) { return Named(r, name); });
  }
  result
      .def_property_readonly("refined",
                             [](const PyResult& r) { return r.out->refined; })
      .def_property_readonly("covariance", &Covariance)
      .def_property_readonly("labels", &Labels)
      .def_property_readonly("std", &Std)
      .def_property_readonly("parameters", &Parameters)
      .def_property_readonly("noise", &Noise)
      .def_property_readonly("qa", &Qa)
      .def_property_readonly("rejected", &Rejected)
      .def_property_readonly("closed_forms", &ClosedForms)
      .def_property_readonly(
          "rms_px", [](const PyResult& r) { return r.result().residuals.rms_px; })
      .def_property_readonly("sigma_px",
                             [](const PyResult& r) {
                               return r.result().uncertainty.has_value()
                                          ? r.result().uncertainty->sigma_px
                                          : 0.0;
                             })
      .def("summary", [](const PyResult& r) { return Joined(r.out->lines); })
      .def("yaml", [](const PyResult& r) { return ResultToYaml(r.result()); })
      .def("save", &Save, py::arg("dir"));
  m.def("_calibrate", &Calibrate, py::arg("dataset"), py::arg("options"));
}

}  // namespace python
}  // namespace handeye
