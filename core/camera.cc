#include "core/camera.h"

namespace handeye {

const char* CameraModelName(CameraModelType model) {
  switch (model) {
    case CameraModelType::kPinhole:
      return "pinhole";
    case CameraModelType::kOpenCv:
      return "opencv";
    case CameraModelType::kKannalaBrandt:
      return "kannala_brandt";
    case CameraModelType::kDoubleSphere:
      return "double_sphere";
    case CameraModelType::kEucm:
      return "eucm";
    case CameraModelType::kMei:
      return "mei";
  }
  return "pinhole";
}

bool ParseCameraModelName(const std::string& name, CameraModelType* model) {
  for (CameraModelType m :
       {CameraModelType::kPinhole, CameraModelType::kOpenCv,
        CameraModelType::kKannalaBrandt, CameraModelType::kDoubleSphere,
        CameraModelType::kEucm, CameraModelType::kMei}) {
    if (name == CameraModelName(m)) {
      *model = m;
      return true;
    }
  }
  return false;
}

bool IsWideAngle(CameraModelType model) {
  return model != CameraModelType::kPinhole &&
         model != CameraModelType::kOpenCv;
}

std::vector<std::string> DistortionNames(CameraModelType model,
                                         size_t count) {
  std::vector<std::string> all;
  switch (model) {
    case CameraModelType::kPinhole:
    case CameraModelType::kOpenCv:
      all = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
      break;
    case CameraModelType::kKannalaBrandt:
      all = {"k1", "k2", "k3", "k4"};
      break;
    case CameraModelType::kDoubleSphere:
      all = {"xi", "alpha"};
      break;
    case CameraModelType::kEucm:
      all = {"alpha", "beta"};
      break;
    case CameraModelType::kMei:
      all = {"xi", "k1", "k2", "p1", "p2"};
      break;
  }
  if (count < all.size()) all.resize(count);
  return all;
}

bool IsValidDistortionSize(CameraModelType model, size_t count,
                           std::string* expected) {
  std::string text;
  bool ok = false;
  switch (model) {
    case CameraModelType::kPinhole:
      text = "0";
      ok = count == 0;
      break;
    case CameraModelType::kOpenCv:
      text = "0, 4, 5 or 8";
      ok = count == 0 || count == 4 || count == 5 || count == 8;
      break;
    case CameraModelType::kKannalaBrandt:
      text = "4";
      ok = count == 4;
      break;
    case CameraModelType::kDoubleSphere:
    case CameraModelType::kEucm:
      text = "2";
      ok = count == 2;
      break;
    case CameraModelType::kMei:
      text = "5";
      ok = count == 5;
      break;
  }
  if (expected != nullptr) *expected = text;
  return ok;
}

std::vector<double> InitialDistortion(CameraModelType model) {
  switch (model) {
    case CameraModelType::kPinhole:
      return {};
    case CameraModelType::kOpenCv:
      return {0.0, 0.0, 0.0, 0.0, 0.0};
    case CameraModelType::kKannalaBrandt:
      return {0.0, 0.0, 0.0, 0.0};
    case CameraModelType::kDoubleSphere:
      return {0.0, 0.5};
    case CameraModelType::kEucm:
      return {0.5, 1.0};
    case CameraModelType::kMei:
      return {1.0, 0.0, 0.0, 0.0, 0.0};
  }
  return {};
}

}  // namespace handeye
