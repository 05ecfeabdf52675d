#include "io/import/importers.h"

#include <cmath>
#include <filesystem>
#include <system_error>

#include "io/formats/dataset_io.h"
#include "io/import/internal/import_util.h"

namespace handeye {

bool ImportOptions::IsValid(std::string* error) const {
  if (metres_per_unit.has_value() &&
      !(std::isfinite(*metres_per_unit) && *metres_per_unit > 0.0)) {
    *error = "import: metres_per_unit must be a positive number";
    return false;
  }
  if (marker_id.has_value() && *marker_id < 0) {
    *error = "import: marker_id must be 0 or more";
    return false;
  }
  return true;
}

std::vector<std::string> ImportKinds() {
  return {"visp", "industrial_calibration", "tabb", "csv"};
}

bool ImportDataset(const std::string& kind,
                   const std::string& in_path,
                   Dataset* dataset,
                   std::vector<std::string>* notes,
                   std::string* error) {
  return ImportDataset(kind, in_path, ImportOptions(), dataset, notes, error);
}

bool ImportDataset(const std::string& kind,
                   const std::string& in_path,
                   const ImportOptions& options,
                   Dataset* dataset,
                   std::vector<std::string>* notes,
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
    ok = ImportCsv(in_path, options, dataset, notes, error);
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
  if (options.camera.has_value()) {
    dataset->camera = options.camera;
    notes->push_back("camera: replaced by the given one");
  }
  return true;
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
  if (!ImportDataset(kind, in_path, options, &dataset, notes, error)) {
    return false;
  }
  namespace fs = std::filesystem;
  const fs::path out = fs::path(internal::AbsolutePath(out_dir));
  const std::string out_file = (out / "dataset.yaml").string();
  // Image paths relative to the output file, as io/formats/FORMATS.md wants them.
  for (Sample& sample : dataset.samples) {
    if (sample.image.empty()) continue;
    const fs::path relative =
        fs::path(internal::AbsolutePath(sample.image)).lexically_relative(out);
    if (!relative.empty()) sample.image = relative.generic_string();
  }
  // Validate the text before writing anything.
  const std::string text = DatasetToYaml(dataset);
  Dataset check;
  std::vector<std::string> warnings;
  std::string parse_error;
  if (!ParseDataset(text, out_file, &check, &warnings, &parse_error)) {
    *error = "import --from=" + kind +
             ": the converted dataset does not "
             "validate: " +
             parse_error;
    return false;
  }
  for (const std::string& w : warnings) notes->push_back("warning: " + w);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {
    *error = out.string() + ": cannot create the folder (" + ec.message() + ")";
    return false;
  }
  return WriteDataset(dataset, out_file, error);
}

}  // namespace handeye
