#include "core/sim/scene_camera.h"

#include <cmath>

#include "core/sim/synthetic_scene.h"

namespace handeye {

std::vector<double> TypicalDistortion(CameraModelType model) {
  switch (model) {
    case CameraModelType::kPinhole:
      return {};
    case CameraModelType::kOpenCv:
      return DefaultSceneDistortion();
    case CameraModelType::kKannalaBrandt:
      return {0.02, -0.005, 0.001, -0.0002};
    case CameraModelType::kDoubleSphere:
      return {-0.2, 0.6};
    case CameraModelType::kEucm:
      return {0.6, 1.1};
    case CameraModelType::kMei:
      return {1.2, -0.15, 0.03, 2e-4, -1e-4};
  }
  return {};
}

bool SceneCameraForFov(CameraModelType model, double fov_deg, int width,
                       int height, CameraModel* camera, std::string* error) {
  const double max_fov = IsWideAngle(model) ? 220.0 : 170.0;
  if (!(fov_deg > 1.0 && fov_deg <= max_fov)) {
    *error = "a field of view of " + std::to_string(fov_deg) +
             " deg is outside (1, " + std::to_string(max_fov) +
             "] for model '" + CameraModelName(model) + "'";
    return false;
  }
  if (width <= 1 || height <= 1) {
    *error = "the camera needs a positive image size";
    return false;
  }
  CameraModel c;
  c.model = model;
  c.width = width;
  c.height = height;
  c.distortion = TypicalDistortion(model);
  c.fx = c.fy = 1.0;
  const double half = 0.5 * fov_deg * M_PI / 180.0;
  Eigen::Vector2d edge;
  if (!Project(c, Eigen::Vector3d(std::sin(half), 0.0, std::cos(half)),
               &edge) ||
      !(edge.x() > 0.0)) {
    *error = "a field of view of " + std::to_string(fov_deg) +
             " deg leaves the valid region of model '" +
             CameraModelName(model) + "'";
    return false;
  }
  c.fx = c.fy = 0.5 * width / edge.x();
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  *camera = c;
  return true;
}

}  // namespace handeye
