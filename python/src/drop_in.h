// OpenCV's calibrateHandEye and calibrateRobotWorldHandEye with the same
// names, argument order, shapes and meaning, solved by the toolkit's closed
// forms (and, with refine, its pose-only refinement and covariance).
//
// OpenCV's names are source2target ("gripper2base" maps gripper points into
// the base frame), i.e. the toolkit's target_from_source:
//   calibrateHandEye: gripper2base = base_from_flange, target2cam =
//     camera_from_target; the answer cam2gripper = flange_from_camera.
//   calibrateRobotWorldHandEye: world2cam = camera_from_target (OpenCV's
//     world frame is the target's), base2gripper = flange_from_base; the
//     answers base2world = target_from_base (base_from_target inverted)
//     and gripper2cam = camera_from_flange (flange_from_camera inverted).
// calibrateHandEye's closed form is the eye-in-hand equation A_i X = Y B_i
// with A_i = base_from_flange, B_i = target_from_camera, X =
// flange_from_camera, Y = base_from_target (core/axyb_mapping.h);
// calibrateRobotWorldHandEye's is OpenCV's own arrangement, world2cam_i
// base2world = gripper2cam base2gripper_i, so that li and shah answer as
// OpenCV's do. The refinement is the same for both.
#ifndef HANDEYE_PYTHON_SRC_DROP_IN_H_
#define HANDEYE_PYTHON_SRC_DROP_IN_H_

#include <pybind11/pybind11.h>

namespace handeye {
namespace python {

// Defines calibrate_hand_eye and calibrate_robot_world_hand_eye in `m`.
void DefineDropIns(pybind11::module_& m);

}  // namespace python
}  // namespace handeye

#endif  // HANDEYE_PYTHON_SRC_DROP_IN_H_
