// `handeye import --from=tabb`: the layout of Amy Tabb's robot-world hand-eye
// datasets and code (RWHE-Calib; Tabb & Ahmad Yousef, "Solving the
// robot-world hand-eye(s) calibration problem with iterative methods", 2017),
// also used by OpenCV's calibrateRobotWorldHandEye test data.
//
//   robot_cali.txt          the number of poses, then one 4x4 matrix per pose
//                           (four rows of four numbers, blank lines between),
//                           or one row-major pose of 16 numbers per line
//   calibration_object.txt  chess_mm_height <s>, chess_mm_width <s>,
//                           chess_height <rows>, chess_width <cols>: the
//                           ORDER is what counts (the README says so), inner
//                           corners (OpenCV patternSize (cols, rows))
//   images/camera0/*        one image per pose, in (natural) name order
//
// Conventions: the matrices are the paper's B_i, which its README calls "the
// inverse of some other works": the robot base in the hand frame,
// flange_from_base (OpenCV's test reads them as R_base2gripper), in
// millimetres. Inverted here to base_from_flange and scaled to metres.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "io/import/importers.h"
#include "io/import/internal/import_rotation.h"
#include "io/import/internal/import_util.h"

namespace handeye {
namespace {

using internal::JoinPath;
using internal::Where;


// Parses robot_cali.txt into flange_from_base matrices (input units).
bool ReadRobotCali(const std::string& path,
                   std::vector<Eigen::Matrix4d>* matrices,
                   std::vector<int>* lines,
                   std::string* error) {
  std::string text;
  if (!internal::ReadTextFile(path, &text, error)) return false;
  const std::vector<std::string> all = internal::SplitLines(text);
  int declared = -1;
  Eigen::Matrix4d pending = Eigen::Matrix4d::Zero();
  int pending_rows = 0, pending_line = 0;
  bool first = true;
  for (size_t i = 0; i < all.size(); ++i) {
    const int line = int(i) + 1;
    std::string content = all[i];
    const size_t hash = content.find('#');
    if (hash != std::string::npos) content.erase(hash);
    const std::vector<std::string> tokens =
        internal::Split(content, " \t,;", true);
    if (tokens.empty()) continue;
    std::vector<double> values(tokens.size());
    for (size_t k = 0; k < tokens.size(); ++k) {
      if (!internal::ParseDouble(tokens[k], &values[k])) {
        *error = Where(path, line) + ": '" + tokens[k] + "' is not a number";
        return false;
      }
    }
    if (first && tokens.size() == 1) {
      first = false;
      if (!internal::ParseInt(tokens[0], &declared) || declared < 0) {
        *error = Where(path, line) + ": expected the number of poses, got '" +
                 tokens[0] + "'";
        return false;
      }
      continue;
    }
    first = false;
    if (tokens.size() == 16 || tokens.size() == 12) {
      if (pending_rows != 0) {
        *error = Where(path, line) +
                 ": a one-line pose inside the 4x4 block "
                 "begun on line " +
                 std::to_string(pending_line);
        return false;
      }
      Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
      for (size_t k = 0; k < tokens.size(); ++k) m(k / 4, k % 4) = values[k];
      matrices->push_back(m);
      lines->push_back(line);
    } else if (tokens.size() == 4) {
      if (pending_rows == 0) pending_line = line;
      for (int c = 0; c < 4; ++c) pending(pending_rows, c) = values[c];
      if (++pending_rows == 4) {
        matrices->push_back(pending);
        lines->push_back(pending_line);
        pending_rows = 0;
      }
    } else {
      *error = Where(path, line) +
               ": expected a matrix row of 4 numbers or "
               "a pose of 16, got " +
               std::to_string(tokens.size()) + " values";
      return false;
    }
  }
  if (pending_rows != 0) {
    *error = Where(path, pending_line) + ": incomplete 4x4 matrix (" +
             std::to_string(pending_rows) + " rows)";
    return false;
  }
  for (size_t k = 0; k < matrices->size(); ++k) {
    const Eigen::RowVector4d last = (*matrices)[k].row(3);
    if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6) {
      *error =
          Where(path, (*lines)[k]) + ": the last row of a pose must be 0 0 0 1";
      return false;
    }
  }
  if (declared >= 0 && declared != int(matrices->size())) {
    *error = path + ": declares " + std::to_string(declared) +
             " poses but holds " + std::to_string(matrices->size());
    return false;
  }
  if (matrices->empty()) {
    *error = path + ": no poses";
    return false;
  }
  return true;
}

// calibration_object.txt: four "name value" lines, read by position.
bool ReadCalibrationObject(const std::string& path,
                           double metres_per_unit,
                           TargetSpec* target,
                           std::vector<std::string>* notes,
                           std::string* error) {
  std::string text;
  if (!internal::ReadTextFile(path, &text, error)) return false;
  std::vector<double> values;
  std::vector<std::string> names;
  std::vector<int> lines;
  const std::vector<std::string> all = internal::SplitLines(text);
  for (size_t i = 0; i < all.size(); ++i) {
    const std::vector<std::string> tokens =
        internal::Split(all[i], " \t:=", true);
    if (tokens.empty()) continue;
    double v = 0.0;
    if (!internal::ParseDouble(tokens.back(), &v)) {
      *error = Where(path, int(i) + 1) + ": expected '<name> <number>', got '" +
               internal::Trim(all[i]) + "'";
      return false;
    }
    names.push_back(tokens.size() > 1 ? tokens.front() : "");
    values.push_back(v);
    lines.push_back(int(i) + 1);
  }
  if (values.size() < 4) {
    *error = path +
             ": expected chess_mm_height, chess_mm_width, "
             "chess_height, chess_width (4 values), got " +
             std::to_string(values.size());
    return false;
  }
  const double height = values[0], width = values[1];
  if (!(height > 0 && width > 0)) {
    *error = Where(path, lines[0]) + ": square sizes must be positive";
    return false;
  }
  if (std::abs(height - width) > 1e-9 * std::max(height, width)) {
    *error = Where(path, lines[1]) +
             ": rectangular cells (chess_mm_height != chess_mm_width) have no "
             "io/formats/FORMATS.md target type";
    return false;
  }
  for (int k : {2, 3}) {
    if (values[k] != std::floor(values[k]) || values[k] < 2) {
      *error = Where(path, lines[k]) + ": '" + names[k] +
               "' must be an integer >= 2 (inner corners)";
      return false;
    }
  }
  target->type = TargetType::kChessboard;
  target->rows = int(values[2]);
  target->cols = int(values[3]);
  target->square = width * metres_per_unit;
  std::ostringstream s;
  s << "target: " << path << " read by position (" << names[0] << ", "
    << names[1] << ", " << names[2] << ", " << names[3]
    << "): chessboard cols = chess_width = " << target->cols
    << ", rows = chess_height = " << target->rows
    << " inner corners (OpenCV patternSize (cols, rows)), square "
    << target->square << " m";
  notes->push_back(s.str());
  return true;
}

// The images of camera 0: images/camera0/, or images/ itself when it has
// no camera folders, in natural name order; as many as `num_poses` (Tabb's
// layout pairs them by position) or none.
bool ListTabbImages(const std::string& dir, const std::string& robot_file,
                    size_t num_poses, std::string* image_dir,
                    std::vector<std::string>* images,
                    std::vector<std::string>* notes, std::string* error) {
  *image_dir = JoinPath(dir, "images/camera0");
  if (!internal::IsDirectory(*image_dir)) *image_dir = JoinPath(dir, "images");
  if (internal::IsDirectory(*image_dir)) {
    for (const std::string& name : internal::ListFiles(*image_dir)) {
      if (internal::IsImageExtension(internal::Extension(name))) {
        images->push_back(name);
      }
    }
    std::sort(images->begin(), images->end(), internal::NaturalLess);
    if (!images->empty() && images->size() != num_poses) {
      *error = *image_dir + ": " + std::to_string(images->size()) +
               " images for the " + std::to_string(num_poses) +
               " poses of " + robot_file +
               " (Tabb's layout pairs them by position)";
      return false;
    }
    if (internal::IsDirectory(JoinPath(dir, "images/camera1"))) {
      notes->push_back(
          "could not map: images/camera1 and further cameras "
          "(a dataset has one camera); camera0 imported");
    }
  }
  if (images->empty()) {
    notes->push_back(
        "images: none found (images/camera0/); pose-only "
        "samples");
  } else {
    notes->push_back("images: " + std::to_string(images->size()) + " in " +
                     *image_dir +
                     ", paired with the poses in natural name "
                     "order");
  }
  if (internal::IsDirectory(JoinPath(dir, "internal_images"))) {
    notes->push_back(
        "not imported: internal_images/ (extra views for the "
        "intrinsic calibration only)");
  }
  return true;
}

// One sample per matrix of robot_cali.txt (Tabb's B_i = flange_from_base,
// inverted), with the image of the same position (its stem the id; else
// the position).
bool ReadTabbSamples(const std::vector<Eigen::Matrix4d>& matrices,
                     const std::vector<int>& lines,
                     const std::string& robot_file,
                     const std::string& image_dir,
                     const std::vector<std::string>& images,
                     double metres_per_unit,
                     internal::RotationTolerance* tolerance, Dataset* d,
                     std::string* error) {
  for (size_t i = 0; i < matrices.size(); ++i) {
    Eigen::Matrix3d r;
    double deviation = 0.0;
    std::string why;
    if (!internal::CheckedRotation(
            matrices[i].block<3, 3>(0, 0), &r, &deviation, &why)) {
      *error = Where(robot_file, lines[i]) + ": " + why;
      return false;
    }
    tolerance->AddMatrix(deviation);
    const Rigid3d flange_from_base = Rigid3d::FromRotationTranslation(
        r, matrices[i].block<3, 1>(0, 3) * metres_per_unit);
    Sample sample;
    sample.base_from_flange = flange_from_base.Inverse();
    if (!images.empty()) {
      sample.image = JoinPath(image_dir, images[i]);
      sample.id = internal::Stem(images[i]);
    } else {
      sample.id = std::to_string(i);
    }
    d->samples.push_back(sample);
  }
  return true;
}

}  // namespace

bool ImportTabb(const std::string& in_path,
                const ImportOptions& options,
                Dataset* dataset,
                std::vector<std::string>* notes,
                std::string* error) {
  if (!internal::IsDirectory(in_path)) {
    *error = in_path +
             ": not a folder (--from=tabb reads a dataset folder "
             "with robot_cali.txt)";
    return false;
  }
  const std::string dir = internal::AbsolutePath(in_path);
  const std::string robot_file = JoinPath(dir, "robot_cali.txt");
  if (!internal::IsRegularFile(robot_file)) {
    *error = dir + ": no robot_cali.txt";
    return false;
  }
  const double metres_per_unit = options.metres_per_unit.value_or(1e-3);
  std::vector<Eigen::Matrix4d> matrices;
  std::vector<int> lines;
  if (!ReadRobotCali(robot_file, &matrices, &lines, error)) return false;

  Dataset& d = *dataset;
  d.setup = internal::SetupOrEyeInHand(
      options, "Tabb's datasets have robot-mounted cameras; assumed", notes);

  std::string image_dir;
  std::vector<std::string> images;
  if (!ListTabbImages(dir, robot_file, matrices.size(), &image_dir, &images,
                      notes, error)) {
    return false;
  }
  internal::RotationTolerance tolerance;
  if (!ReadTabbSamples(matrices, lines, robot_file, image_dir, images,
                       metres_per_unit, &tolerance, &d, error)) {
    return false;
  }
  {
    std::ostringstream s;
    s << "robot poses: " << matrices.size()
      << " matrices of robot_cali.txt = Tabb's B_i, the base in the hand "
         "frame (flange_from_base, OpenCV's base2gripper): inverted to "
         "base_from_flange; translations scaled by "
      << metres_per_unit << " m per unit"
      << (options.metres_per_unit ? " (given)" : " (millimetres assumed)");
    notes->push_back(s.str());
  }
  tolerance.Report("robot_cali.txt", notes);

  // Sample ids must be unique (images with the same stem, other extension).
  internal::NumberSamplesIfIdsRepeat(&d);

  const std::string object_file = JoinPath(dir, "calibration_object.txt");
  if (internal::IsRegularFile(object_file)) {
    TargetSpec target;
    if (!ReadCalibrationObject(
            object_file, metres_per_unit, &target, notes, error)) {
      return false;
    }
    d.target = target;
  } else {
    notes->push_back(
        "target: no calibration_object.txt; set `target` by "
        "hand");
  }

  if (!images.empty()) {
    CameraModel camera;
    camera.model = CameraModelType::kOpenCv;
    internal::ReadImageSize(
        d.samples.front().image, &camera.width, &camera.height);
    d.camera = camera;
    notes->push_back(
        "camera: no intrinsics in this layout (Tabb's code "
        "calibrates them from the images); left to be "
        "calibrated");
  }
  notes->push_back(
      "units: lengths in the input scaled to metres as above; "
      "rotations are matrices");
  return true;
}

}  // namespace handeye
