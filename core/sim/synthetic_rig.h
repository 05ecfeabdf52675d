// The fixed camera rig of the rig tests and of `handeye calibrate
// --cameras=N`'s built-in dataset: N 1280 x 1024 pinhole cameras (fx = fy =
// 1000) in a row with a stated baseline, on the flange (eye_in_hand) or
// fixed in the cell (eye_to_hand), all watching a 9 x 6 chessboard of
// 40 mm from every robot pose, the robot poses (of the paper robot, the
// first its home configuration) recorded exactly as base_from_flange. A preset of SynthesizeScene (core/sim/synthetic_scene.h),
// which makes the scene.
#ifndef HANDEYE_CORE_SIM_SYNTHETIC_RIG_H_
#define HANDEYE_CORE_SIM_SYNTHETIC_RIG_H_

#include <cstdint>
#include <string>

#include "core/dataset.h"
#include "core/sim/synthetic_scene.h"

namespace handeye {

struct RigSceneOptions {
  Setup setup = Setup::kEyeInHand;
  int num_cameras = 2;
  // Distance between neighbouring cameras along the rig's x axis, metres.
  double baseline_m = 0.1;
  int num_views = 15;
  double pixel_noise = 0.3;  // per-axis sigma, pixels
  // Distance from camera 0 to the board's centre (within +-15 %), and the
  // largest tilt of the line of sight from the board's normal.
  double distance_m = 0.6;
  double max_tilt_deg = 35.0;
  // The geometry (poses) and the noise are drawn from separate streams, so
  // Monte-Carlo trials can redraw the noise on one geometry.
  uint64_t geometry_seed = 1;
  uint64_t noise_seed = 2;

  bool IsValid(std::string* error) const;
};

// The SceneOptions of the preset.
SceneOptions RigPresetSceneOptions(const RigSceneOptions& options);

// Camera ids are "cam0", "cam1", ... (or "left", "right" for two cameras).
// The dataset carries `cameras`, `target`, one sample per robot pose with a
// view of every camera (each sees the whole board) and the ground truth; no
// samples when the options are invalid or the views could not be found.
Dataset MakeRigScene(const RigSceneOptions& options);

}  // namespace handeye

#endif  // HANDEYE_CORE_SIM_SYNTHETIC_RIG_H_
