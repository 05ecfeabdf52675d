#include "io/formats/camera_file.h"

#include <cmath>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "core/limits.h"
#include "core/rotation.h"
#include "io/formats/input_file.h"

namespace handeye {
namespace {

// Errors inside the readers: "<key>: message", prefixed with the path.
struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void Fail(const std::string& key, const std::string& message) {
  throw FileError(key + ": " + message);
}

double Number(const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) Fail(key, "expected a number");
  try {
    size_t used = 0;
    const double v = std::stod(node.Scalar(), &used);
    if (used != node.Scalar().size() || !std::isfinite(v)) throw 0;
    return v;
  } catch (...) {
    Fail(key, "expected a number, got '" + node.Scalar() + "'");
  }
}

// A flat list of numbers from a sequence (nested or not) or a matrix map
// {rows, cols, data} (ROS, and OpenCV's !!opencv-matrix).
std::vector<double> Numbers(const YAML::Node& node, const std::string& key) {
  std::vector<double> out;
  if (node.IsMap()) {
    if (!node["data"]) Fail(key, "a matrix needs 'data'");
    out = Numbers(node["data"], key + ".data");
    if (node["rows"] && node["cols"]) {
      const double n = Number(node["rows"], key + ".rows") *
                       Number(node["cols"], key + ".cols");
      if (n != static_cast<double>(out.size())) {
        Fail(key, "rows x cols does not match the " +
                      std::to_string(out.size()) + " data values");
      }
    }
    return out;
  }
  if (!node.IsSequence()) Fail(key, "expected a list of numbers");
  for (size_t i = 0; i < node.size(); ++i) {
    if (node[i].IsSequence()) {
      const std::vector<double> row = Numbers(node[i], key);
      out.insert(out.end(), row.begin(), row.end());
    } else {
      out.push_back(Number(node[i], key + "[" + std::to_string(i) + "]"));
    }
  }
  return out;
}

void SetIntrinsics(const std::vector<double>& k, const std::string& key,
                   CameraModel* camera) {
  if (!(k[0] > 0.0 && k[1] > 0.0)) {
    Fail(key, "fx and fy must be positive");
  }
  camera->fx = k[0];
  camera->fy = k[1];
  camera->cx = k[2];
  camera->cy = k[3];
}

void SetSize(double width, double height, const std::string& key,
             CameraModel* camera) {
  if (!(width >= 1 && height >= 1 && width <= kMaxImageSidePx &&
        height <= kMaxImageSidePx) ||
      width != std::floor(width) || height != std::floor(height)) {
    Fail(key, "invalid image size");
  }
  camera->width = static_cast<int>(width);
  camera->height = static_cast<int>(height);
}

CameraFileCamera KalibrCamera(const YAML::Node& node, const std::string& id) {
  CameraFileCamera out;
  out.id = id;
  CameraModel& c = out.model;
  const auto required = [&](const char* name) {
    if (!node[name]) Fail(id, std::string("missing '") + name + "'");
    return node[name];
  };
  const std::string model = required("camera_model").Scalar();
  const std::string distortion =
      node["distortion_model"] ? node["distortion_model"].Scalar() : "none";
  std::vector<double> k = Numbers(required("intrinsics"), id + ".intrinsics");
  const std::vector<double> d =
      node["distortion_coeffs"]
          ? Numbers(node["distortion_coeffs"], id + ".distortion_coeffs")
          : std::vector<double>();
  // Kalibr puts the projection's own parameters before fu fv pu pv.
  const size_t extra = model == "pinhole" ? 0 : model == "omni" ? 1 : 2;
  if (model != "pinhole" && model != "omni" && model != "ds" &&
      model != "eucm") {
    Fail(id + ".camera_model", "'" + model +
                                   "' is not one handeye reads (pinhole, "
                                   "omni, ds, eucm)");
  }
  if (k.size() != 4 + extra) {
    Fail(id + ".intrinsics", "expected " + std::to_string(4 + extra) +
                                 " values for camera_model " + model);
  }
  const std::vector<double> own(k.begin(), k.begin() + extra);
  SetIntrinsics({k[extra], k[extra + 1], k[extra + 2], k[extra + 3]},
                id + ".intrinsics", &c);
  const size_t want = distortion == "radtan"        ? 4
                      : distortion == "equidistant" ? 4
                      : distortion == "none"        ? 0
                                                    : 99;
  if (want == 99) {
    Fail(id + ".distortion_model", "'" + distortion +
                                       "' is not one handeye reads (radtan, "
                                       "equidistant, none)");
  }
  if (d.size() != want) {
    Fail(id + ".distortion_coeffs", "expected " + std::to_string(want) +
                                        " values for " + distortion);
  }
  if (model == "pinhole") {
    c.model = distortion == "none"     ? CameraModelType::kPinhole
              : distortion == "radtan" ? CameraModelType::kOpenCv
                                       : CameraModelType::kKannalaBrandt;
    c.distortion = d;
  } else if (model == "omni" && distortion != "equidistant") {
    c.model = CameraModelType::kMei;
    c.distortion = {own[0], 0.0, 0.0, 0.0, 0.0};
    for (size_t i = 0; i < d.size(); ++i) c.distortion[1 + i] = d[i];
  } else if ((model == "ds" || model == "eucm") && distortion == "none") {
    c.model = model == "ds" ? CameraModelType::kDoubleSphere
                            : CameraModelType::kEucm;
    c.distortion = own;
  } else {
    Fail(id, "camera_model " + model + " with distortion_model " +
                 distortion + " has no handeye model");
  }
  if (node["resolution"]) {
    const std::vector<double> r =
        Numbers(node["resolution"], id + ".resolution");
    if (r.size() != 2) Fail(id + ".resolution", "expected [width, height]");
    SetSize(r[0], r[1], id + ".resolution", &c);
  }
  if (node["T_cn_cnm1"]) {
    const std::vector<double> m = Numbers(node["T_cn_cnm1"], id + ".T_cn_cnm1");
    if (m.size() != 16) Fail(id + ".T_cn_cnm1", "expected a 4x4 matrix");
    Eigen::Matrix3d r;
    Eigen::Vector3d t;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) r(i, j) = m[4 * i + j];
      t[i] = m[4 * i + 3];
    }
    if (!((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6) ||
        !(r.determinant() > 0.0)) {
      Fail(id + ".T_cn_cnm1", "the rotation is not orthonormal");
    }
    out.this_from_previous =
        Rigid3d::FromRotationTranslation(Orthonormalize(r), t);
  }
  return out;
}

// ROS camera_info and OpenCV FileStorage: camera_matrix,
// distortion_coefficients (and ROS' distortion_model).
CameraFileCamera MatrixCamera(const YAML::Node& root) {
  CameraFileCamera out;
  out.id = "camera";
  CameraModel& c = out.model;
  const std::vector<double> k = Numbers(root["camera_matrix"], "camera_matrix");
  if (k.size() != 9 || k[1] != 0.0 || k[3] != 0.0 || k[6] != 0.0 ||
      k[7] != 0.0 || k[8] != 1.0) {
    Fail("camera_matrix",
         "expected [fx, 0, cx, 0, fy, cy, 0, 0, 1] (no skew)");
  }
  SetIntrinsics({k[0], k[4], k[2], k[5]}, "camera_matrix", &c);
  std::vector<double> d;
  for (const char* key : {"distortion_coefficients", "D"}) {
    if (root[key]) {
      d = Numbers(root[key], key);
      break;
    }
  }
  const std::string model =
      root["distortion_model"] ? root["distortion_model"].Scalar() : "";
  if (model == "equidistant" || model == "fisheye") {
    if (d.size() != 4) Fail("distortion_coefficients", "expected k1..k4");
    c.model = CameraModelType::kKannalaBrandt;
  } else if (model.empty() || model == "plumb_bob" ||
             model == "rational_polynomial") {
    // ROS' plumb_bob is OpenCV's 5, rational_polynomial 8; trailing
    // thin-prism or tilt terms (12, 14) must be zero.
    const size_t keep = d.size() >= 8 ? 8 : d.size();
    for (size_t i = keep; i < d.size(); ++i) {
      if (d[i] != 0.0) {
        Fail("distortion_coefficients",
             "thin-prism and tilt terms (past k6) are not modelled");
      }
    }
    d.resize(keep);
    if (!IsValidDistortionSize(CameraModelType::kOpenCv, d.size(), nullptr)) {
      Fail("distortion_coefficients", "expected 4, 5 or 8 values");
    }
    bool zero = true;
    for (double v : d) zero = zero && v == 0.0;
    c.model = zero && model.empty() ? CameraModelType::kPinhole
                                    : CameraModelType::kOpenCv;
    if (c.model == CameraModelType::kPinhole) d.clear();
  } else {
    Fail("distortion_model", "'" + model +
                                 "' is not one handeye reads (plumb_bob, "
                                 "rational_polynomial, equidistant)");
  }
  c.distortion = d;
  if (root["image_width"] && root["image_height"]) {
    SetSize(Number(root["image_width"], "image_width"),
            Number(root["image_height"], "image_height"), "image_width", &c);
  }
  return out;
}

}  // namespace

bool ReadCameraFile(const std::string& path, CameraFile* file,
                    std::string* error) {
  std::string text;
  if (!ReadInputFile(path, kMaxInputFileBytes, &text, error)) return false;
  const bool opencv = text.rfind("%YAML:", 0) == 0 ||
                      text.find("!!opencv-matrix") != std::string::npos;
  // OpenCV writes "%YAML:1.0", a directive yaml-cpp does not know.
  if (text.rfind("%YAML:", 0) == 0) text = text.substr(text.find('\n') + 1);
  *file = CameraFile();
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) Fail("(top level)", "expected a mapping");
    if (root["cam0"]) {
      file->kind = "Kalibr camchain";
      for (int n = 0; root["cam" + std::to_string(n)]; ++n) {
        const std::string id = "cam" + std::to_string(n);
        file->cameras.push_back(KalibrCamera(root[id], id));
        if (n > 0 && !file->cameras.back().this_from_previous.has_value()) {
          Fail(id, "missing 'T_cn_cnm1' (its pose from cam" +
                       std::to_string(n - 1) + ")");
        }
      }
    } else if (root["camera_matrix"]) {
      file->kind = opencv ? "OpenCV FileStorage" : "ROS camera_info";
      file->cameras.push_back(MatrixCamera(root));
    } else {
      Fail("(top level)",
           "not a camera file: expected cam0 (Kalibr camchain) or "
           "camera_matrix (ROS camera_info, OpenCV FileStorage)");
    }
  } catch (const FileError& e) {
    *error = path + ": " + e.what();
    return false;
  } catch (const YAML::Exception& e) {
    *error = path + ": not YAML: " + e.msg;
    return false;
  }
  return true;
}

bool ApplyCameraFile(const CameraFile& file, const std::string& path,
                     Dataset* dataset, std::string* error) {
  const auto merge = [&](const CameraModel& from, CameraModel* to,
                         const std::string& id) {
    if (to->width > 0 && from.width > 0 &&
        (to->width != from.width || to->height != from.height)) {
      *error = path + ": camera " + id + " is " + std::to_string(from.width) +
               "x" + std::to_string(from.height) + " px, the dataset's " +
               std::to_string(to->width) + "x" + std::to_string(to->height);
      return false;
    }
    const int width = from.width > 0 ? from.width : to->width;
    const int height = from.width > 0 ? from.height : to->height;
    *to = from;
    to->width = width;
    to->height = height;
    return true;
  };
  if (!dataset->cameras.empty()) {
    if (dataset->cameras.size() != file.cameras.size()) {
      *error = path + ": the " + file.kind + " has " +
               std::to_string(file.cameras.size()) +
               " camera(s), the dataset's rig " +
               std::to_string(dataset->cameras.size());
      return false;
    }
    for (size_t i = 0; i < file.cameras.size(); ++i) {
      if (!merge(file.cameras[i].model, &dataset->cameras[i].model,
                 dataset->cameras[i].id)) {
        return false;
      }
    }
    return true;
  }
  if (file.cameras.size() != 1) {
    *error = path + ": the " + file.kind + " has " +
             std::to_string(file.cameras.size()) +
             " cameras; the dataset has one camera";
    return false;
  }
  CameraModel camera = dataset->camera.value_or(CameraModel());
  if (!merge(file.cameras[0].model, &camera, file.cameras[0].id)) return false;
  dataset->camera = camera;
  return true;
}

}  // namespace handeye
