// The rig flags of `handeye simulate` (--cameras, --baseline_mm: the
// scene's rig, core/sim/synthetic_scene.h) and the built-in rig of
// `handeye calibrate --cameras=N` (the preset of core/sim/synthetic_rig.h).
#include <string>

#include <gflags/gflags.h>

#include "core/sim/synthetic_rig.h"
#include "tools/cli/simulate_flags.h"

DECLARE_uint64(seed);
DECLARE_string(setup);
DECLARE_int32(views);
DECLARE_double(pixel_noise);

DEFINE_int32(cameras, 1,
             "cameras on the rig (> 1: camera k sits k * --baseline_mm along "
             "camera 0's x axis, turned towards camera 0's line of sight; "
             "every camera has the scene's camera model and sees the whole "
             "board in every sample; calibrate's built-in rig: the fixed "
             "preset of 1280x1024 pinhole cameras, a 9x6 chessboard of 40 mm "
             "and exact robot poses)");
DEFINE_double(baseline_mm, 100.0,
              "with --cameras > 1: distance between neighbouring cameras, mm");

namespace handeye {

int RigCamerasFlag() { return FLAGS_cameras; }
double RigBaselineFlag() { return FLAGS_baseline_mm * 1e-3; }

bool RigSceneOptionsFromFlags(RigSceneOptions* options, std::string* error) {
  // The scene's flags that the preset does not take.
  for (const char* flag :
       {"robot", "joint_noise_deg", "dh_noise", "pose_noise_deg",
        "pose_noise_mm", "distortion", "outliers", "outlier_px", "bad_views",
        "board", "board_cols", "board_rows", "square_mm", "camera_width",
        "camera_height", "focal_px", "camera_model", "fov_deg",
        "camera_shift_mm"}) {
    gflags::CommandLineFlagInfo info;
    if (gflags::GetCommandLineFlagInfo(flag, &info) && !info.is_default) {
      *error = std::string("flag --") + flag +
               " is not available for the built-in rig of --cameras > 1 (a "
               "fixed preset: cameras, board and exact robot poses); "
               "`handeye simulate --cameras=N` takes it, and calibrate "
               "--dataset its dataset";
      return false;
    }
  }
  if (!ParseSetup(FLAGS_setup, &options->setup)) {
    *error = "flag --setup: unknown setup '" + FLAGS_setup +
             "' (eye_in_hand | eye_to_hand)";
    return false;
  }
  options->num_cameras = FLAGS_cameras;
  options->baseline_m = RigBaselineFlag();
  options->num_views = FLAGS_views;
  options->pixel_noise = FLAGS_pixel_noise;
  options->geometry_seed = FLAGS_seed;
  options->noise_seed = FLAGS_seed * 1000003u + 17u;
  return options->IsValid(error);
}

}  // namespace handeye
