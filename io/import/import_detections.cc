// `handeye import --from=detections`: 2-D detections with their object
// points in one YAML or JSON file (also cv::FileStorage YAML), as scripts
// around cv::calibrateCamera write them. The accepted keys are listed in
// README.md ("Bring your own data"):
//
//   setup: eye_in_hand                 # optional (or ImportOptions::setup)
//   length_unit: m                     # optional: m | mm
//   image_size: [1280, 1024]           # or image_width + image_height
//   camera_matrix: [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]   # or K, or 9
//                                      # numbers, or intrinsics: [fx, fy, cx, cy]
//   distortion: [k1, k2, p1, p2, k3]   # or dist_coeffs; 0, 4, 5 or 8 values
//   object_points: [[x, y, z], ...]    # once; [x, y] means z = 0
//   views:
//     - id: "000"                      # optional, default the index
//       image: images/000.png          # optional, relative to this file
//       image_points: [[u, v], ...]    # one per object point, or with
//       ids: [0, 1, ...]               #   the object point of each
//       base_from_flange: {rvec: [..], tvec: [..]}   # or a 4x4 matrix;
//       # gripper2base (the same), flange_from_base / base2gripper (inverted)
//
// -> a `points` target (id = index in object_points) and samples with
// corners; translations and object points scaled to metres.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "core/rotation.h"
#include "io/import/importers.h"
#include "io/import/internal/import_rotation.h"
#include "io/import/internal/import_util.h"
#include "io/import/internal/opencv_yaml.h"

namespace handeye {
namespace {

using internal::LineOf;
using internal::Where;

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  bool Matrix(const YAML::Node& node, const std::string& key,
              Eigen::MatrixXd* m, std::string* error) const {
    return internal::ReadMatrix(node, file_, key, m, error);
  }
  const std::string& file() const { return file_; }
  std::string At(const YAML::Node& node, const std::string& key) const {
    return Where(file_, LineOf(node)) + ": '" + key + "'";
  }

  // A hand pose {rvec, tvec}, {matrix: 4x4}, or a 4x4 / 3x4 / 16 numbers.
  bool Pose(const YAML::Node& node, const std::string& key, double scale,
            Rigid3d* pose, std::string* error) const {
    if (node.IsMap() && node["rvec"] && node["tvec"]) {
      Eigen::MatrixXd r, t;
      if (!Matrix(node["rvec"], key + ".rvec", &r, error) ||
          !Matrix(node["tvec"], key + ".tvec", &t, error)) {
        return false;
      }
      if (r.size() != 3 || t.size() != 3) {
        *error = At(node, key) + ": rvec and tvec need 3 values each";
        return false;
      }
      const Eigen::Vector3d rv(r(0), r(1), r(2)), tv(t(0), t(1), t(2));
      *pose = Rigid3d(Eigen::Quaterniond(ExpSO3(rv)), tv * scale);
      return true;
    }
    const YAML::Node m_node =
        node.IsMap() && node["matrix"] ? node["matrix"] : node;
    Eigen::MatrixXd m;
    if (!Matrix(m_node, key, &m, error)) return false;
    if (m.size() == 16 || m.size() == 12) {
      const Eigen::MatrixXd flat = m;
      m.resize(flat.size() / 4, 4);
      for (int i = 0; i < flat.size(); ++i) {
        m(i / 4, i % 4) = flat(i / flat.cols(), i % flat.cols());
      }
    } else {
      *error = At(node, key) +
               ": expected {rvec, tvec}, a 4x4 matrix or {matrix: 4x4}";
      return false;
    }
    Eigen::Matrix3d rotation;
    double deviation = 0.0;
    std::string why;
    if (!internal::CheckedRotation(m.block<3, 3>(0, 0), &rotation, &deviation,
                                   &why)) {
      *error = At(node, key) + ": " + why;
      return false;
    }
    *pose = Rigid3d::FromRotationTranslation(
        rotation, Eigen::Vector3d(m.block<3, 1>(0, 3)) * scale);
    return true;
  }

 private:
  std::string file_;
};

// The value of the first of `keys` in `map`: true with `*node` bound to it
// and `*used` set to the key. (Missing keys give undefined nodes that
// yaml-cpp refuses to rebind, hence the out-parameter.)
bool Lookup(const YAML::Node& map, std::initializer_list<const char*> keys,
            std::string* used, YAML::Node* node) {
  for (const char* key : keys) {
    if (map[key]) {
      *used = key;
      node->reset(map[key]);
      return true;
    }
  }
  return false;
}

// length_unit (m or mm) as metres per file unit; ImportOptions'
// metres_per_unit wins when given.
bool ReadLengthScale(const YAML::Node& root, const ImportOptions& options,
                     const Reader& reader, double* scale, std::string* error) {
  *scale = options.metres_per_unit.value_or(1.0);
  if (root["length_unit"]) {
    const std::string unit = root["length_unit"].Scalar();
    if (unit == "mm") {
      *scale = options.metres_per_unit.value_or(1e-3);
    } else if (unit != "m") {
      *error = reader.At(root["length_unit"], "length_unit") +
               ": expected m or mm, got '" + unit + "'";
      return false;
    }
  }
  return true;
}

// ImportOptions::setup, else the file's `setup`, else eye_in_hand.
bool ReadSetup(const YAML::Node& root, const ImportOptions& options,
               const Reader& reader, Setup* setup, std::string* error) {
  *setup = options.setup.value_or(Setup::kEyeInHand);
  if (root["setup"] && !options.setup) {
    if (!ParseSetup(root["setup"].Scalar(), setup)) {
      *error = reader.At(root["setup"], "setup") +
               ": expected eye_in_hand or eye_to_hand";
      return false;
    }
  }
  return true;
}

// image_size (or image_width + image_height), else the size of
// options.camera; an image without a valid size is an error.
bool ReadCameraSize(const YAML::Node& root, const ImportOptions& options,
                    const Reader& reader, CameraModel* camera,
                    std::string* error) {
  std::string key;
  Eigen::MatrixXd m;
  YAML::Node size;
  if (Lookup(root, {"image_size", "imageSize"}, &key, &size)) {
    if (!reader.Matrix(size, key, &m, error)) return false;
    if (m.size() != 2) {
      *error = reader.At(size, key) + ": expected [width, height]";
      return false;
    }
    camera->width = int(m(0));
    camera->height = int(m(m.size() - 1));
  } else if (root["image_width"] && root["image_height"]) {
    double w = 0, h = 0;
    internal::ParseDouble(root["image_width"].Scalar(), &w);
    internal::ParseDouble(root["image_height"].Scalar(), &h);
    camera->width = int(w);
    camera->height = int(h);
  }
  const bool size_in_file = camera->width > 0 || camera->height > 0;
  const bool size_given = options.camera.has_value() &&
                          options.camera->width > 0 &&
                          options.camera->height > 0;
  if (!size_in_file && size_given) {
    // --camera_width / --camera_height: the size the file does not give
    // (the generic camera override in importers.cc then applies it).
    camera->width = options.camera->width;
    camera->height = options.camera->height;
  } else if (camera->width <= 0 || camera->height <= 0 ||
             camera->width > 100000 || camera->height > 100000) {
    *error = reader.file() + (size_in_file ? ": invalid image size" :
                                             ": missing image size") +
             " (image_size: [width, height], or image_width and "
             "image_height; or the flags --camera_width and "
             "--camera_height)";
    return false;
  }
  return true;
}

// camera_matrix (a pinhole 3x3: no skew, last row [0, 0, 1]) or
// intrinsics [fx, fy, cx, cy]; neither leaves the intrinsics unset.
bool ReadCameraMatrix(const YAML::Node& root, const Reader& reader,
                      CameraModel* camera, std::string* error) {
  std::string key;
  Eigen::MatrixXd m;
  YAML::Node k, in;
  if (Lookup(root, {"camera_matrix", "K", "cameraMatrix"}, &key, &k)) {
    if (!reader.Matrix(k, key, &m, error)) return false;
    if (m.size() != 9) {
      *error = reader.At(k, key) + ": expected a 3x3 matrix";
      return false;
    }
    Eigen::MatrixXd k3 = m;
    k3.resize(3, 3);
    for (int i = 0; i < 9; ++i) k3(i / 3, i % 3) = m(i / m.cols(), i % m.cols());
    if (std::abs(k3(1, 0)) > 1e-9 || std::abs(k3(2, 0)) > 1e-9 ||
        std::abs(k3(2, 1)) > 1e-9 || std::abs(k3(2, 2) - 1.0) > 1e-9 ||
        std::abs(k3(0, 1)) > 1e-9 * std::abs(k3(0, 0))) {
      *error = reader.At(k, key) + ": not a pinhole camera matrix: expected "
               "[[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (no skew, last row "
               "[0, 0, 1])";
      return false;
    }
    camera->fx = k3(0, 0), camera->fy = k3(1, 1);
    camera->cx = k3(0, 2), camera->cy = k3(1, 2);
  } else if (Lookup(root, {"intrinsics"}, &key, &in)) {
    if (!reader.Matrix(in, key, &m, error)) return false;
    if (m.size() != 4) {
      *error = reader.At(in, key) + ": expected [fx, fy, cx, cy]";
      return false;
    }
    camera->fx = m(0), camera->fy = m(1), camera->cx = m(2), camera->cy = m(3);
  }
  return true;
}

// distortion: 0, 4, 5 or 8 OpenCV coefficients.
bool ReadDistortion(const YAML::Node& root, const Reader& reader,
                    CameraModel* camera, std::string* error) {
  std::string key;
  Eigen::MatrixXd m;
  YAML::Node dist;
  if (Lookup(root, {"distortion", "dist_coeffs", "distCoeffs",
                    "distortion_coefficients"}, &key, &dist)) {
    if (!reader.Matrix(dist, key, &m, error)) return false;
    const int n = int(m.size());
    if (n != 0 && n != 4 && n != 5 && n != 8) {
      *error = reader.At(dist, key) + ": expected 4, 5 or 8 coefficients "
               "(k1 k2 p1 p2 [k3 [k4 k5 k6]]), got " + std::to_string(n);
      return false;
    }
    for (int i = 0; i < n; ++i) {
      camera->distortion.push_back(m(i / m.cols(), i % m.cols()));
    }
  }
  return true;
}

// The camera: its size, intrinsics and distortion (pinhole without
// distortion coefficients, else OpenCV).
bool ReadCamera(const YAML::Node& root, const ImportOptions& options,
                const Reader& reader, CameraModel* camera, std::string* error) {
  if (!ReadCameraSize(root, options, reader, camera, error) ||
      !ReadCameraMatrix(root, reader, camera, error) ||
      !ReadDistortion(root, reader, camera, error)) {
    return false;
  }
  camera->model = camera->distortion.empty() ? CameraModelType::kPinhole
                                             : CameraModelType::kOpenCv;
  return true;
}

// object_points as a `points` target, scaled to metres ([x, y]: z = 0).
bool ReadObjectPoints(const YAML::Node& root, const Reader& reader,
                      double scale, TargetSpec* target, std::string* error) {
  std::string key;
  Eigen::MatrixXd m;
  YAML::Node points;
  if (!Lookup(root, {"object_points", "objectPoints"}, &key, &points)) {
    *error = reader.file() + ": missing 'object_points' ([[x, y, z], ...])";
    return false;
  }
  if (!reader.Matrix(points, key, &m, error)) return false;
  if ((m.cols() != 3 && m.cols() != 2) || m.rows() < 4) {
    *error = reader.At(points, key) +
             ": expected at least 4 points of [x, y, z] (or [x, y])";
    return false;
  }
  target->type = TargetType::kPoints;
  for (int i = 0; i < m.rows(); ++i) {
    target->points.push_back(
        Eigen::Vector3d(m(i, 0), m(i, 1), m.cols() == 3 ? m(i, 2) : 0.0) *
        scale);
  }
  return true;
}

// A view's hand pose as base_from_flange: base_from_flange / gripper2base
// as given, flange_from_base / base2gripper inverted; one of the two
// directions only.
bool ReadHandPose(const YAML::Node& view, const std::string& vkey,
                  const Reader& reader, double scale,
                  Rigid3d* base_from_flange, std::string* error) {
  bool invert = false;
  std::string key;
  YAML::Node pose;
  bool found = Lookup(view, {"base_from_flange", "gripper2base"}, &key, &pose);
  std::string other_key;
  YAML::Node other;
  if (found &&
      Lookup(view, {"flange_from_base", "base2gripper"}, &other_key, &other)) {
    *error = reader.At(view, vkey) + ": both '" + key + "' and '" +
             other_key + "' (the two directions of the hand pose): give "
             "one";
    return false;
  }
  if (!found) {
    found = Lookup(view, {"flange_from_base", "base2gripper"}, &key, &pose);
    invert = true;
  }
  if (!found) {
    *error = reader.At(view, vkey) + ": no hand pose (base_from_flange or "
             "gripper2base; flange_from_base or base2gripper)";
    return false;
  }
  Rigid3d hand;
  if (!reader.Pose(pose, vkey + "." + key, scale, &hand, error)) {
    return false;
  }
  *base_from_flange = invert ? hand.Inverse() : hand;
  return true;
}

// The object point of each image point: the view's `ids` (indices of
// object_points), else all of them in order.
bool ReadPointIds(const YAML::Node& view, const std::string& vkey,
                  const Reader& reader, const TargetSpec& target,
                  std::vector<int>* point_ids, std::string* error) {
  if (view["ids"]) {
    Eigen::MatrixXd id_matrix;
    if (!reader.Matrix(view["ids"], vkey + ".ids", &id_matrix, error)) {
      return false;
    }
    for (int i = 0; i < id_matrix.size(); ++i) {
      const double id = id_matrix(i / id_matrix.cols(),
                                  i % id_matrix.cols());
      if (id < 0 || id >= double(target.points.size()) ||
          id != double(int(id))) {
        *error = reader.At(view["ids"], vkey + ".ids") + ": id " +
                 std::to_string(id) + " is not an index of object_points";
        return false;
      }
      point_ids->push_back(int(id));
    }
  } else {
    for (int i = 0; i < int(target.points.size()); ++i) {
      point_ids->push_back(i);
    }
  }
  return true;
}

// A view's image_points as corners, one per id of ReadPointIds.
bool ReadViewCorners(const YAML::Node& view, const std::string& vkey,
                     const Reader& reader, const TargetSpec& target,
                     Sample* sample, std::string* error) {
  std::string key;
  Eigen::MatrixXd m;
  YAML::Node image_points;
  if (!Lookup(view, {"image_points", "imagePoints"}, &key, &image_points)) {
    *error = reader.At(view, vkey) + ": missing 'image_points'";
    return false;
  }
  if (!reader.Matrix(image_points, vkey + "." + key, &m, error)) {
    return false;
  }
  if (m.cols() != 2) {
    *error = reader.At(image_points, vkey + "." + key) +
             ": expected [[u, v], ...]";
    return false;
  }
  std::vector<int> point_ids;
  if (!ReadPointIds(view, vkey, reader, target, &point_ids, error)) {
    return false;
  }
  if (int(point_ids.size()) != m.rows()) {
    *error = reader.At(image_points, vkey + "." + key) + ": " +
             std::to_string(m.rows()) + " image points for " +
             std::to_string(point_ids.size()) +
             (view["ids"] ? " ids" : " object points (give 'ids' for a "
                                     "partial view)");
    return false;
  }
  std::set<int> seen;
  for (int i = 0; i < m.rows(); ++i) {
    if (!seen.insert(point_ids[i]).second) {
      *error = reader.At(view["ids"], vkey + ".ids") + ": id " +
               std::to_string(point_ids[i]) + " repeats";
      return false;
    }
    sample->corners.push_back(
        CornerObservation{point_ids[i], Eigen::Vector2d(m(i, 0), m(i, 1))});
  }
  return true;
}

// views[v] as a sample: its id (unique in `ids`, default the index), image
// (relative to the file), hand pose and corners.
bool ReadView(const YAML::Node& view, size_t v, const Reader& reader,
              double scale, const TargetSpec& target,
              std::set<std::string>* ids, Sample* sample, std::string* error) {
  const std::string vkey = "views[" + std::to_string(v) + "]";
  if (!view.IsMap()) {
    *error = reader.At(view, vkey) + ": expected a map";
    return false;
  }
  sample->id = view["id"] ? view["id"].Scalar() : std::to_string(v);
  if (sample->id.empty() || !ids->insert(sample->id).second) {
    *error = reader.At(view, vkey) + ": id '" + sample->id +
             "' is empty or repeats";
    return false;
  }
  if (view["image"]) {
    sample->image = internal::JoinPath(internal::ParentPath(reader.file()),
                                       view["image"].Scalar());
  }
  Rigid3d base_from_flange;
  if (!ReadHandPose(view, vkey, reader, scale, &base_from_flange, error)) {
    return false;
  }
  sample->base_from_flange = base_from_flange;
  return ReadViewCorners(view, vkey, reader, target, sample, error);
}

}  // namespace

bool ImportDetections(const std::string& in_path,
                      const ImportOptions& options,
                      Dataset* dataset,
                      std::vector<std::string>* notes,
                      std::string* error) {
  const std::string file = internal::AbsolutePath(in_path);
  std::string text;
  if (!internal::ReadTextFile(file, &text, error)) return false;
  YAML::Node root;
  if (!internal::LoadOpenCvYaml(text, file, &root, error)) return false;
  const Reader reader(file);
  try {
    if (!root.IsMap()) {
      *error = file + ": expected a map with object_points and views";
      return false;
    }
    Dataset& d = *dataset;
    double scale = 1.0;
    if (!ReadLengthScale(root, options, reader, &scale, error) ||
        !ReadSetup(root, options, reader, &d.setup, error)) {
      return false;
    }
    CameraModel camera;
    if (!ReadCamera(root, options, reader, &camera, error)) return false;
    d.camera = camera;
    TargetSpec target;
    if (!ReadObjectPoints(root, reader, scale, &target, error)) return false;
    d.target = target;
    const YAML::Node views = root["views"];
    if (!views || !views.IsSequence() || views.size() == 0) {
      *error = file + ": missing 'views' (a list of image_points and a hand "
                      "pose per view)";
      return false;
    }
    std::set<std::string> ids;
    for (size_t v = 0; v < views.size(); ++v) {
      Sample sample;
      if (!ReadView(views[v], v, reader, scale, target, &ids, &sample,
                    error)) {
        return false;
      }
      d.samples.push_back(sample);
    }
    notes->push_back(
        "detections: " + std::to_string(d.samples.size()) + " views, " +
        std::to_string(target.points.size()) +
        " object points as a 'points' target; hand poses base_from_flange; "
        "lengths scaled by " + std::to_string(scale) + " to metres");
    notes->push_back(
        std::string("camera: ") + std::to_string(camera.width) + "x" +
        std::to_string(camera.height) +
        (camera.HasIntrinsics() ? ", intrinsics given"
                                : ", no intrinsics (to be calibrated)") +
        ", " + std::to_string(camera.distortion.size()) +
        " distortion coefficients");
    notes->push_back(std::string("setup: ") + SetupName(d.setup));
  } catch (const YAML::Exception& e) {
    *error = Where(file, e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  return true;
}

}  // namespace handeye
