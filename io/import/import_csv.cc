// `handeye import --from=csv`: a plain table of robot poses.
//
//   # comment lines and blank lines are skipped
//   id,x,y,z,qx,qy,qz,qw          (header optional)
//   001,0.4,0.1,0.5,0,0,0,1
//
// Each row is base_from_flange: translation in metres (unless
// ImportOptions::metres_per_unit says otherwise) and a Hamilton quaternion,
// w last (normalised here). With a header the columns are found by name (so
// `id,qw,qx,qy,qz,x,y,z` works too; tx/ty/tz are accepted for x/y/z); without
// one the order above is assumed. If a folder images/ sits next to the file,
// sample `id` takes images/<id>.<ext>.
#include <map>
#include <set>
#include <sstream>

#include "io/import/importers.h"
#include "io/import/internal/import_rotation.h"
#include "io/import/internal/import_util.h"

namespace handeye {
namespace {

using internal::JoinPath;
using internal::Where;

enum Column { kId, kX, kY, kZ, kQx, kQy, kQz, kQw, kNumColumns };

bool ColumnOf(const std::string& header_name, int* column) {
  static const std::map<std::string, int> kNames = {{"id", kId},
                                                    {"x", kX},
                                                    {"y", kY},
                                                    {"z", kZ},
                                                    {"tx", kX},
                                                    {"ty", kY},
                                                    {"tz", kZ},
                                                    {"qx", kQx},
                                                    {"qy", kQy},
                                                    {"qz", kQz},
                                                    {"qw", kQw}};
  auto it = kNames.find(internal::ToLower(internal::Trim(header_name)));
  if (it == kNames.end()) return false;
  *column = it->second;
  return true;
}

// The field names in Column order, as the header and the messages say them.
const char* const kColumnNames[kNumColumns] = {"id", "x",  "y",  "z",
                                               "qx", "qy", "qz", "qw"};

// Where each field is in a row, -1 = absent; without a header the order of
// Column.
struct CsvColumns {
  int index_of[kNumColumns] = {kId, kX, kY, kZ, kQx, kQy, kQz, kQw};
  size_t expected_fields = kNumColumns;
  bool header_seen = false;
};

// `in_path`, or the one .csv file in the folder `in_path`.
bool FindCsvFile(const std::string& in_path, std::string* file,
                 std::string* error) {
  *file = in_path;
  if (!internal::IsDirectory(in_path)) return true;
  std::vector<std::string> csvs;
  for (const std::string& name : internal::ListFiles(in_path)) {
    if (internal::Extension(name) == "csv") csvs.push_back(name);
  }
  if (csvs.empty()) {
    *error = in_path + ": no .csv file in this folder";
    return false;
  }
  if (csvs.size() > 1) {
    std::string list;
    for (const std::string& name : csvs) {
      list += (list.empty() ? "" : ", ") + name;
    }
    *error = in_path + ": " + std::to_string(csvs.size()) +
             " .csv files in this folder (" + list +
             "): pass one with --in=FILE (a table of poses with ids), or "
             "use --from=streams --robot=R.csv --camera=C.csv for two "
             "time-stamped pose streams";
    return false;
  }
  *file = JoinPath(in_path, csvs.front());
  return true;
}

// A header row (`fields` of `line`): the columns found by name, every one
// of Column required once; other columns are noted and ignored.
bool ReadCsvHeader(const std::vector<std::string>& fields,
                   const std::string& file, int line, CsvColumns* columns,
                   std::vector<std::string>* notes, std::string* error) {
  columns->header_seen = true;
  for (int c = 0; c < kNumColumns; ++c) columns->index_of[c] = -1;
  std::vector<std::string> ignored;
  for (size_t k = 0; k < fields.size(); ++k) {
    int column = 0;
    if (!ColumnOf(fields[k], &column)) {
      ignored.push_back(fields[k]);
      continue;
    }
    if (columns->index_of[column] != -1) {
      *error = Where(file, line) + ": column '" + fields[k] +
               "' appears twice in the header";
      return false;
    }
    columns->index_of[column] = int(k);
  }
  for (int c = 0; c < kNumColumns; ++c) {
    if (columns->index_of[c] == -1) {
      *error = Where(file, line) + ": header has no '" + kColumnNames[c] +
               "' column (expected id,x,y,z,qx,qy,qz,qw)";
      return false;
    }
  }
  columns->expected_fields = fields.size();
  if (!ignored.empty()) {
    std::string list;
    for (const std::string& s : ignored) list += " " + s;
    notes->push_back("not mapped: extra columns" + list);
  }
  return true;
}

// A pose row (`fields` of `line`) as a sample: its id (unquoted, unique in
// `ids`) and base_from_flange, the translation scaled by
// `metres_per_unit`.
bool ParseCsvRow(const std::vector<std::string>& fields,
                 const CsvColumns& columns, const std::string& file, int line,
                 double metres_per_unit, std::set<std::string>* ids,
                 internal::RotationTolerance* tolerance, Sample* sample,
                 std::string* error) {
  if (fields.size() != columns.expected_fields) {
    *error = Where(file, line) + ": expected " +
             std::to_string(columns.expected_fields) +
             " comma-separated fields (" +
             (columns.header_seen ? "as the header" : "id,x,y,z,qx,qy,qz,qw") +
             "), got " + std::to_string(fields.size());
    return false;
  }
  const int* index_of = columns.index_of;
  double v[kNumColumns] = {0};
  for (int c = 1; c < kNumColumns; ++c) {
    if (!internal::ParseDouble(fields[index_of[c]], &v[c])) {
      *error = Where(file, line) + ": " + kColumnNames[c] + " '" +
               fields[index_of[c]] + "' is not a number";
      return false;
    }
  }
  sample->id = fields[index_of[kId]];
  if (sample->id.size() >= 2 && sample->id.front() == '"' &&
      sample->id.back() == '"') {
    sample->id = sample->id.substr(1, sample->id.size() - 2);
  }
  if (sample->id.empty()) {
    *error = Where(file, line) + ": empty id";
    return false;
  }
  if (!ids->insert(sample->id).second) {
    *error = Where(file, line) + ": id '" + sample->id + "' repeats";
    return false;
  }
  Eigen::Quaterniond q;
  double norm = 0.0;
  std::string why;
  if (!internal::CheckedQuaternion(
          v[kQx], v[kQy], v[kQz], v[kQw], &q, &norm, &why)) {
    *error = Where(file, line) + ": " + why;
    return false;
  }
  tolerance->AddQuaternion(norm);
  sample->base_from_flange =
      Rigid3d(q, Eigen::Vector3d(v[kX], v[kY], v[kZ]) * metres_per_unit);
  return true;
}

// Images by id: sample `id` takes images/<id>.<ext> of the folder next to
// `file` (`sample_lines`: each sample's row, for the messages); the first
// image's size becomes a camera without intrinsics.
bool MatchCsvImages(const std::string& file,
                    const std::vector<int>& sample_lines, Dataset* d,
                    std::vector<std::string>* notes, std::string* error) {
  const std::string image_dir = JoinPath(internal::ParentPath(file), "images");
  if (!internal::IsDirectory(image_dir)) {
    notes->push_back("images: no images/ folder next to " + file +
                     "; pose-only samples");
    return true;
  }
  std::map<std::string, std::vector<std::string>> by_stem;
  for (const std::string& name : internal::ListFiles(image_dir)) {
    if (internal::IsImageExtension(internal::Extension(name))) {
      by_stem[internal::Stem(name)].push_back(name);
    }
  }
  std::vector<std::string> missing;
  int image_w = 0, image_h = 0;
  for (size_t k = 0; k < d->samples.size(); ++k) {
    Sample& sample = d->samples[k];
    auto it = by_stem.find(sample.id);
    if (it == by_stem.end()) {
      missing.push_back(sample.id);
      continue;
    }
    if (it->second.size() > 1) {
      *error = Where(file, sample_lines[k]) + ": id '" + sample.id +
               "' matches several images in " + image_dir + " (" +
               it->second[0] + ", " + it->second[1] + ")";
      return false;
    }
    sample.image = JoinPath(image_dir, it->second.front());
    if (image_w == 0) {
      internal::ReadImageSize(sample.image, &image_w, &image_h);
    }
    by_stem.erase(it);
  }
  notes->push_back("images: matched by id in " + image_dir + " (" +
                   std::to_string(d->samples.size() - missing.size()) +
                   " of " + std::to_string(d->samples.size()) + ")");
  if (!missing.empty()) {
    std::string list;
    for (const std::string& id : missing) list += " " + id;
    notes->push_back("samples without an image:" + list);
  }
  if (!by_stem.empty()) {
    std::string list;
    for (const auto& [stem, names] : by_stem) list += " " + names.front();
    notes->push_back("images without a pose row (skipped):" + list);
  }
  if (image_w > 0) {
    CameraModel camera;
    camera.model = CameraModelType::kOpenCv;
    camera.width = image_w;
    camera.height = image_h;
    d->camera = camera;
    notes->push_back(
        "camera: size from the images; no intrinsics "
        "(to be calibrated)");
  }
  return true;
}

}  // namespace

bool ImportCsv(const std::string& in_path,
               const ImportOptions& options,
               Dataset* dataset,
               std::vector<std::string>* notes,
               std::string* error) {
  return internal::ImportCsvRows(in_path, options, dataset, notes, nullptr,
                                 error);
}

bool internal::ImportCsvRows(const std::string& in_path,
                             const ImportOptions& options, Dataset* dataset,
                             std::vector<std::string>* notes,
                             SampleOrigins* origins, std::string* error) {
  std::string file;
  if (!FindCsvFile(in_path, &file, error)) return false;
  file = internal::AbsolutePath(file);
  std::string text;
  if (!internal::ReadTextFile(file, &text, error)) return false;
  const double metres_per_unit = options.metres_per_unit.value_or(1.0);

  CsvColumns columns;
  bool first = true;
  std::set<std::string> ids;
  internal::RotationTolerance tolerance;
  Dataset& d = *dataset;
  std::vector<int> sample_lines;
  const std::vector<std::string> lines = internal::SplitLines(text);
  for (size_t i = 0; i < lines.size(); ++i) {
    const int line = int(i) + 1;
    std::string content = lines[i];
    if (i == 0 && content.compare(0, 3, "\xEF\xBB\xBF") == 0) {
      content.erase(0, 3);  // UTF-8 byte order mark
    }
    const std::string trimmed = internal::Trim(content);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    std::vector<std::string> fields = internal::Split(trimmed, ",", false);
    for (std::string& f : fields) f = internal::Trim(f);
    if (first) {
      first = false;
      int probe = 0;
      if (fields.size() > 1 &&
          (ColumnOf(fields[0], &probe) || ColumnOf(fields[1], &probe))) {
        if (!ReadCsvHeader(fields, file, line, &columns, notes, error)) {
          return false;
        }
        continue;
      }
    }
    Sample sample;
    if (!ParseCsvRow(fields, columns, file, line, metres_per_unit, &ids,
                     &tolerance, &sample, error)) {
      return false;
    }
    if (origins != nullptr) (*origins)[sample.id] = Where(file, line);
    d.samples.push_back(sample);
    sample_lines.push_back(line);
  }
  if (d.samples.empty()) {
    *error = file + ": no pose rows";
    return false;
  }
  {
    std::ostringstream s;
    s << "robot poses: " << d.samples.size() << " rows "
      << (columns.header_seen ? "(columns by header name)"
                              : "(no header: id,x,y,z,qx,qy,qz,qw)")
      << " = base_from_flange, taken as is; quaternion Hamilton, w last; "
         "translations "
      << (options.metres_per_unit ? "scaled by given metres per unit "
                                  : "in metres (assumed)");
    if (options.metres_per_unit) s << *options.metres_per_unit;
    notes->push_back(s.str());
  }
  tolerance.Report(file, notes);

  d.setup = internal::SetupOrEyeInHand(
      options, "a CSV does not say; assumed, override if wrong", notes);
  if (!MatchCsvImages(file, sample_lines, &d, notes, error)) return false;
  if (!options.target || !options.camera) {
    notes->push_back(
        "could not map: camera intrinsics and the target (a CSV has "
        "neither); give them (--board*, --square_mm, --intrinsics) or set "
        "them before calibrating");
  }
  return true;
}

}  // namespace handeye
