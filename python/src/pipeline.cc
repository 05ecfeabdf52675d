#include "python/src/pipeline.h"

#include <cmath>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "core/kinematics.h"
#include "core/rig.h"
#include "core/sim/synthetic_scene.h"
#include "io/formats/dataset_io.h"
#include "python/src/convert.h"
#include "tools/calib/pipeline.h"

namespace handeye {
namespace python {

namespace {

PyDataset ReadDatasetFile(const std::string& path) {
  PyDataset out;
  std::string error;
  bool ok = false;
  {
    py::gil_scoped_release release;
    ok = ReadDataset(path, &out.dataset, &out.warnings, &error);
  }
  if (!ok) throw Error(error);
  out.path = path;
  out.description = path;
  return out;
}

// `text`: a dataset document (YAML or JSON) made in memory; `name` names it
// in messages and anchors relative image paths (its directory).
PyDataset ParseDatasetText(const std::string& text, const std::string& name) {
  PyDataset out;
  std::string error;
  if (!ParseDataset(text, name, &out.dataset, &out.warnings, &error)) {
    throw Error(error);
  }
  out.description = "in-memory dataset (" +
                    std::to_string(out.dataset.samples.size()) + " samples)";
  return out;
}

// A number keyword of simulate(): finite.
double Finite(double value, const char* name) {
  if (!std::isfinite(value)) {
    throw Error(std::string(name) + ": must be a finite number");
  }
  return value;
}

// handeye simulate's options (the command line's names and units).
PyDataset Simulate(const std::string& setup, int views, double pixel_noise,
                   uint64_t seed, const std::string& robot,
                   double joint_noise_deg, double pose_noise_deg,
                   double pose_noise_mm, bool distortion, double outliers,
                   double outlier_px, int bad_views) {
  SceneOptions options;
  if (!ParseSetup(setup, &options.setup)) {
    throw Error("setup: unknown setup '" + setup +
                "' (eye_in_hand | eye_to_hand)");
  }
  options.views = views;
  options.pixel_noise = Finite(pixel_noise, "pixel_noise");
  options.seed = seed;
  if (robot == "none") {
    options.use_joints = false;
    options.pose_noise_rotation =
        Finite(pose_noise_deg, "pose_noise_deg") * M_PI / 180.0;
    options.pose_noise_translation =
        Finite(pose_noise_mm, "pose_noise_mm") * 1e-3;
  } else if (!BuiltinRobot(robot, &options.robot)) {
    throw Error("robot: unknown robot model '" + robot +
                "' (paper | panda | positioner | scara | none)");
  }
  options.joint_noise =
      Finite(joint_noise_deg, "joint_noise_deg") * M_PI / 180.0;
  options.distortion = distortion;
  options.camera = DefaultSceneCamera(distortion);
  options.outlier_fraction = Finite(outliers, "outliers");
  options.outlier_px = Finite(outlier_px, "outlier_px");
  options.bad_views = bad_views;
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  PyDataset out;
  bool ok = false;
  {
    py::gil_scoped_release release;
    ok = SynthesizeScene(options, &out.dataset, nullptr, &error);
  }
  if (!ok) throw Error(error);
  out.description = "built-in simulated dataset (seed " +
                    std::to_string(seed) + ", " + std::to_string(views) +
                    " views, " + SetupName(options.setup) + ")";
  return out;
}

// Corners from the images (all cores) and the intrinsics from the views
// when the camera has none, as `handeye detect` does; a new dataset.
PyDataset Detect(const PyDataset& in) {
  if (IsRig(in.dataset)) {
    throw Error("detect: a camera rig is detected by `handeye detect` (the "
                "Python module detects one camera's dataset)");
  }
  PyDataset out = in;
  out.warnings.clear();
  std::vector<ViewRecord> records;
  std::string error;
  bool ok = false;
  IntrinsicsCalibration intrinsics;
  std::string message;
  {
    py::gil_scoped_release release;
    ok = DetectCorners(in.path, &out.dataset, &records, false, &error);
    // As `handeye detect`: the dataset is kept without intrinsics (and
    // says why) when the views cannot give them.
    if (ok && !CalibrateIntrinsicsIfMissing(&out.dataset, records,
                                            &intrinsics, &message)) {
      out.warnings.push_back("intrinsics not calibrated: " + message);
    }
  }
  if (!ok) throw Error(error);
  for (const ViewRecord& r : records) {
    if (!r.reason.empty()) {
      out.warnings.push_back("no target in \"" + r.id + "\": " + r.reason);
    }
  }
  return out;
}

py::object PoseOrNone(const std::optional<Rigid3d>& pose) {
  if (!pose.has_value()) return py::none();
  return ToArray4x4(*pose);
}

py::list BaseFromFlange(const PyDataset& d) {
  py::list out;
  for (const Sample& s : d.dataset.samples) {
    Rigid3d pose;
    if (SampleBaseFromFlange(d.dataset, s, &pose)) {
      out.append(ToArray4x4(pose));
    } else {
      out.append(py::none());
    }
  }
  return out;
}

py::list Corners(const PyDataset& d) {
  py::list out;
  for (const Sample& s : d.dataset.samples) {
    Eigen::MatrixXd m(s.corners.size(), 3);
    for (size_t i = 0; i < s.corners.size(); ++i) {
      m.row(i) << s.corners[i].id, s.corners[i].uv.x(), s.corners[i].uv.y();
    }
    out.append(ToArray(m));
  }
  return out;
}

py::object GroundTruth(const PyDataset& d) {
  if (!d.dataset.ground_truth.has_value()) return py::none();
  const handeye::GroundTruth& truth = *d.dataset.ground_truth;
  py::dict out;
  out[RobotSideName(d.dataset.setup)] = ToArray4x4(truth.robot_side);
  out[WorldSideName(d.dataset.setup)] = ToArray4x4(truth.world_side);
  if (truth.pixel_noise.has_value()) out["pixel_noise"] = *truth.pixel_noise;
  return out;
}

void Save(const PyDataset& d, const std::string& path) {
  std::string error;
  if (!WriteDataset(d.dataset, path, &error)) throw Error(error);
}

}  // namespace

void DefineDatasets(py::module_& m) {
  py::class_<PyDataset>(m, "_Dataset")
      .def_property_readonly(
          "setup", [](const PyDataset& d) { return SetupName(d.dataset.setup); })
      .def_property_readonly("path", [](const PyDataset& d) { return d.path; })
      .def_property_readonly("description",
                             [](const PyDataset& d) { return d.description; })
      .def_property_readonly("warnings",
                             [](const PyDataset& d) { return d.warnings; })
      .def_property_readonly("ids",
                             [](const PyDataset& d) {
                               std::vector<std::string> ids;
                               for (const Sample& s : d.dataset.samples) {
                                 ids.push_back(s.id);
                               }
                               return ids;
                             })
      .def_property_readonly("is_rig",
                             [](const PyDataset& d) { return IsRig(d.dataset); })
      .def_property_readonly("base_from_flange", &BaseFromFlange)
      .def_property_readonly("corners", &Corners)
      .def_property_readonly("camera_from_target",
                             [](const PyDataset& d) {
                               py::list out;
                               for (const Sample& s : d.dataset.samples) {
                                 out.append(PoseOrNone(s.camera_from_target));
                               }
                               return out;
                             })
      .def_property_readonly("ground_truth", &GroundTruth)
      .def("__len__",
           [](const PyDataset& d) { return d.dataset.samples.size(); })
      .def("yaml", [](const PyDataset& d) { return DatasetToYaml(d.dataset); })
      .def("save", &Save, py::arg("path"));
  m.def("_read_dataset", &ReadDatasetFile, py::arg("path"));
  m.def("_parse_dataset", &ParseDatasetText, py::arg("text"),
        py::arg("name"));
  m.def("_simulate", &Simulate, py::arg("setup"), py::arg("views"),
        py::arg("pixel_noise"), py::arg("seed"), py::arg("robot"),
        py::arg("joint_noise_deg"), py::arg("pose_noise_deg"),
        py::arg("pose_noise_mm"), py::arg("distortion"), py::arg("outliers"),
        py::arg("outlier_px"), py::arg("bad_views"));
  m.def("_detect", &Detect, py::arg("dataset"));
}

}  // namespace python
}  // namespace handeye
