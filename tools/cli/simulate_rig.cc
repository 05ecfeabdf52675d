// `handeye simulate --cameras=N` (N > 1) and the built-in rig of
// `handeye calibrate --cameras=N`: core/sim/synthetic_rig.h from the flags,
// with the images rendered per camera and view by io/vision's renderer.
#include <filesystem>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "core/rig.h"
#include "core/sim/synthetic_rig.h"
#include "io/formats/atomic_file.h"
#include "io/vision/render.h"
#include "tools/cli/simulate_flags.h"

DECLARE_uint64(seed);
DECLARE_string(setup);
DECLARE_int32(views);
DECLARE_double(pixel_noise);

DEFINE_int32(cameras, 1,
             "cameras on the rig (> 1: a row of identical 1280x1024 pinhole "
             "cameras, --baseline_mm apart, all seeing a 9x6 chessboard of "
             "40 mm; robot poses as base_from_flange)");
DEFINE_double(baseline_mm, 100.0,
              "with --cameras > 1: distance between neighbouring cameras, mm");

namespace handeye {

int RigCamerasFlag() { return FLAGS_cameras; }

bool RigSceneOptionsFromFlags(RigSceneOptions* options, std::string* error) {
  // The single-camera scene's flags that the rig does not model.
  for (const char* flag :
       {"robot", "joint_noise_deg", "dh_noise", "pose_noise_deg",
        "pose_noise_mm", "distortion", "outliers", "outlier_px", "bad_views",
        "board", "board_cols", "board_rows", "square_mm", "camera_width",
        "camera_height", "focal_px", "camera_model", "fov_deg"}) {
    gflags::CommandLineFlagInfo info;
    if (gflags::GetCommandLineFlagInfo(flag, &info) && !info.is_default) {
      *error = std::string("flag --") + flag +
               " is not available with --cameras > 1 (the rig simulator "
               "has fixed cameras and board and exact robot poses)";
      return false;
    }
  }
  if (!ParseSetup(FLAGS_setup, &options->setup)) {
    *error = "flag --setup: unknown setup '" + FLAGS_setup +
             "' (eye_in_hand | eye_to_hand)";
    return false;
  }
  options->num_cameras = FLAGS_cameras;
  options->baseline_m = FLAGS_baseline_mm * 1e-3;
  options->num_views = FLAGS_views;
  options->pixel_noise = FLAGS_pixel_noise;
  options->geometry_seed = FLAGS_seed;
  options->noise_seed = FLAGS_seed * 1000003u + 17u;
  return options->IsValid(error);
}

bool RenderRigImages(const std::string& out_dir, Dataset* dataset,
                     std::string* error) {
  const std::filesystem::path images =
      std::filesystem::path(out_dir) / "images";
  std::error_code ec;
  std::filesystem::create_directories(images, ec);
  if (ec) {
    *error = "cannot create " + images.string() + ": " + ec.message();
    return false;
  }
  const GroundTruth& truth = *dataset->ground_truth;
  const bool eih = dataset->setup == Setup::kEyeInHand;
  RenderOptions render;
  render.blur_sigma_px = 0.8;
  render.noise_sigma = 2.0;
  int n = 0;
  for (Sample& sample : dataset->samples) {
    for (CameraView& view : sample.views) {
      const int k = RigCameraIndex(*dataset, view.camera);
      const Rigid3d& own = truth.cameras[k].second;
      const Rigid3d& bf = *sample.base_from_flange;
      const Rigid3d camera_from_target =
          eih ? own.Inverse() * bf.Inverse() * truth.world_side
              : own.Inverse() * bf * truth.robot_side;
      render.seed = FLAGS_seed * 1000003u + n++;
      std::string png;
      if (!RenderTargetPng(dataset->cameras[k].model, *dataset->target,
                           camera_from_target, render, &png, error)) {
        *error = "sample \"" + sample.id + "\" camera '" + view.camera +
                 "': " + *error;
        return false;
      }
      const std::string name = sample.id + "_" + view.camera + ".png";
      if (!WriteFileAtomically((images / name).string(), png, error)) {
        return false;
      }
      view.image = "images/" + name;
      view.corners.clear();
    }
  }
  return true;
}

}  // namespace handeye
