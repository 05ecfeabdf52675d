// Calibrate() for a camera rig (core/rig.h): per camera, detection of its
// images, intrinsics when missing, PnP and every closed form on that
// camera's own A_i X = Y B_i; then one joint refinement of all cameras'
// transforms and the shared one (refine/rig_refinement.h), and the result
// in the rig's frame names with the camera-to-camera transforms.
//
// Each camera's views are brought to one labelling of a symmetric target
// (UnifyTargetLabels), then every camera to camera 0's
// (tools/calib/internal/rig_labels.h); views set aside by PnP leave the
// joint refinement. With leave_one_out, each robot pose (sample) is held out
// in turn with all its views (tools/calib/internal/rig_leave_one_out.h):
// the held-out views' RMS per camera in result.report->leave_one_out and
// the jackknife scatter on every uncertainty row. result.report carries the
// QA verdict (EvaluateQa: per camera and over every transform of the rig).
//
// refine_intrinsics refines each camera's intrinsics in the joint problem
// (rows "<camera id>.fx" ..); out->dataset then carries the refined models.
// The noise model: robot_noise pose (or --pose_sigma_deg/_mm) estimates one
// robot-pose error per sample, shared by every camera of it, joints (or
// --joint_sigma_deg, with the robot's joints in every sample) one
// joint-reading error per sample (refine/rig_refinement.h), result.noise
// "pose" / "joints"; none takes the poses as exact; auto chooses as the
// single-camera path does (the joint model when every sample has the
// joints, else the pose model, by the score and likelihood-ratio tests),
// result.noise.chosen_by naming the test and its value. Leave-one-out
// refits every fold with the chosen model.
//
// Left out against the single-camera path, refused with kBadInput when
// asked for: refine_robot.
#ifndef HANDEYE_TOOLS_CALIB_CALIBRATE_RIG_H_
#define HANDEYE_TOOLS_CALIB_CALIBRATE_RIG_H_

#include <string>
#include <vector>

#include "core/dataset.h"
#include "tools/calib/calibrate.h"

namespace handeye {

// Each camera's views as a single-camera dataset (core/rig.h
// RigCameraDataset) whose sample ids are "<sample id>/<camera id>", the ids
// of the rig's residual rows and report corners: what WriteOverlays
// (tools/calib/calibrate_outputs.h) takes, one camera at a time.
std::vector<Dataset> RigViewDatasets(const Dataset& rig);

// Called by Calibrate() for a dataset with `cameras`; same contract.
// out->runs holds the first camera's closed forms; out->result.rig the
// rig's transforms.
bool CalibrateRig(const CalibrateOptions& options, const Dataset& dataset,
                  CalibrateOutput* out, std::string* error);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_CALIBRATE_RIG_H_
