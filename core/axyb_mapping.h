// The mapping between a dataset's named frames and A_i X = Y B_i
// (io/formats/FORMATS.md):
//   eye_in_hand: A_i = base_from_flange_i, X = flange_from_camera,
//                Y = base_from_target, B_i = target_from_camera_i.
//   eye_to_hand: A_i = flange_from_base_i, X = base_from_camera,
//                Y = flange_from_target, B_i = target_from_camera_i.
// The solver's X is the robot-side unknown for eye_in_hand but the
// world-side unknown for eye_to_hand; files and reports use frame names only.
#ifndef HANDEYE_CORE_AXYB_MAPPING_H_
#define HANDEYE_CORE_AXYB_MAPPING_H_

#include "core/dataset.h"
#include "core/rigid3.h"

namespace handeye {

inline Rigid3d AxybA(Setup setup, const Rigid3d& base_from_flange) {
  return setup == Setup::kEyeInHand ? base_from_flange
                                    : base_from_flange.Inverse();
}

inline Rigid3d AxybB(const Rigid3d& camera_from_target) {
  return camera_from_target.Inverse();
}

// (X, Y) -> (robot side, world side).
inline void AxybToNamed(Setup setup, const Rigid3d& x, const Rigid3d& y,
                        Rigid3d* robot_side, Rigid3d* world_side) {
  if (setup == Setup::kEyeInHand) {
    *robot_side = x;
    *world_side = y;
  } else {
    *robot_side = y;
    *world_side = x;
  }
}

// camera_from_target of a view from the chain (robot_side, world_side as
// AxybToNamed gives them): eye_in_hand X^-1 * base_from_flange^-1 * Y, i.e.
// camera_from_flange * flange_from_base * base_from_target; eye_to_hand
// Y^-1 * base_from_flange * X, i.e. camera_from_base * base_from_flange *
// flange_from_target.
inline Rigid3d SceneCameraFromTarget(Setup setup, const Rigid3d& robot_side,
                                     const Rigid3d& world_side,
                                     const Rigid3d& base_from_flange) {
  if (setup == Setup::kEyeInHand) {
    return robot_side.Inverse() * base_from_flange.Inverse() * world_side;
  }
  return world_side.Inverse() * base_from_flange * robot_side;
}

}  // namespace handeye

#endif  // HANDEYE_CORE_AXYB_MAPPING_H_
