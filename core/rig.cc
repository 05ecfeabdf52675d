#include "core/rig.h"

#include <set>

namespace handeye {

bool IsRig(const Dataset& dataset) { return !dataset.cameras.empty(); }

std::string RigCameraUnknownName(Setup setup, const std::string& camera_id) {
  return (setup == Setup::kEyeInHand ? "flange_from_" : "base_from_") +
         camera_id;
}

const char* RigSharedUnknownName(Setup setup) {
  return setup == Setup::kEyeInHand ? "base_from_target"
                                    : "flange_from_target";
}

int RigCameraIndex(const Dataset& dataset, const std::string& id) {
  for (size_t i = 0; i < dataset.cameras.size(); ++i) {
    if (dataset.cameras[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

bool ValidateRig(const Dataset& dataset, std::string* error) {
  std::set<std::string> ids;
  for (const RigCamera& camera : dataset.cameras) {
    if (camera.id.empty()) {
      *error = "cameras: a camera has an empty id";
      return false;
    }
    if (!ids.insert(camera.id).second) {
      *error = "cameras: camera id '" + camera.id + "' is used twice";
      return false;
    }
  }
  std::vector<int> seen(dataset.cameras.size(), 0);
  for (const Sample& sample : dataset.samples) {
    std::set<std::string> in_sample;
    for (const CameraView& view : sample.views) {
      const int index = RigCameraIndex(dataset, view.camera);
      if (index < 0) {
        *error = "sample \"" + sample.id + "\": view of camera '" +
                 view.camera + "', which is not in 'cameras'";
        return false;
      }
      if (!in_sample.insert(view.camera).second) {
        *error = "sample \"" + sample.id + "\": two views of camera '" +
                 view.camera + "' (one per camera and sample)";
        return false;
      }
      ++seen[index];
    }
  }
  for (size_t i = 0; i < seen.size(); ++i) {
    if (seen[i] < kMinRigSamplesPerCamera) {
      *error = "camera '" + dataset.cameras[i].id + "' sees the target in " +
               std::to_string(seen[i]) + " sample" +
               (seen[i] == 1 ? "" : "s") + "; each camera needs at least " +
               std::to_string(kMinRigSamplesPerCamera);
      return false;
    }
  }
  return true;
}

Dataset RigCameraDataset(const Dataset& rig, int index) {
  const RigCamera& camera = rig.cameras.at(index);
  Dataset out;
  out.setup = rig.setup;
  out.camera = camera.model;
  out.target = rig.target;
  out.robot = rig.robot;
  for (const Sample& sample : rig.samples) {
    for (const CameraView& view : sample.views) {
      if (view.camera != camera.id) continue;
      Sample single;
      single.id = sample.id;
      single.image = view.image;
      single.base_from_flange = sample.base_from_flange;
      single.joints = sample.joints;
      single.corners = view.corners;
      single.camera_from_target = view.camera_from_target;
      out.samples.push_back(single);
    }
  }
  if (rig.ground_truth.has_value()) {
    for (const auto& [id, pose] : rig.ground_truth->cameras) {
      if (id != camera.id) continue;
      GroundTruth truth = *rig.ground_truth;
      truth.cameras.clear();
      if (rig.setup == Setup::kEyeInHand) {
        truth.robot_side = pose;
      } else {
        truth.world_side = pose;
      }
      out.ground_truth = truth;
    }
  }
  return out;
}

}  // namespace handeye
