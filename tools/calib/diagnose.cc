#include "tools/calib/diagnose.h"

#include "core/rig.h"
#include "io/formats/dataset_angle_unit.h"
#include "io/formats/sha256.h"

namespace handeye {
namespace {

// The single-camera dataset diagnosed: the dataset, or a rig's first camera.
Dataset DiagnosedCamera(const Dataset& dataset, std::string* camera) {
  camera->clear();
  if (!IsRig(dataset)) return dataset;
  *camera = dataset.cameras.front().id;
  return RigCameraDataset(dataset, 0);
}

void ScaleRobotLengths(double s, RobotModel* robot) {
  for (DhJoint& j : robot->joints) {
    j.a *= s;
    j.d *= s;
    if (j.type == JointType::kPrismatic) {
      j.lower *= s;
      j.upper *= s;
    }
  }
  for (UrdfJoint& u : robot->urdf) {
    u.fixed_before.translation *= s;
    u.origin.translation *= s;
  }
  robot->base_from_link0.translation *= s;
  robot->last_from_flange.translation *= s;
}

void ScaleTarget(double s, TargetSpec* target) {
  target->square *= s;
  target->marker *= s;
  for (Eigen::Vector3d& p : target->points) p *= s;
}

void ApplyToSample(const Interpretation& in, std::optional<Rigid3d>* robot,
                   std::optional<Rigid3d>* camera) {
  if (robot->has_value()) {
    if (in.robot_inverted) **robot = (*robot)->Inverse();
    (*robot)->translation *= in.robot_length_scale;
  }
  if (camera->has_value()) {
    if (in.camera_inverted) **camera = (*camera)->Inverse();
    (*camera)->translation *= in.camera_length_scale;
  }
}

}  // namespace

DatasetDiagnosis DiagnoseViews(const DiagnoseOptions& options,
                               const Dataset& dataset,
                               const std::vector<ViewRecord>& records) {
  DatasetDiagnosis out;
  DiagnoseFile& file = out.file;
  file.dataset_path = options.dataset_path.empty() ? "builtin:simulated"
                                                   : options.dataset_path;
  file.declared_setup = dataset.setup;
  std::string sha, sha_error;
  if (!options.dataset_path.empty() &&
      Sha256OfFile(options.dataset_path, &sha, &sha_error)) {
    file.dataset_sha256 = sha;
  }
  std::string camera_id;
  const Dataset single = DiagnosedCamera(dataset, &camera_id);
  file.camera = camera_id;
  // `dataset` may be the rig or (from calibrate) the single camera already.
  const Dataset& views = records.size() == single.samples.size() ? single
                                                                 : dataset;
  DiagnosisInput input;
  input.declared_setup = dataset.setup;
  bool any_pnp = false, any_measured = false, any_joints = false,
       any_pose = false;
  std::vector<size_t> used;
  for (size_t i = 0; i < records.size() && i < views.samples.size(); ++i) {
    if (!records[i].used) continue;
    used.push_back(i);
    const Sample& s = views.samples[i];
    input.as_read.base_from_flange.push_back(records[i].base_from_flange);
    input.as_read.camera_from_target.push_back(records[i].camera_from_target);
    (s.camera_from_target.has_value() ? any_measured : any_pnp) = true;
    (s.base_from_flange.has_value() ? any_pose : any_joints) = true;
  }
  out.images = any_pnp;
  out.joints = any_joints;
  file.views = static_cast<int>(used.size());
  input.robot_poses_given = any_pose && !any_joints;
  input.camera_poses_measured = any_measured && !any_pnp;
  if (any_joints) {
    file.notes.push_back(
        "robot poses from the joints: their direction cannot be inverted "
        "(the setup and the robot model's length unit are tried)");
  }
  if (any_pnp) {
    file.notes.push_back(
        "camera poses from PnP on the corners: their direction is the "
        "camera's own (not inverted); the camera lengths are the target's "
        "size");
  }
  if (!camera_id.empty()) {
    file.notes.push_back("a camera rig: diagnosed on its first camera, " +
                         camera_id);
  }
  // The other angle unit: the file read again, the same views paired.
  if (!options.dataset_path.empty()) {
    OtherAngleUnitReading other;
    std::string error;
    if (!ReadDatasetWithOtherAngleUnit(options.dataset_path, &other,
                                       &error)) {
      file.notes.push_back("angle unit not tried: " + error);
    } else if (!other.applies) {
      file.notes.push_back(
          "angle unit not tried: the file's rotations are quaternions or "
          "matrices, which carry no unit");
    } else if (!other.read) {
      file.notes.push_back("angle unit not tried: read with the other unit "
                           "the file is refused (" + other.note + ")");
    } else {
      std::string ignored;
      const Dataset o = DiagnosedCamera(other.dataset, &ignored);
      bool complete = o.samples.size() == views.samples.size();
      PoseReading& r = input.other_angle_reading;
      for (size_t k = 0; complete && k < used.size(); ++k) {
        const Sample& s = o.samples[used[k]];
        Rigid3d bff;
        complete = SampleBaseFromFlange(o, s, &bff);
        r.base_from_flange.push_back(bff);
        r.camera_from_target.push_back(
            s.camera_from_target.value_or(records[used[k]].camera_from_target));
      }
      input.has_other_angle_reading = complete;
      if (!complete) {
        file.notes.push_back("angle unit not tried: the views do not pair "
                             "with the other reading");
      }
    }
  }
  file.diagnosis = DiagnoseInterpretations(input, options.fit);
  file.fix = FixSentence(file.diagnosis, dataset.setup, out.images,
                         out.joints);
  return out;
}

bool DiagnoseDataset(const DiagnoseOptions& options, const Dataset& dataset,
                     DatasetDiagnosis* out, std::string* error,
                     bool* undetermined) {
  *undetermined = false;
  std::string camera_id;
  Dataset single = DiagnosedCamera(dataset, &camera_id);
  std::vector<ViewRecord> records;
  IntrinsicsCalibration intrinsics;
  if (!DetectCorners(options.dataset_path, &single, &records,
                     options.show_progress, error)) {
    return false;
  }
  if (!CalibrateIntrinsicsIfMissing(&single, records, &intrinsics, error)) {
    *undetermined = true;
    return false;
  }
  ComputeViewPoses(single, &records);
  UnifyTargetLabels(&single, &records);  // refuses nothing: it only helps
  int used = 0;
  for (const ViewRecord& r : records) used += r.used ? 1 : 0;
  if (used < 3) {
    *error = "only " + std::to_string(used) +
             " views have a robot pose and a target pose; the diagnosis "
             "needs at least 3";
    *undetermined = true;
    return false;
  }
  Dataset prepared = dataset;
  if (!IsRig(dataset)) prepared = single;
  *out = DiagnoseViews(options, IsRig(dataset) ? dataset : prepared, records);
  return true;
}

Dataset ApplyInterpretationToDataset(const Dataset& dataset,
                                     const Interpretation& in) {
  Dataset out = dataset;
  out.setup = in.setup;
  if (in.robot_length_scale != 1.0 && out.robot.has_value()) {
    ScaleRobotLengths(in.robot_length_scale, &*out.robot);
  }
  bool corners = false;
  for (Sample& s : out.samples) {
    ApplyToSample(in, &s.base_from_flange, &s.camera_from_target);
    corners |= !s.corners.empty() || !s.image.empty();
    for (CameraView& v : s.views) {
      std::optional<Rigid3d> none;
      ApplyToSample(in, &none, &v.camera_from_target);
      corners |= !v.corners.empty() || !v.image.empty();
    }
  }
  if (corners && in.camera_length_scale != 1.0 && out.target.has_value()) {
    ScaleTarget(in.camera_length_scale, &*out.target);
  }
  return out;
}

}  // namespace handeye
