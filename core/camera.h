// Camera models: pinhole, OpenCV's radial-tangential distortion
// (k1 k2 p1 p2 [k3 [k4 k5 k6]]) and the wide-angle models of
// core/camera_models.h (Kannala-Brandt, double sphere, enhanced unified,
// Mei's unified with radial-tangential distortion), templated for autodiff.
// Analytic Jacobians are in core/camera_jacobian.h, unprojection in
// core/camera_unproject.h.
//
// Pixel coordinates follow OpenCV: origin at the centre of the top-left
// pixel, u to the right, v down. The camera frame is x right, y down, z
// forward (optical axis).
#ifndef HANDEYE_CORE_CAMERA_H_
#define HANDEYE_CORE_CAMERA_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera_models.h"

namespace handeye {

// The `model:` of formats.md ("Camera models"). The wide-angle models
// (IsWideAngle) reach past 180 deg of field of view.
enum class CameraModelType {
  kPinhole,
  kOpenCv,
  kKannalaBrandt,  // distortion [k1 k2 k3 k4] (OpenCV fisheye, Kalibr equi)
  kDoubleSphere,   // [xi alpha] (Usenko, Demmel & Cremers 2018)
  kEucm,           // [alpha beta] (Khomutenko, Garcia & Martinet 2016)
  kMei,            // [xi k1 k2 p1 p2] (Mei & Rives 2007; Kalibr omni-radtan)
};

struct CameraModel {
  int width = 0;
  int height = 0;
  CameraModelType model = CameraModelType::kPinhole;
  // fx, fy, cx, cy in pixels.
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  // The model's coefficients (DistortionNames): opencv k1 k2 p1 p2 [k3 [k4
  // k5 k6]] (length 0, 4, 5 or 8), empty for pinhole, exactly the model's
  // count for the others.
  std::vector<double> distortion;

  bool HasIntrinsics() const { return fx > 0.0 && fy > 0.0; }
};

// "pinhole", "opencv", "kannala_brandt", "double_sphere", "eucm", "mei".
const char* CameraModelName(CameraModelType model);
// False for a name that is none of those.
bool ParseCameraModelName(const std::string& name, CameraModelType* model);
// True for kannala_brandt, double_sphere, eucm and mei: models whose valid
// region is not z > 0 (IsValidDistortionSize, ProjectPoint).
bool IsWideAngle(CameraModelType model);
// The names of the model's distortion coefficients, in order, for a vector
// of `count` entries (opencv: the first `count` of k1 k2 p1 p2 k3 k4 k5 k6).
std::vector<std::string> DistortionNames(CameraModelType model, size_t count);
// Whether `count` coefficients fit the model; *expected (may be null) says
// what does ("0, 4, 5 or 8", "4", ...).
bool IsValidDistortionSize(CameraModelType model, size_t count,
                           std::string* expected);
// Coefficients to start an intrinsics calibration from: no distortion
// (opencv, kannala_brandt: an equidistant lens), alpha = 0.5 (double sphere
// with xi = 0, eucm with beta = 1: a stereographic lens), xi = 1 (mei),
// each defined past 180 deg.
std::vector<double> InitialDistortion(CameraModelType model);

// The 8-entry distortion block (the model's coefficients, then zeros).
inline Eigen::Matrix<double, 8, 1> PaddedDistortion(const CameraModel& c) {
  Eigen::Matrix<double, 8, 1> d = Eigen::Matrix<double, 8, 1>::Zero();
  for (size_t i = 0; i < c.distortion.size() && i < 8; ++i) d[i] = c.distortion[i];
  return d;
}

// Projects a point in the camera frame through the pinhole and OpenCV
// model. intrinsics = [fx fy cx cy], distortion = 8 values (k1 k2 p1 p2 k3
// k4 k5 k6; zeros for pinhole). Returns false for a point at or behind the
// camera (z <= 0); cost functors pass that on so Ceres rejects the step.
template <typename T>
bool ProjectPoint(const T* intrinsics, const T* distortion,
                  const Eigen::Matrix<T, 3, 1>& point_in_camera, T* uv) {
  if (!(point_in_camera.z() > T(0.0))) return false;
  const T x = point_in_camera.x() / point_in_camera.z();
  const T y = point_in_camera.y() / point_in_camera.z();
  const T r2 = x * x + y * y;
  const T r4 = r2 * r2, r6 = r4 * r2;
  const T& k1 = distortion[0];
  const T& k2 = distortion[1];
  const T& p1 = distortion[2];
  const T& p2 = distortion[3];
  const T& k3 = distortion[4];
  const T& k4 = distortion[5];
  const T& k5 = distortion[6];
  const T& k6 = distortion[7];
  const T radial = (T(1.0) + k1 * r2 + k2 * r4 + k3 * r6) /
                   (T(1.0) + k4 * r2 + k5 * r4 + k6 * r6);
  const T xd = x * radial + T(2.0) * p1 * x * y + p2 * (r2 + T(2.0) * x * x);
  const T yd = y * radial + p1 * (r2 + T(2.0) * y * y) + T(2.0) * p2 * x * y;
  uv[0] = intrinsics[0] * xd + intrinsics[2];
  uv[1] = intrinsics[1] * yd + intrinsics[3];
  return true;
}

// Projects through any model (distortion: the 8-entry block). Returns false
// outside the model's valid region (pinhole/opencv: z <= 0; the others:
// core/camera_models.h).
template <typename T>
bool ProjectPoint(CameraModelType model, const T* intrinsics,
                  const T* distortion,
                  const Eigen::Matrix<T, 3, 1>& point_in_camera, T* uv) {
  switch (model) {
    case CameraModelType::kKannalaBrandt:
      return ProjectKannalaBrandt(intrinsics, distortion, point_in_camera,
                                  uv);
    case CameraModelType::kDoubleSphere:
      return ProjectDoubleSphere(intrinsics, distortion, point_in_camera, uv);
    case CameraModelType::kEucm:
      return ProjectEucm(intrinsics, distortion, point_in_camera, uv);
    case CameraModelType::kMei:
      return ProjectMei(intrinsics, distortion, point_in_camera, uv);
    case CameraModelType::kPinhole:
    case CameraModelType::kOpenCv:
      break;
  }
  return ProjectPoint(intrinsics, distortion, point_in_camera, uv);
}

// Convenience for double and a CameraModel.
inline bool Project(const CameraModel& camera,
                    const Eigen::Vector3d& point_in_camera,
                    Eigen::Vector2d* uv) {
  const double intrinsics[4] = {camera.fx, camera.fy, camera.cx, camera.cy};
  const Eigen::Matrix<double, 8, 1> d = PaddedDistortion(camera);
  return ProjectPoint<double>(camera.model, intrinsics, d.data(),
                              point_in_camera, uv->data());
}

}  // namespace handeye

#endif  // HANDEYE_CORE_CAMERA_H_
