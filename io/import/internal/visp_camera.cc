// ViSP camera files (vpXmlParserCamera) for `handeye import --from=visp`.
#include <sstream>

#include "io/import/internal/import_util.h"
#include "io/import/internal/import_xml.h"
#include "io/import/internal/visp_readers.h"

namespace handeye {
namespace internal {

namespace {

// The number of `parent`'s child <key> into *value; a missing one is an
// error only when `required`.
bool ReadNumber(const std::string& path, const XmlElement* parent,
                const char* key, bool required, double* value,
                std::string* error) {
  const XmlElement* e = parent->Child(key);
  if (e == nullptr) {
    if (required) {
      *error = Where(path, parent->line) + ": <" + parent->name +
               "> has no <" + key + ">";
    }
    return !required;
  }
  if (!ParseDouble(e->text, value)) {
    *error = Where(path, e->line) + ": <" + key + "> '" + e->text +
             "' is not a number";
    return false;
  }
  return true;
}

// The <camera> entry named "Camera" (ViSP's default), else the first.
const XmlElement* ChooseCamera(const std::string& path,
                               const std::vector<const XmlElement*>& cameras,
                               std::vector<std::string>* notes) {
  const XmlElement* cam = cameras.front();
  for (const XmlElement* c : cameras) {
    const XmlElement* name = c->Child("name");
    if (name != nullptr && name->text == "Camera") {
      cam = c;
      break;
    }
  }
  if (cameras.size() > 1) {
    const XmlElement* name = cam->Child("name");
    notes->push_back("camera: " + path + " has " +
                     std::to_string(cameras.size()) +
                     " <camera> entries; used '" +
                     (name ? name->text : std::string("(unnamed)")) +
                     "' (ViSP's default name 'Camera', else the first)");
  }
  return cam;
}

// The distortion of a perspectiveProjWithDistortion model `with`: kud as
// OpenCV's k1 (kud = 0: a pinhole), kdu dropped; described into `s`.
bool ReadDistortionModel(const std::string& path, const XmlElement* with,
                         bool has_without, CameraModel* camera,
                         std::ostringstream* s, std::string* error) {
  double kud = 0.0, kdu = 0.0;
  if (!ReadNumber(path, with, "kud", true, &kud, error) ||
      !ReadNumber(path, with, "kdu", false, &kdu, error)) {
    return false;
  }
  if (kud == 0.0) {
    camera->model = CameraModelType::kPinhole;
    camera->distortion.clear();
    *s << "perspectiveProjWithDistortion with kud = 0 -> pinhole "
          "fx=px fy=py cx=u0 cy=v0 (no distortion)";
  } else {
    camera->model = CameraModelType::kOpenCv;
    camera->distortion = {kud, 0.0, 0.0, 0.0};
    *s << "perspectiveProjWithDistortion -> opencv with k1 = kud = " << kud
       << ", k2 = p1 = p2 = 0 (ViSP's u = u0 + px x (1 + kud r^2) is "
          "OpenCV's radial term exactly)";
  }
  *s << "; kdu = " << kdu
     << " (ViSP's approximate pixel->metre inverse) dropped";
  if (has_without) {
    *s << "; the perspectiveProjWithoutDistortion parameters (a different "
          "px py u0 v0 fit) are not used";
  }
  return true;
}

}  // namespace

// Reads the ViSP camera file into `camera`.
bool ParseVispCamera(const std::string& path,
                     CameraModel* camera,
                     std::vector<std::string>* notes,
                     std::string* error) {
  std::string text;
  if (!ReadTextFile(path, &text, error)) return false;
  XmlElement root;
  if (!ParseXml(path, text, &root, error)) return false;
  const std::vector<const XmlElement*> cameras =
      root.Children("camera");
  if (cameras.empty()) {
    *error = path + ": no <camera> element (expected a vpXmlParserCamera file)";
    return false;
  }
  const XmlElement* cam = ChooseCamera(path, cameras, notes);
  double width = 0.0, height = 0.0;
  if (!ReadNumber(path, cam, "image_width", false, &width, error) ||
      !ReadNumber(path, cam, "image_height", false, &height, error)) {
    return false;
  }
  camera->width = int(width);
  camera->height = int(height);

  const XmlElement* without = nullptr;
  const XmlElement* with = nullptr;
  std::vector<std::string> unsupported;
  for (const XmlElement* model : cam->Children("model")) {
    const XmlElement* type = model->Child("type");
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
  const XmlElement* model = with ? with : without;
  if (model == nullptr) {
    *error = Where(path, cam->line) +
             ": no perspectiveProjWithoutDistortion or "
             "perspectiveProjWithDistortion <model>";
    return false;
  }
  if (!ReadNumber(path, model, "px", true, &camera->fx, error) ||
      !ReadNumber(path, model, "py", true, &camera->fy, error) ||
      !ReadNumber(path, model, "u0", true, &camera->cx, error) ||
      !ReadNumber(path, model, "v0", true, &camera->cy, error)) {
    return false;
  }
  if (!(camera->fx > 0.0 && camera->fy > 0.0)) {
    *error = Where(path, model->line) + ": px and py must be positive";
    return false;
  }
  std::ostringstream s;
  s << "camera: " << path << ": ";
  if (with != nullptr) {
    if (!ReadDistortionModel(path, with, without != nullptr, camera, &s,
                             error)) {
      return false;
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

}  // namespace internal
}  // namespace handeye
