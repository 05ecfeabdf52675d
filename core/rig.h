// Several cameras on one robot (a camera rig): the frame names of its
// unknowns, its validity rules, and the single-camera view of one camera.
//
// A rig dataset lists `cameras` (each with an id) instead of `camera`, and
// each sample carries `views`, one per camera that saw the target in that
// robot pose (core/dataset.h). The unknowns (formats.md "Several cameras"):
//   eye_in_hand: flange_from_<id> per camera, base_from_target shared;
//   eye_to_hand: base_from_<id> per camera, flange_from_target shared.
// The derived transforms <a>_from_<b> relate two cameras of the rig.
#ifndef HANDEYE_CORE_RIG_H_
#define HANDEYE_CORE_RIG_H_

#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/rigid3.h"

namespace handeye {

// The fewest samples in which every camera of a rig must see the target.
inline constexpr int kMinRigSamplesPerCamera = 3;

// True when the dataset describes a camera rig (`cameras:`).
bool IsRig(const Dataset& dataset);

// "flange_from_<id>" (eye_in_hand) or "base_from_<id>" (eye_to_hand).
std::string RigCameraUnknownName(Setup setup, const std::string& camera_id);
// "base_from_target" (eye_in_hand) or "flange_from_target" (eye_to_hand).
const char* RigSharedUnknownName(Setup setup);

// Index of the camera `id` in dataset.cameras, or -1.
int RigCameraIndex(const Dataset& dataset, const std::string& id);

// The rules of a rig dataset: unique non-empty camera ids, views naming
// known cameras, at most one view of a camera per sample, and every camera
// seeing the target in at least kMinRigSamplesPerCamera samples. False with
// *error naming the camera (and the sample) at fault.
bool ValidateRig(const Dataset& dataset, std::string* error);

// The single-camera dataset of camera `index`: its model as `camera`, the
// samples in which it has a view (with that view's observation as the
// sample's), the shared target and robot, and the ground truth of that
// camera when the rig's gives it.
Dataset RigCameraDataset(const Dataset& rig, int index);

// camera_a_from_camera_b of two cameras of the rig from their unknowns
// (flange_from_<id> or base_from_<id>, which share their parent frame).
inline Rigid3d CameraFromCamera(const Rigid3d& parent_from_a,
                                const Rigid3d& parent_from_b) {
  return parent_from_a.Inverse() * parent_from_b;
}

}  // namespace handeye

#endif  // HANDEYE_CORE_RIG_H_
