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
//    becomes a `points` target: ids 0..3 are the tag corners in OpenCV ArUco
//    order (top-left, top-right, bottom-right, bottom-left of the printed
//    tag), placed in ViSP's tag frame, which is OpenCV's ArUco marker frame
//    turned 180 degrees about z, so that cPo files and ViSP's published eMo
//    stay comparable.
#include <yaml-cpp/yaml.h>

#include <map>
#include <regex>
#include <sstream>

#include "core/rotation.h"
#include "io/import/importers.h"
#include "io/import/internal/import_util.h"

namespace handeye {
namespace {

using internal::JoinPath;
using internal::Where;

// vpPoseVector::saveYAML: "rows: 6\ncols: 1\ndata:\n  - [tx]\n  ...". A flat
// `data: [tx, ..., tuz]` or a bare sequence of six numbers is accepted too.
bool ReadVispPose(const std::string& path, Rigid3d* pose, std::string* error) {
  std::string text;
  if (!internal::ReadTextFile(path, &text, error)) return false;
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
      if (!value.IsScalar() || !internal::ParseDouble(value.Scalar(), &v)) {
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

// Converts a number with an optional unit ("0.0236 m", "23.6mm") to metres.
bool LengthInMetres(const std::string& number,
                    const std::string& unit,
                    double* metres) {
  double v = 0.0;
  if (!internal::ParseDouble(number, &v) || v <= 0.0) return false;
  const std::string u = internal::ToLower(unit);
  double scale = 1.0;
  if (u == "mm")
    scale = 1e-3;
  else if (u == "cm")
    scale = 1e-2;
  else if (u.empty() || u == "m")
    scale = 1.0;
  else
    return false;
  *metres = v * scale;
  return true;
}

// The free-text target files of ViSP's data folders and visp-calibrate-
// camera's .cfg. Returns false with `error` for a file that names a target
// but cannot be read; `found` tells whether the file described a target.
bool ParseVispTarget(const std::string& path,
                     TargetSpec* target,
                     bool* is_apriltag,
                     std::vector<std::string>* notes,
                     bool* found,
                     std::string* error) {
  *found = false;
  *is_apriltag = false;
  std::string text;
  if (!internal::ReadTextFile(path, &text, error)) return false;
  const std::string lower = internal::ToLower(text);

  // visp-calibrate-camera .cfg.
  std::smatch m;
  if (std::regex_search(
          lower, m, std::regex(R"(boardsize_width\s*:\s*([0-9]+))"))) {
    std::smatch h, s, p;
    if (!std::regex_search(
            lower, h, std::regex(R"(boardsize_height\s*:\s*([0-9]+))")) ||
        !std::regex_search(
            lower, s, std::regex(R"(square_size\s*:\s*([0-9.eE+-]+))"))) {
      *error = path + ": BoardSize_Width without BoardSize_Height/Square_Size";
      return false;
    }
    target->type = TargetType::kChessboard;
    if (std::regex_search(
            lower, p, std::regex(R"(calibrate_pattern\s*:\s*(\w+))")) &&
        p[1].str() == "circles_grid") {
      target->type = TargetType::kCircles;
    }
    target->cols = std::stoi(m[1].str());
    target->rows = std::stoi(h[1].str());
    if (!LengthInMetres(s[1].str(), "m", &target->square)) {
      *error = path + ": Square_Size '" + s[1].str() + "' is not a length";
      return false;
    }
    notes->push_back("target: " + path + " (visp-calibrate-camera .cfg): " +
                     std::string(TargetTypeName(target->type)) + " " +
                     m[1].str() + " x " + h[1].str() +
                     " inner corners / dots, Square_Size in metres");
    *found = true;
    return true;
  }

  // AprilTag: "36h11 Apriltag\nsize: 0.048 m".
  std::smatch family;
  if (lower.find("tag") != std::string::npos &&
      std::regex_search(lower, family, std::regex(R"(\b(\d+h\d+)\b)"))) {
    std::smatch size;
    if (!std::regex_search(
            lower,
            size,
            std::regex(
                R"(size\s*[:=]?\s*([0-9]*\.?[0-9]+(?:e[-+]?[0-9]+)?)\s*(mm|cm|m)?\b)"))) {
      *error = path + ": AprilTag description without 'size: <length> m'";
      return false;
    }
    double side = 0.0;
    if (!LengthInMetres(size[1].str(), size[2].str(), &side)) {
      *error = path + ": tag size '" + size[0].str() + "' is not a length";
      return false;
    }
    const std::string fam = family[1].str();
    target->type = TargetType::kPoints;
    target->dictionary = "DICT_APRILTAG_" + fam;
    const double h = side / 2.0;
    // OpenCV ArUco corner order (TL, TR, BR, BL); OpenCV's marker frame has
    // them at (-h, h), (h, h), (h, -h), (-h, -h); ViSP's tag frame is that
    // frame turned by 180 degrees about z (x and y negated).
    target->points = {Eigen::Vector3d(h, -h, 0),
                      Eigen::Vector3d(-h, -h, 0),
                      Eigen::Vector3d(-h, h, 0),
                      Eigen::Vector3d(h, h, 0)};
    target->cols = 0;
    target->rows = 0;
    target->square = side;
    std::ostringstream s;
    s << "target: " << path << ": AprilTag " << fam << ", side " << side
      << " m, as a 4-point `points` target: ids 0..3 = the tag corners in "
         "OpenCV ArUco order (top-left, top-right, bottom-right, bottom-left),"
         " in ViSP's tag frame (OpenCV's ArUco marker frame turned 180 deg "
         "about z); could not map: the tag family/id (detect it with "
      << target->dictionary << "; the pattern has no marker id)";
    notes->push_back(s.str());
    *is_apriltag = true;
    *found = true;
    return true;
  }

  // Chessboard: "Chessboard\n9 x 6\nsquare size: 0.0236 m".
  std::smatch grid;
  if (std::regex_search(
          lower, grid, std::regex(R"(\b(\d+)\s*[x*]\s*(\d+)\b)"))) {
    std::smatch sq;
    if (!std::regex_search(
            lower,
            sq,
            std::regex(
                R"(square[ _-]?size\s*[:=]?\s*([0-9]*\.?[0-9]+(?:e[-+]?[0-9]+)?)\s*(mm|cm|m)?\b)"))) {
      *error = path + ": chessboard description '" + grid[0].str() +
               "' without 'square size: <length> m'";
      return false;
    }
    target->type = lower.find("circle") != std::string::npos
                       ? TargetType::kCircles
                       : TargetType::kChessboard;
    target->cols = std::stoi(grid[1].str());
    target->rows = std::stoi(grid[2].str());
    if (!LengthInMetres(sq[1].str(), sq[2].str(), &target->square)) {
      *error = path + ": square size '" + sq[0].str() + "' is not a length";
      return false;
    }
    std::ostringstream s;
    s << "target: " << path << ": " << TargetTypeName(target->type) << " "
      << target->cols << " x " << target->rows
      << " read as OpenCV patternSize (cols x rows inner corners, as "
         "visp-compute-chessboard-poses uses it), square "
      << target->square << " m"
      << (sq[2].str().empty() ? " (no unit given: metres assumed)" : "");
    notes->push_back(s.str());
    *found = true;
    return true;
  }
  return true;  // not a target description
}

// Reads the ViSP camera file into `camera`.
bool ParseVispCamera(const std::string& path,
                     CameraModel* camera,
                     std::vector<std::string>* notes,
                     std::string* error) {
  std::string text;
  if (!internal::ReadTextFile(path, &text, error)) return false;
  internal::XmlElement root;
  std::string xml_error;
  if (!internal::ParseXml(text, &root, &xml_error)) {
    *error = path + ": " + xml_error;
    return false;
  }
  const std::vector<const internal::XmlElement*> cameras =
      root.Children("camera");
  if (cameras.empty()) {
    *error = path + ": no <camera> element (expected a vpXmlParserCamera file)";
    return false;
  }
  const internal::XmlElement* cam = cameras.front();
  for (const internal::XmlElement* c : cameras) {
    const internal::XmlElement* name = c->Child("name");
    if (name != nullptr && name->text == "Camera") {
      cam = c;
      break;
    }
  }
  if (cameras.size() > 1) {
    const internal::XmlElement* name = cam->Child("name");
    notes->push_back("camera: " + path + " has " +
                     std::to_string(cameras.size()) +
                     " <camera> entries; used '" +
                     (name ? name->text : std::string("(unnamed)")) +
                     "' (ViSP's default name 'Camera', else the first)");
  }
  auto read_number = [&](const internal::XmlElement* parent,
                         const char* key,
                         bool required,
                         double* value) {
    const internal::XmlElement* e = parent->Child(key);
    if (e == nullptr) {
      if (required) {
        *error = Where(path, parent->line) + ": <" + parent->name +
                 "> has no <" + key + ">";
      }
      return !required;
    }
    if (!internal::ParseDouble(e->text, value)) {
      *error = Where(path, e->line) + ": <" + key + "> '" + e->text +
               "' is not a number";
      return false;
    }
    return true;
  };
  double width = 0.0, height = 0.0;
  if (!read_number(cam, "image_width", false, &width) ||
      !read_number(cam, "image_height", false, &height)) {
    return false;
  }
  camera->width = int(width);
  camera->height = int(height);

  const internal::XmlElement* without = nullptr;
  const internal::XmlElement* with = nullptr;
  std::vector<std::string> unsupported;
  for (const internal::XmlElement* model : cam->Children("model")) {
    const internal::XmlElement* type = model->Child("type");
    const std::string t = type ? type->text : "";
    if (t == "perspectiveProjWithoutDistortion") {
      without = model;
    } else if (t == "perspectiveProjWithDistortion") {
      with = model;
    } else {
      unsupported.push_back(t.empty() ? "(no type)" : t);
    }
  }
  for (const std::string& t : unsupported) {
    notes->push_back("camera: could not map ViSP projection model '" + t +
                     "' of " + path + " (ignored)");
  }
  const internal::XmlElement* model = with ? with : without;
  if (model == nullptr) {
    *error = Where(path, cam->line) +
             ": no perspectiveProjWithoutDistortion or "
             "perspectiveProjWithDistortion <model>";
    return false;
  }
  if (!read_number(model, "px", true, &camera->fx) ||
      !read_number(model, "py", true, &camera->fy) ||
      !read_number(model, "u0", true, &camera->cx) ||
      !read_number(model, "v0", true, &camera->cy)) {
    return false;
  }
  if (!(camera->fx > 0.0 && camera->fy > 0.0)) {
    *error = Where(path, model->line) + ": px and py must be positive";
    return false;
  }
  std::ostringstream s;
  s << "camera: " << path << ": ";
  if (with != nullptr) {
    double kud = 0.0, kdu = 0.0;
    if (!read_number(with, "kud", true, &kud) ||
        !read_number(with, "kdu", false, &kdu)) {
      return false;
    }
    if (kud == 0.0) {
      camera->model = CameraModelType::kPinhole;
      camera->distortion.clear();
      s << "perspectiveProjWithDistortion with kud = 0 -> pinhole "
           "fx=px fy=py cx=u0 cy=v0 (no distortion)";
    } else {
      camera->model = CameraModelType::kOpenCv;
      camera->distortion = {kud, 0.0, 0.0, 0.0};
      s << "perspectiveProjWithDistortion -> opencv with k1 = kud = " << kud
        << ", k2 = p1 = p2 = 0 (ViSP's u = u0 + px x (1 + kud r^2) is "
           "OpenCV's radial term exactly)";
    }
    s << "; kdu = " << kdu
      << " (ViSP's approximate pixel->metre inverse) dropped";
    if (without != nullptr) {
      s << "; the perspectiveProjWithoutDistortion parameters (a different "
           "px py u0 v0 fit) are not used";
    }
  } else {
    camera->model = CameraModelType::kPinhole;
    camera->distortion.clear();
    s << "perspectiveProjWithoutDistortion -> pinhole fx=px fy=py cx=u0 "
         "cy=v0";
  }
  notes->push_back(s.str());
  return true;
}

struct VispFiles {
  std::map<long, std::string> poses;  // index -> file name
  std::map<long, std::string> camera_poses;
  std::map<long, std::string> images;
  std::string pose_prefix;
};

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
  const std::vector<std::string> files = internal::ListFiles(dir);

  const std::regex pose_re(R"(^(.*)pose_(rPe|fPe)_([0-9]+)\.yaml$)");
  const std::regex cpo_re(R"(^(.*)pose_cPo_([0-9]+)\.yaml$)");
  const std::regex image_re(R"(^(.*)image-([0-9]+)\.([A-Za-z]+)$)");
  VispFiles found;
  std::map<long, std::string> image_prefix;
  std::vector<std::string> xml_files, target_files;
  bool saw_fpe = false;
  for (const std::string& name : files) {
    std::smatch m;
    if (std::regex_match(name, m, pose_re)) {
      const long index = std::stol(m[3].str());
      if (m[2].str() == "fPe") saw_fpe = true;
      auto it = found.poses.find(index);
      if (it != found.poses.end()) {
        // pose_rPe wins over the older pose_fPe name of the same index.
        if (m[2].str() == "fPe") continue;
        if (it->second.find("pose_rPe_") != std::string::npos) {
          *error = JoinPath(dir, name) + ": robot pose index " +
                   std::to_string(index) + " also given by " + it->second;
          return false;
        }
      }
      found.poses[index] = name;
      found.pose_prefix = m[1].str();
    } else if (std::regex_match(name, m, cpo_re)) {
      found.camera_poses[std::stol(m[2].str())] = name;
    } else if (std::regex_match(name, m, image_re) &&
               internal::IsImageExtension(m[3].str())) {
      const long index = std::stol(m[2].str());
      if (found.images.count(index) && image_prefix[index] == m[1].str()) {
        *error = JoinPath(dir, name) + ": image index " +
                 std::to_string(index) + " also given by " +
                 found.images[index];
        return false;
      }
      if (!found.images.count(index) || m[1].str() == found.pose_prefix) {
        found.images[index] = name;
        image_prefix[index] = m[1].str();
      }
    } else if (internal::Extension(name) == "xml") {
      xml_files.push_back(name);
    } else if (internal::Extension(name) == "txt" ||
               internal::Extension(name) == "cfg") {
      target_files.push_back(name);
    }
  }
  if (found.poses.empty()) {
    *error = dir +
             ": no [prefix]pose_rPe_N.yaml (or pose_fPe_N.yaml) robot "
             "pose files";
    return false;
  }
  notes->push_back(
      "robot poses: " + std::to_string(found.poses.size()) + " ViSP " +
      (saw_fpe ? "pose_rPe/pose_fPe" : "pose_rPe") +
      " vpPoseVector files [tx ty tz tux tuy tuz] = rMe, the end-effector "
      "(flange) in the robot base: base_from_flange, taken as is; metres, "
      "theta-u (axis * angle) radians");

  // Camera.
  Dataset& d = *dataset;
  if (!xml_files.empty()) {
    std::string xml = xml_files.front();
    for (const std::string& name : xml_files) {
      if (internal::ToLower(name).find("camera") != std::string::npos) {
        xml = name;
        break;
      }
    }
    if (xml_files.size() > 1) {
      notes->push_back("camera: several .xml files, used " + xml);
    }
    CameraModel camera;
    if (!ParseVispCamera(JoinPath(dir, xml), &camera, notes, error)) {
      return false;
    }
    d.camera = camera;
  } else {
    notes->push_back(
        "camera: no ViSP camera .xml found; intrinsics left to be calibrated "
        "from the images");
  }

  // Target.
  bool is_apriltag = false;
  for (const std::string& name : target_files) {
    TargetSpec target;
    bool found_target = false, apriltag = false;
    if (!ParseVispTarget(JoinPath(dir, name),
                         &target,
                         &apriltag,
                         notes,
                         &found_target,
                         error)) {
      return false;
    }
    if (found_target) {
      if (d.target.has_value()) {
        notes->push_back("target: also described by " + name +
                         " (ignored; the first one is used)");
        continue;
      }
      d.target = target;
      is_apriltag = apriltag;
    }
  }
  if (!d.target.has_value()) {
    notes->push_back(
        "target: no target description (chessboard-data.txt, "
        "apriltag-data.txt or .cfg) found; set `target` before detection");
  }

  // Setup: ViSP's data folders say it in their name; otherwise the tutorials'
  // habit (chessboard on the table, AprilTag on the effector).
  const std::string lower_dir = internal::ToLower(dir);
  if (options.setup.has_value()) {
    d.setup = *options.setup;
    notes->push_back(std::string("setup: ") + SetupName(d.setup) + " (given)");
  } else if (lower_dir.find("eye-to-hand") != std::string::npos ||
             lower_dir.find("eye_to_hand") != std::string::npos) {
    d.setup = Setup::kEyeToHand;
    notes->push_back("setup: eye_to_hand (from the folder name)");
  } else if (lower_dir.find("eye-in-hand") != std::string::npos ||
             lower_dir.find("eye_in_hand") != std::string::npos) {
    d.setup = Setup::kEyeInHand;
    notes->push_back("setup: eye_in_hand (from the folder name)");
  } else {
    d.setup = is_apriltag ? Setup::kEyeToHand : Setup::kEyeInHand;
    notes->push_back(std::string("setup: ") + SetupName(d.setup) +
                     " (guessed from the target: the ViSP tutorials put the "
                     "AprilTag on the effector and the chessboard on the "
                     "table; override if wrong)");
  }

  // Samples.
  int image_w = 0, image_h = 0;
  std::vector<long> without_data;
  for (const auto& [index, name] : found.poses) {
    Sample sample;
    sample.id = std::to_string(index);
    Rigid3d base_from_flange;
    if (!ReadVispPose(JoinPath(dir, name), &base_from_flange, error)) {
      return false;
    }
    sample.base_from_flange = base_from_flange;
    auto image = found.images.find(index);
    if (image != found.images.end()) {
      sample.image = JoinPath(dir, image->second);
      if (image_w == 0) {
        internal::ReadImageSize(sample.image, &image_w, &image_h);
      }
    }
    auto cpo = found.camera_poses.find(index);
    if (cpo != found.camera_poses.end()) {
      Rigid3d camera_from_target;
      if (!ReadVispPose(
              JoinPath(dir, cpo->second), &camera_from_target, error)) {
        return false;
      }
      sample.camera_from_target = camera_from_target;
    }
    if (sample.image.empty() && !sample.camera_from_target.has_value()) {
      without_data.push_back(index);
    }
    d.samples.push_back(sample);
  }
  if (!found.camera_poses.empty()) {
    notes->push_back(
        "target poses: " + std::to_string(found.camera_poses.size()) +
        " pose_cPo files = cMo, the target in the camera: "
        "camera_from_target, taken as is");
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
  if (image_w > 0) {
    if (!d.camera.has_value()) {
      d.camera = CameraModel();
      d.camera->model = CameraModelType::kOpenCv;
    }
    if (d.camera->width == 0) {
      d.camera->width = image_w;
      d.camera->height = image_h;
    } else if (d.camera->width != image_w || d.camera->height != image_h) {
      notes->push_back("warning: the camera file is for " +
                       std::to_string(d.camera->width) + "x" +
                       std::to_string(d.camera->height) +
                       " images but the images are " + std::to_string(image_w) +
                       "x" + std::to_string(image_h));
    }
  }
  notes->push_back("units: metres and radians (ViSP's)");
  return true;
}

}  // namespace handeye
