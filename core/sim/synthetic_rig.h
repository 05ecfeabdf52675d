// A synthetic camera rig (core/rig.h): N pinhole cameras in a row with a
// stated baseline, on the flange (eye_in_hand) or fixed in the cell
// (eye_to_hand), all watching one chessboard from every robot pose; corners
// with Gaussian pixel noise and the ground truth in the rig's frame names.
#ifndef HANDEYE_CORE_SIM_SYNTHETIC_RIG_H_
#define HANDEYE_CORE_SIM_SYNTHETIC_RIG_H_

#include <cstdint>
#include <string>

#include "core/dataset.h"

namespace handeye {

struct RigSceneOptions {
  Setup setup = Setup::kEyeInHand;
  int num_cameras = 2;
  // Distance between neighbouring cameras along the rig's x axis, metres.
  double baseline_m = 0.1;
  int num_views = 15;
  double pixel_noise = 0.3;  // per-axis sigma, pixels
  // Distance from the rig's centre to the board's centre, and the largest
  // tilt of the viewing direction from the board's normal.
  double distance_m = 0.6;
  double max_tilt_deg = 35.0;
  // The geometry (poses) and the noise are drawn from separate streams, so
  // Monte-Carlo trials can redraw the noise on one geometry.
  uint64_t geometry_seed = 1;
  uint64_t noise_seed = 2;

  bool IsValid(std::string* error) const;
};

// Camera ids are "cam0", "cam1", ... (or "left", "right" for two cameras).
// The dataset carries `cameras`, `target` (a 9x6 chessboard of 40 mm),
// one sample per robot pose with a view of every camera that sees all the
// board's corners inside its image, and the ground truth.
Dataset MakeRigScene(const RigSceneOptions& options);

}  // namespace handeye

#endif  // HANDEYE_CORE_SIM_SYNTHETIC_RIG_H_
