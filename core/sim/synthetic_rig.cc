#include "core/sim/synthetic_rig.h"

#include <cmath>

#include <glog/logging.h>

#include "core/rig.h"
#include "core/target.h"

namespace handeye {

bool RigSceneOptions::IsValid(std::string* error) const {
  if (num_cameras < 2 || num_cameras > kMaxSceneCameras) {
    *error = "cameras: a rig has 2.." + std::to_string(kMaxSceneCameras) +
             ", got " + std::to_string(num_cameras);
    return false;
  }
  if (!(baseline_m > 0.0) || baseline_m > 1.0) {
    *error = "baseline: must be in (0, 1] m";
    return false;
  }
  if (num_views < kMinRigSamplesPerCamera) {
    *error = "views: a rig needs at least " +
             std::to_string(kMinRigSamplesPerCamera) + ", got " +
             std::to_string(num_views);
    return false;
  }
  if (!(pixel_noise >= 0.0)) {
    *error = "pixel_noise: must be >= 0";
    return false;
  }
  return true;
}

SceneOptions RigPresetSceneOptions(const RigSceneOptions& options) {
  SceneOptions scene;
  scene.setup = options.setup;
  scene.cameras = options.num_cameras;
  scene.baseline = options.baseline_m;
  scene.views = options.num_views;
  scene.pixel_noise = options.pixel_noise;
  scene.use_joints = false;
  scene.min_distance = 0.85 * options.distance_m;
  scene.max_distance = 1.15 * options.distance_m;
  scene.max_view_angle = options.max_tilt_deg * M_PI / 180.0;
  scene.seed = options.geometry_seed;
  scene.noise_seed = options.noise_seed;
  scene.home_view_first = true;
  CameraModel& camera = scene.camera;
  camera.width = 1280;
  camera.height = 1024;
  camera.fx = camera.fy = 1000.0;
  camera.cx = 639.5;
  camera.cy = 511.5;
  TargetSpec& target = scene.target;
  target.type = TargetType::kChessboard;
  target.cols = 9;
  target.rows = 6;
  target.square = 0.04;
  return scene;
}

Dataset MakeRigScene(const RigSceneOptions& options) {
  Dataset dataset;
  std::string error;
  if (!options.IsValid(&error) ||
      !SynthesizeScene(RigPresetSceneOptions(options), &dataset, nullptr,
                       &error)) {
    LOG(WARNING) << "MakeRigScene: " << error;
  }
  return dataset;
}

}  // namespace handeye
