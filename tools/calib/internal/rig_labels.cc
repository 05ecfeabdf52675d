#include "tools/calib/internal/rig_labels.h"

#include "core/rotation.h"
#include "core/target_symmetry.h"

namespace handeye {

int AlignCameraLabellings(std::vector<Rigid3d>* shared_by_camera,
                          Dataset* rig, std::vector<std::string>* lines) {
  if (!rig->target.has_value() || shared_by_camera->size() < 2) return 0;
  const std::vector<TargetSymmetry> symmetries =
      TargetSymmetries(*rig->target);
  if (symmetries.size() < 2) return 0;
  const Eigen::Matrix3d r0 = (*shared_by_camera)[0].RotationMatrix();
  int relabelled = 0;
  for (size_t k = 1; k < shared_by_camera->size(); ++k) {
    const Rigid3d& shared = (*shared_by_camera)[k];
    size_t best = 0;
    double best_angle = 0.0;
    for (size_t s = 0; s < symmetries.size(); ++s) {
      const Rigid3d turned = shared * symmetries[s].new_from_old.Inverse();
      const double angle =
          RotationAngle(r0.transpose() * turned.RotationMatrix());
      if (s == 0 || angle < best_angle) {
        best = s;
        best_angle = angle;
      }
    }
    if (best == 0) continue;
    const TargetSymmetry& sym = symmetries[best];
    const std::string& id = rig->cameras[k].id;
    for (Sample& sample : rig->samples) {
      for (CameraView& view : sample.views) {
        if (view.camera != id) continue;
        for (CornerObservation& c : view.corners) {
          if (c.id >= 0 && c.id < static_cast<int>(sym.id_map.size())) {
            c.id = sym.id_map[c.id];
          }
        }
        if (view.camera_from_target.has_value()) {
          view.camera_from_target =
              *view.camera_from_target * sym.new_from_old.Inverse();
        }
      }
    }
    (*shared_by_camera)[k] = shared * sym.new_from_old.Inverse();
    ++relabelled;
    lines->push_back("  camera '" + id + "': target labelling turned by " +
                     std::to_string(sym.quarter_turns) +
                     " quarter turn(s) to agree with camera '" +
                     rig->cameras[0].id + "' (symmetric target)");
  }
  return relabelled;
}

}  // namespace handeye
