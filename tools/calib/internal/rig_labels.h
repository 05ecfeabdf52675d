// Internal to the rig calibration (tools/calib/calibrate_rig.cc): one
// labelling of a symmetric target across the cameras of a rig.
//
// Each camera's views are brought to one labelling by UnifyTargetLabels
// (tools/calib/pipeline.h), but a camera as a whole can still be labelled
// turned against another (a chessboard's half turn): each camera's closed
// form is then consistent on its own, while their shared unknown
// (base_from_target | flange_from_target) differs by the turn. Relabelling
// camera k by the symmetry S (new_from_old) maps its shared estimate to
// shared_k * S^-1 and leaves its own unknown as it is.
#ifndef HANDEYE_TOOLS_CALIB_INTERNAL_RIG_LABELS_H_
#define HANDEYE_TOOLS_CALIB_INTERNAL_RIG_LABELS_H_

#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/rigid3.h"

namespace handeye {

// For every camera k > 0, the symmetry of rig->target that brings its
// shared estimate (shared_by_camera[k], from its own closed form) closest in
// rotation to camera 0's; when that is not the identity, the corners (and
// camera_from_target) of every view of camera k are relabelled by it,
// shared_by_camera[k] updated, and a line appended. Returns the number of
// cameras relabelled.
int AlignCameraLabellings(std::vector<Rigid3d>* shared_by_camera,
                          Dataset* rig, std::vector<std::string>* lines);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_INTERNAL_RIG_LABELS_H_
