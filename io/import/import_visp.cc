// `handeye import --from=visp`: ViSP's hand-eye calibration apps
// (apps/calibration/hand-eye: visp-acquire-*-calib-data, visp-compute-
// chessboard-poses / -apriltag-poses, visp-compute-eye-in-hand-calibration).
//
// Conventions (ViSP's names read "a M b" = pose of frame b in frame a, so
// p_a = aMb * p_b, which is our a_from_b):
//  * [prefix]pose_rPe_N.yaml (older apps: pose_fPe_N.yaml) is a vpPoseVector
//    [tx ty tz tux tuy tuz] (metres; theta-u = axis * angle, radians) of
//    rMe = base_from_flange ("e" is the end-effector frame the robot driver
//    reports: the flange unless a tool was set). Taken as is.
//  * [prefix]pose_cPo_N.yaml is cMo = camera_from_target, same encoding.
//  * The camera .xml (vpXmlParserCamera) holds perspectiveProjWithoutDistortion
//    (px py u0 v0) and/or perspectiveProjWithDistortion (px py u0 v0 kud kdu).
//    ViSP projects u = u0 + px * x * (1 + kud * r^2) (vpMeterPixelConversion),
//    which is exactly OpenCV's model with k1 = kud and k2 = p1 = p2 = 0, so the
//    distortion model is converted exactly; kdu is ViSP's approximate inverse
//    (pixel -> metre) and has no counterpart in a forward model: dropped.
//    Pixel coordinates are OpenCV's: ViSP's own app feeds OpenCV's corners
//    straight into this model.
//  * The chessboard spec (chessboard-data.txt "9 x 6 / square size: 0.0236 m",
//    or a visp-calibrate-camera .cfg) gives OpenCV patternSize = inner
//    corners, as visp-compute-chessboard-poses passes it to
//    cv::findChessboardCorners; its object points are (c*s, r*s, 0), as ours.
//  * An AprilTag spec ("36h11 ... size: 0.048 m", the black square's edge)
//    becomes a `marker` target: OpenCV's DICT_APRILTAG_<family>, side = the
//    size, id from --marker_id or the file (ViSP's files do not record it).
//    ViSP's tag frame is our marker frame turned 180 degrees about y
//    (internal::VispTagFromMarker), so pose_cPo files are converted:
//    camera_from_target = cMo * visp_tag_from_marker.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "core/rotation.h"
#include "io/import/importers.h"
#include "io/import/internal/import_util.h"
#include "io/import/internal/visp_readers.h"

namespace handeye {
namespace internal {

bool ReadVispPose(const std::string& path, Rigid3d* pose, std::string* error) {
  std::string text;
  if (!ReadTextFile(path, &text, error)) return false;
  try {
    const YAML::Node root = YAML::Load(text);
    YAML::Node data = root;
    if (root.IsMap()) {
      data = root["data"];
      if (!data) {
        *error = path + ": no 'data' key (expected a vpPoseVector YAML)";
        return false;
      }
    }
    if (!data.IsSequence()) {
      *error = Where(path, data.Mark().line + 1) +
               ": 'data' is not a sequence of 6 numbers";
      return false;
    }
    std::vector<double> values;
    for (const YAML::Node& item : data) {
      YAML::Node value = item;
      if (item.IsSequence()) {
        if (item.size() != 1) {
          *error = Where(path, item.Mark().line + 1) +
                   ": expected one number per row, got " +
                   std::to_string(item.size());
          return false;
        }
        value = item[0];
      }
      double v = 0.0;
      if (!value.IsScalar() || !ParseDouble(value.Scalar(), &v)) {
        *error = Where(path, item.Mark().line + 1) + ": '" +
                 (value.IsScalar() ? value.Scalar() : std::string("?")) +
                 "' is not a number";
        return false;
      }
      values.push_back(v);
    }
    if (values.size() != 6) {
      *error = path +
               ": a vpPoseVector has 6 values [tx ty tz tux tuy tuz], "
               "got " +
               std::to_string(values.size());
      return false;
    }
    if (root.IsMap() && root["rows"] && root["rows"].IsScalar() &&
        root["rows"].Scalar() != "6") {
      *error = Where(path, root["rows"].Mark().line + 1) + ": rows is " +
               root["rows"].Scalar() + ", expected 6";
      return false;
    }
    const Eigen::Vector3d t(values[0], values[1], values[2]);
    const Eigen::Vector3d theta_u(values[3], values[4], values[5]);
    *pose = Rigid3d::FromRotationTranslation(ExpSO3(theta_u), t);
    return true;
  } catch (const YAML::Exception& e) {
    *error = Where(path, e.mark.line + 1) + ": " + e.msg;
    return false;
  }
}

}  // namespace internal

namespace {

using internal::JoinPath;

// The files of a ViSP data folder, by kind.
struct VispFiles {
  std::map<long, std::string> poses;  // index -> file name
  std::map<long, std::string> camera_poses;
  std::map<long, std::string> images;
  std::string pose_prefix;
  std::vector<std::string> xml_files;     // camera candidates
  std::vector<std::string> target_files;  // .txt and .cfg: target specs
  bool saw_fpe = false;  // an older pose_fPe_N.yaml name was seen
};

// Sorts the names in `dir` into `found`: robot poses (pose_rPe wins over
// pose_fPe of the same index), target poses, images (the robot poses'
// prefix wins), camera .xml and target .txt / .cfg files. False on an
// index given twice.
bool ListVispFiles(const std::string& dir,
                   const std::vector<std::string>& files, VispFiles* found,
                   std::string* error) {
  const std::regex pose_re(R"(^(.*)pose_(rPe|fPe)_([0-9]+)\.yaml$)");
  const std::regex cpo_re(R"(^(.*)pose_cPo_([0-9]+)\.yaml$)");
  const std::regex image_re(R"(^(.*)image-([0-9]+)\.([A-Za-z]+)$)");
  std::map<long, std::string> image_prefix;
  for (const std::string& name : files) {
    std::smatch m;
    if (std::regex_match(name, m, pose_re)) {
      const long index = std::stol(m[3].str());
      if (m[2].str() == "fPe") found->saw_fpe = true;
      auto it = found->poses.find(index);
      if (it != found->poses.end()) {
        // pose_rPe wins over the older pose_fPe name of the same index.
        if (m[2].str() == "fPe") continue;
        if (it->second.find("pose_rPe_") != std::string::npos) {
          *error = JoinPath(dir, name) + ": robot pose index " +
                   std::to_string(index) + " also given by " + it->second;
          return false;
        }
      }
      found->poses[index] = name;
      found->pose_prefix = m[1].str();
    } else if (std::regex_match(name, m, cpo_re)) {
      found->camera_poses[std::stol(m[2].str())] = name;
    } else if (std::regex_match(name, m, image_re) &&
               internal::IsImageExtension(m[3].str())) {
      const long index = std::stol(m[2].str());
      if (found->images.count(index) && image_prefix[index] == m[1].str()) {
        *error = JoinPath(dir, name) + ": image index " +
                 std::to_string(index) + " also given by " +
                 found->images[index];
        return false;
      }
      if (!found->images.count(index) || m[1].str() == found->pose_prefix) {
        found->images[index] = name;
        image_prefix[index] = m[1].str();
      }
    } else if (internal::Extension(name) == "xml") {
      found->xml_files.push_back(name);
    } else if (internal::Extension(name) == "txt" ||
               internal::Extension(name) == "cfg") {
      found->target_files.push_back(name);
    }
  }
  return true;
}

// The camera from the folder's .xml (the first one naming "camera", else
// the first one); none leaves the intrinsics to be calibrated.
bool ReadVispCameraFile(const std::string& dir, const VispFiles& found,
                        Dataset* d, std::vector<std::string>* notes,
                        std::string* error) {
  if (found.xml_files.empty()) {
    notes->push_back(
        "camera: no ViSP camera .xml found; intrinsics left to be calibrated "
        "from the images");
    return true;
  }
  std::string xml = found.xml_files.front();
  for (const std::string& name : found.xml_files) {
    if (internal::ToLower(name).find("camera") != std::string::npos) {
      xml = name;
      break;
    }
  }
  if (found.xml_files.size() > 1) {
    notes->push_back("camera: several .xml files, used " + xml);
  }
  CameraModel camera;
  if (!internal::ParseVispCamera(JoinPath(dir, xml), &camera, notes, error)) {
    return false;
  }
  d->camera = camera;
  return true;
}

// An AprilTag's id, which ViSP's files do not record, from the first image
// of a sample in which the command's detector sees tags of the family: the
// one id seen, or a refusal naming them. Empty without
// options.marker_ids_in_image.
internal::MarkerIdFinder MarkerIdFromImages(const std::string& dir,
                                            const VispFiles& found,
                                            const ImportOptions& options) {
  if (!options.marker_ids_in_image) return {};
  return [&dir, &found, &options](const std::string& dictionary, int* id,
                                  std::string* source, std::string* why) {
    for (const auto& [index, name] : found.images) {
      if (!found.poses.count(index)) continue;
      std::vector<int> ids;
      std::string read_error;
      if (!options.marker_ids_in_image(JoinPath(dir, name), dictionary, &ids,
                                       &read_error) ||
          ids.empty()) {
        continue;
      }
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
      if (ids.size() > 1) {
        std::string list;
        for (int i : ids) list += (list.empty() ? "" : ", ") + std::to_string(i);
        *why = "the tag id is not in ViSP's files and " + name +
               " shows several tags of " + dictionary + " (ids " + list +
               "): give the target's with --marker_id=N";
        return false;
      }
      *id = ids.front();
      *source = "the only tag of " + dictionary + " seen in " + name +
                ", the first image; ViSP's files do not record it; "
                "override with --marker_id";
      return true;
    }
    return false;
  };
}

// The target from the first of the folder's .txt / .cfg files that
// describes one (the others are noted and ignored).
bool ReadVispTargets(const std::string& dir, const VispFiles& found,
                     const ImportOptions& options, Dataset* d,
                     std::vector<std::string>* notes, std::string* error) {
  const internal::MarkerIdFinder find_id =
      MarkerIdFromImages(dir, found, options);
  for (const std::string& name : found.target_files) {
    TargetSpec target;
    bool found_target = false;
    if (!internal::ParseVispTarget(JoinPath(dir, name), options.marker_id,
                                   find_id, &target, notes, &found_target,
                                   error)) {
      return false;
    }
    if (found_target) {
      if (d->target.has_value()) {
        notes->push_back("target: also described by " + name +
                         " (ignored; the first one is used)");
        continue;
      }
      d->target = target;
    }
  }
  if (!d->target.has_value()) {
    notes->push_back(
        "target: no target description (chessboard-data.txt, "
        "apriltag-data.txt or .cfg) found; set `target` before detection");
  }
  return true;
}

// Setup: given, else ViSP's data folders say it in their name; otherwise
// the tutorials' habit (chessboard on the table, AprilTag on the effector).
Setup ChooseVispSetup(const std::string& dir, const ImportOptions& options,
                      bool is_apriltag, std::vector<std::string>* notes) {
  const std::string lower_dir = internal::ToLower(dir);
  if (options.setup.has_value()) {
    notes->push_back(std::string("setup: ") + SetupName(*options.setup) +
                     " (given)");
    return *options.setup;
  }
  if (lower_dir.find("eye-to-hand") != std::string::npos ||
      lower_dir.find("eye_to_hand") != std::string::npos) {
    notes->push_back("setup: eye_to_hand (from the folder name)");
    return Setup::kEyeToHand;
  }
  if (lower_dir.find("eye-in-hand") != std::string::npos ||
      lower_dir.find("eye_in_hand") != std::string::npos) {
    notes->push_back("setup: eye_in_hand (from the folder name)");
    return Setup::kEyeInHand;
  }
  const Setup setup = is_apriltag ? Setup::kEyeToHand : Setup::kEyeInHand;
  notes->push_back(std::string("setup: ") + SetupName(setup) +
                   " (guessed from the target: the ViSP tutorials put the "
                   "AprilTag on the effector and the chessboard on the "
                   "table; override if wrong)");
  return setup;
}

// One sample per robot pose file, with the image and the pose_cPo file of
// the same index (an AprilTag's turned into the marker frame). The first
// image's size into *image_w / *image_h; the indices with neither an image
// nor a target pose into *without_data.
bool ReadVispSamples(const std::string& dir, const VispFiles& found,
                     bool is_apriltag, Dataset* d, int* image_w, int* image_h,
                     std::vector<long>* without_data, std::string* error) {
  for (const auto& [index, name] : found.poses) {
    Sample sample;
    sample.id = std::to_string(index);
    Rigid3d base_from_flange;
    if (!internal::ReadVispPose(JoinPath(dir, name), &base_from_flange,
                                error)) {
      return false;
    }
    sample.base_from_flange = base_from_flange;
    auto image = found.images.find(index);
    if (image != found.images.end()) {
      sample.image = JoinPath(dir, image->second);
      if (*image_w == 0) {
        internal::ReadImageSize(sample.image, image_w, image_h);
      }
    }
    auto cpo = found.camera_poses.find(index);
    if (cpo != found.camera_poses.end()) {
      Rigid3d camera_from_target;
      if (!internal::ReadVispPose(JoinPath(dir, cpo->second),
                                  &camera_from_target, error)) {
        return false;
      }
      if (is_apriltag) {
        camera_from_target = camera_from_target * internal::VispTagFromMarker();
      }
      sample.camera_from_target = camera_from_target;
    }
    if (sample.image.empty() && !sample.camera_from_target.has_value()) {
      without_data->push_back(index);
    }
    d->samples.push_back(sample);
  }
  return true;
}

// Notes on the target poses taken, the files skipped for want of a robot
// pose and the samples that carry no data.
void NoteVispSamples(const VispFiles& found, bool is_apriltag,
                     const std::vector<long>& without_data,
                     std::vector<std::string>* notes) {
  if (!found.camera_poses.empty()) {
    notes->push_back(
        "target poses: " + std::to_string(found.camera_poses.size()) +
        " pose_cPo files = cMo, the target in the camera: "
        "camera_from_target" +
        std::string(is_apriltag ? ", turned from ViSP's tag frame into the "
                                  "marker frame"
                                : ", taken as is"));
  }
  std::vector<std::string> orphans;
  for (const auto& [index, name] : found.images) {
    if (!found.poses.count(index)) orphans.push_back(name);
  }
  for (const auto& [index, name] : found.camera_poses) {
    if (!found.poses.count(index)) orphans.push_back(name);
  }
  if (!orphans.empty()) {
    std::string list;
    for (const std::string& o : orphans) list += " " + o;
    notes->push_back("skipped (no robot pose of the same index):" + list);
  }
  if (!without_data.empty()) {
    std::string list;
    for (long i : without_data) list += " " + std::to_string(i);
    notes->push_back("samples with neither an image nor a pose_cPo file:" +
                     list);
  }
}

// The images' size as the camera's when the camera file gives none (a
// camera without intrinsics when there is no file), a warning when they
// differ.
void ApplyImageSize(int image_w, int image_h, Dataset* d,
                    std::vector<std::string>* notes) {
  if (image_w <= 0) return;
  if (!d->camera.has_value()) {
    d->camera = CameraModel();
    d->camera->model = CameraModelType::kOpenCv;
  }
  if (d->camera->width == 0) {
    d->camera->width = image_w;
    d->camera->height = image_h;
  } else if (d->camera->width != image_w || d->camera->height != image_h) {
    notes->push_back("warning: the camera file is for " +
                     std::to_string(d->camera->width) + "x" +
                     std::to_string(d->camera->height) +
                     " images but the images are " + std::to_string(image_w) +
                     "x" + std::to_string(image_h));
  }
}

}  // namespace

bool ImportVisp(const std::string& in_path,
                const ImportOptions& options,
                Dataset* dataset,
                std::vector<std::string>* notes,
                std::string* error) {
  if (!internal::IsDirectory(in_path)) {
    *error = in_path +
             ": not a folder (--from=visp reads ViSP's data folder "
             "with pose_rPe_N.yaml files)";
    return false;
  }
  const std::string dir = internal::AbsolutePath(in_path);
  VispFiles found;
  if (!ListVispFiles(dir, internal::ListFiles(dir), &found, error)) {
    return false;
  }
  if (found.poses.empty()) {
    *error = dir +
             ": no [prefix]pose_rPe_N.yaml (or pose_fPe_N.yaml) robot "
             "pose files";
    return false;
  }
  notes->push_back(
      "robot poses: " + std::to_string(found.poses.size()) + " ViSP " +
      (found.saw_fpe ? "pose_rPe/pose_fPe" : "pose_rPe") +
      " vpPoseVector files [tx ty tz tux tuy tuz] = rMe, the end-effector "
      "(flange) in the robot base: base_from_flange, taken as is; metres, "
      "theta-u (axis * angle) radians");
  Dataset& d = *dataset;
  if (!ReadVispCameraFile(dir, found, &d, notes, error) ||
      !ReadVispTargets(dir, found, options, &d, notes, error)) {
    return false;
  }
  const bool is_apriltag =
      d.target.has_value() && d.target->type == TargetType::kMarker;
  d.setup = ChooseVispSetup(dir, options, is_apriltag, notes);
  int image_w = 0, image_h = 0;
  std::vector<long> without_data;
  if (!ReadVispSamples(dir, found, is_apriltag, &d, &image_w, &image_h,
                       &without_data, error)) {
    return false;
  }
  NoteVispSamples(found, is_apriltag, without_data, notes);
  ApplyImageSize(image_w, image_h, &d, notes);
  notes->push_back("units: metres and radians (ViSP's)");
  return true;
}

}  // namespace handeye
