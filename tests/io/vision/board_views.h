// Shared scene for the rendering, detection and PnP tests: a distorted
// 640 x 480 camera, the three drawable targets and views of them at known
// poses, with the true corner pixels from core/camera.h's projection; a
// realistic rendering of a view and its detection.
#ifndef HANDEYE_TESTS_IO_VISION_BOARD_VIEWS_H_
#define HANDEYE_TESTS_IO_VISION_BOARD_VIEWS_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/rigid3.h"
#include "core/target.h"
#include "io/vision/detect.h"
#include "io/vision/render.h"

namespace handeye {
namespace testing {

inline CameraModel TestCamera() {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.model = CameraModelType::kOpenCv;
  camera.fx = 610.0;
  camera.fy = 608.0;
  camera.cx = 318.4;
  camera.cy = 242.7;
  camera.distortion = {-0.12, 0.05, 4e-4, -3e-4, 0.01};
  return camera;
}

// A 1600 x 1200 camera (the size of the ROS-I ChArUco set's images), for
// the detectors' large-image paths.
inline CameraModel LargeTestCamera() {
  CameraModel camera = TestCamera();
  camera.width = 1600;
  camera.height = 1200;
  camera.fx = 1400.0;
  camera.fy = 1398.0;
  camera.cx = 799.3;
  camera.cy = 601.1;
  camera.distortion = {-0.08, 0.03, 2e-4, -1e-4, 0.0};
  return camera;
}

inline TargetSpec TestTarget(TargetType type) {
  TargetSpec target;
  target.type = type;
  switch (type) {
    case TargetType::kCircles:
      target.cols = 7;
      target.rows = 6;
      target.square = 0.03;
      break;
    case TargetType::kAsymmetricCircles:
      target.cols = 4;
      target.rows = 11;
      target.square = 0.02;
      break;
    default:
      target.cols = 9;
      target.rows = 6;
      target.square = 0.025;
  }
  return target;
}

// The board's centre on the optical axis (shifted by `offset`) at
// `distance` m, tilted by `tilt` rad about an in-plane axis and rolled by
// `roll` rad about the optical axis.
inline Rigid3d ViewPose(
    const TargetSpec& target,
    double tilt,
    double roll,
    double distance = 0.45,
    const Eigen::Vector2d& offset = Eigen::Vector2d(0.004, -0.003)) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  const std::vector<Eigen::Vector3d> points = CornersInTarget(target);
  for (const Eigen::Vector3d& p : points) centre += p / points.size();
  Rigid3d pose;
  pose.rotation =
      Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(tilt, Eigen::Vector3d(0.4, 1.0, 0.0).normalized());
  pose.translation = Eigen::Vector3d(offset.x(), offset.y(), distance) -
                     pose.rotation * centre;
  return pose;
}

// True pixel of every corner id.
inline std::vector<Eigen::Vector2d> TrueCorners(const CameraModel& camera,
                                                const TargetSpec& target,
                                                const Rigid3d& pose) {
  std::vector<Eigen::Vector2d> uv;
  for (const Eigen::Vector3d& p : CornersInTarget(target)) {
    Eigen::Vector2d x;
    Project(camera, pose * p, &x);
    uv.push_back(x);
  }
  return uv;
}

// RMS distance between detections and the truth of their ids, after
// relabelling by `perm` (truth id = perm[detected id]).
inline double RmsError(const std::vector<CornerObservation>& corners,
                       const std::vector<Eigen::Vector2d>& truth,
                       const std::vector<int>& perm) {
  if (corners.empty()) return std::numeric_limits<double>::infinity();
  double sum2 = 0.0;
  for (const CornerObservation& c : corners) {
    sum2 += (c.uv - truth[perm[c.id]]).squaredNorm();
  }
  return std::sqrt(sum2 / corners.size());
}

inline std::vector<int> IdentityIds(const TargetSpec& target) {
  std::vector<int> ids(NumCorners(target));
  for (size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(i);
  return ids;
}

// Ids after a half turn of the board (the grid's 180-degree symmetry):
// (r, c) -> (rows - 1 - r, cols - 1 - c).
inline std::vector<int> HalfTurnIds(const TargetSpec& target) {
  std::vector<int> ids = IdentityIds(target);
  std::reverse(ids.begin(), ids.end());
  return ids;
}

// Blur, sensor noise, a light gradient and vignetting, seeded by `seed`.
inline RenderOptions Realistic(std::uint64_t seed) {
  RenderOptions options;
  options.blur_sigma_px = 0.8;
  options.noise_sigma = 3.0;
  options.light_gradient = 0.15;
  options.light_gradient_angle = 0.7;
  options.vignette = 0.2;
  options.seed = seed;
  return options;
}

// Renders `target` at `pose` as `camera` sees it and detects it in the
// image. A failed render or detection is a test failure, returns false and
// leaves *corners empty.
inline bool RenderAndDetect(const CameraModel& camera,
                            const TargetSpec& target,
                            const Rigid3d& pose,
                            const RenderOptions& render,
                            const DetectOptions& detect,
                            std::vector<CornerObservation>* corners) {
  corners->clear();
  cv::Mat image;
  std::string error;
  if (!RenderTarget(camera, target, pose, render, &image, &error)) {
    ADD_FAILURE() << "rendering failed: " << error;
    return false;
  }
  if (!DetectTarget(image, target, detect, corners, &error)) {
    ADD_FAILURE() << "detection failed: " << error;
    corners->clear();
    return false;
  }
  return true;
}

}  // namespace testing
}  // namespace handeye

#endif  // HANDEYE_TESTS_IO_VISION_BOARD_VIEWS_H_
