#include "io/import/importers.h"

#include <cmath>
#include <filesystem>
#include <system_error>

#include "io/formats/dataset_io.h"
#include "io/import/internal/import_util.h"
#include "io/import/internal/pose_layout.h"

namespace handeye {

bool ImportOptions::IsValid(std::string* error) const {
  if (metres_per_unit.has_value() &&
      !(std::isfinite(*metres_per_unit) && *metres_per_unit > 0.0)) {
    *error = "import: metres_per_unit must be a positive number";
    return false;
  }
  if (opencv_hand != "gripper2base" && opencv_hand != "base2gripper") {
    *error = "import: --hand must be gripper2base or base2gripper, got '" +
             opencv_hand + "'";
    return false;
  }
  if (opencv_camera != "target2cam" && opencv_camera != "cam2target") {
    *error = "import: --camera must be target2cam or cam2target, got '" +
             opencv_camera + "'";
    return false;
  }
  if (!robot_pose.empty() && robot_pose != "base_from_flange" &&
      robot_pose != "flange_from_base") {
    *error = "import: --robot_pose must be base_from_flange or "
             "flange_from_base, got '" + robot_pose + "'";
    return false;
  }
  if (!quaternion_order.empty() && quaternion_order != "xyzw" &&
      quaternion_order != "wxyz") {
    *error = "import: --quaternion_order must be xyzw or wxyz, got '" +
             quaternion_order + "'";
    return false;
  }
  if (!rotation.empty() && !internal::IsRotationName(rotation)) {
    *error = "import: --rotation must be rotvec or euler_ and three axes "
             "(euler_xyz about the fixed axes, euler_ZYX about the moving "
             "ones, ...), got '" + rotation + "'";
    return false;
  }
  if (!angle_unit.empty() && angle_unit != "rad" && angle_unit != "deg") {
    *error = "import: --angle_unit must be rad or deg, got '" + angle_unit +
             "'";
    return false;
  }
  if (marker_id.has_value() && *marker_id < 0) {
    *error = "import: marker_id must be 0 or more";
    return false;
  }
  return true;
}

std::vector<std::string> ImportKinds() {
  return {"visp",         "industrial_calibration", "tabb",
          "csv",          "opencv_pairs",           "detections",
          "folder",       "moveit",                 "easy_handeye"};
}

bool ImportDataset(const std::string& kind,
                   const std::string& in_path,
                   Dataset* dataset,
                   std::vector<std::string>* notes,
                   std::string* error) {
  return ImportDataset(kind, in_path, ImportOptions(), dataset, notes, error);
}

namespace {

bool ImportDatasetWithOrigins(const std::string& kind,
                              const std::string& in_path,
                              const ImportOptions& options, Dataset* dataset,
                              std::vector<std::string>* notes,
                              internal::SampleOrigins* origins,
                              std::string* error) {
  if (!options.IsValid(error)) return false;
  *dataset = Dataset();
  notes->clear();
  bool ok = false;
  if (kind == "visp") {
    ok = ImportVisp(in_path, options, dataset, notes, error);
  } else if (kind == "industrial_calibration") {
    ok = ImportIndustrialCalibration(in_path, options, dataset, notes, error);
  } else if (kind == "tabb") {
    ok = ImportTabb(in_path, options, dataset, notes, error);
  } else if (kind == "csv") {
    ok = internal::ImportCsvRows(in_path, options, dataset, notes, origins,
                                 error);
  } else if (kind == "opencv_pairs") {
    ok = ImportOpenCvPairs(in_path, options, dataset, notes, error);
  } else if (kind == "detections") {
    ok = ImportDetections(in_path, options, dataset, notes, error);
  } else if (kind == "folder") {
    ok = ImportFolder(in_path, options, dataset, notes, error);
  } else if (kind == "moveit") {
    ok = ImportMoveit(in_path, options, dataset, notes, error);
  } else if (kind == "easy_handeye") {
    ok = ImportEasyHandeye(in_path, options, dataset, notes, error);
  } else {
    std::string kinds;
    for (const std::string& k : ImportKinds()) {
      kinds += (kinds.empty() ? "" : ", ") + k;
    }
    *error =
        "--from: unknown import kind '" + kind + "' (one of " + kinds + ")";
    return false;
  }
  if (!ok) return false;
  if (dataset->samples.empty()) {
    *error = in_path + ": no samples";
    return false;
  }
  if (options.target.has_value()) {
    dataset->target = options.target;
    notes->push_back("target: replaced by the given one");
  }
  if (options.camera.has_value() && !options.camera->HasIntrinsics()) {
    // An image size alone replaces the importer's size and keeps its
    // intrinsics (or their absence).
    CameraModel camera = dataset->camera.value_or(CameraModel{});
    camera.width = options.camera->width;
    camera.height = options.camera->height;
    dataset->camera = camera;
    notes->push_back("camera: image size " + std::to_string(camera.width) +
                     "x" + std::to_string(camera.height) + " as given");
  } else if (options.camera.has_value()) {
    // A given camera without an image size keeps the one the importer
    // read from the images.
    CameraModel camera = *options.camera;
    const bool size_kept = (camera.width <= 0 || camera.height <= 0) &&
                           dataset->camera.has_value() &&
                           dataset->camera->width > 0 &&
                           dataset->camera->height > 0;
    if (size_kept) {
      camera.width = dataset->camera->width;
      camera.height = dataset->camera->height;
    }
    dataset->camera = camera;
    notes->push_back(size_kept ? "camera: replaced by the given one (image "
                                 "size from the images)"
                               : "camera: replaced by the given one");
  }
  return true;
}

// The sample a validation message names (`sample "ID": ...`), if any.
std::string SampleNamed(const std::string& message) {
  const std::string key = "sample \"";
  const size_t begin = message.find(key);
  if (begin == std::string::npos) return "";
  const size_t end = message.find('"', begin + key.size());
  if (end == std::string::npos) return "";
  return message.substr(begin + key.size(), end - begin - key.size());
}

bool WriteWithOrigins(const Dataset& imported, const std::string& kind,
                      const std::string& in_path, const std::string& out_dir,
                      const internal::SampleOrigins& origins,
                      std::vector<std::string>* notes, std::string* error);

}  // namespace

bool ImportDataset(const std::string& kind,
                   const std::string& in_path,
                   const ImportOptions& options,
                   Dataset* dataset,
                   std::vector<std::string>* notes,
                   std::string* error) {
  return ImportDatasetWithOrigins(kind, in_path, options, dataset, notes,
                                  nullptr, error);
}

bool ImportAndWrite(const std::string& kind,
                    const std::string& in_path,
                    const std::string& out_dir,
                    std::vector<std::string>* notes,
                    std::string* error) {
  return ImportAndWrite(kind, in_path, ImportOptions(), out_dir, notes, error);
}

bool ImportAndWrite(const std::string& kind,
                    const std::string& in_path,
                    const ImportOptions& options,
                    const std::string& out_dir,
                    std::vector<std::string>* notes,
                    std::string* error) {
  Dataset dataset;
  internal::SampleOrigins origins;
  if (!ImportDatasetWithOrigins(kind, in_path, options, &dataset, notes,
                                &origins, error)) {
    return false;
  }
  return WriteWithOrigins(dataset, kind, in_path, out_dir, origins, notes,
                          error);
}

bool WriteImportedDataset(const Dataset& imported,
                          const std::string& kind,
                          const std::string& in_path,
                          const std::string& out_dir,
                          std::vector<std::string>* notes,
                          std::string* error) {
  return WriteWithOrigins(imported, kind, in_path, out_dir, {}, notes, error);
}

namespace {

bool WriteWithOrigins(const Dataset& imported, const std::string& kind,
                      const std::string& in_path, const std::string& out_dir,
                      const internal::SampleOrigins& origins,
                      std::vector<std::string>* notes, std::string* error) {
  Dataset dataset = imported;
  namespace fs = std::filesystem;
  const fs::path out = fs::path(internal::AbsolutePath(out_dir));
  const std::string out_file = (out / "dataset.yaml").string();
  // Image paths relative to the output file, as io/formats/FORMATS.md wants
  // them.
  for (Sample& sample : dataset.samples) {
    if (sample.image.empty()) continue;
    const fs::path relative =
        fs::path(internal::AbsolutePath(sample.image)).lexically_relative(out);
    if (!relative.empty()) sample.image = relative.generic_string();
  }
  // Validate the text before writing anything. The reader names the file it
  // parses: the output, which does not exist yet, so its name and line are
  // replaced by the input's (the sample id names the row).
  const std::string text = DatasetToYaml(dataset);
  Dataset check;
  std::vector<std::string> warnings;
  std::string parse_error;
  if (!ParseDataset(text, out_file, &check, &warnings, &parse_error)) {
    const auto origin = origins.find(SampleNamed(parse_error));
    *error = (origin != origins.end() ? origin->second
                                      : internal::AbsolutePath(in_path)) +
             ": import --from=" + kind +
             ": the converted data are not a valid dataset, nothing written: " +
             internal::WithoutLocation(parse_error, out_file);
    return false;
  }
  for (const std::string& w : warnings) {
    notes->push_back("warning: " + internal::WithoutLocation(w, out_file));
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {
    *error = out.string() + ": cannot create the folder (" + ec.message() + ")";
    return false;
  }
  return WriteDataset(dataset, out_file, error);
}

}  // namespace

}  // namespace handeye
