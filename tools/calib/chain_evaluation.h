// The evaluation of a calibrated chain (robot pose -> the two unknowns ->
// camera): the estimate a closed form or the refinement gives, the
// base_from_flange it implies for a sample, the observed minus predicted
// pixel of every corner through it, their RMS and the per-view robot
// corrections it holds. Used by the QA report, leave-one-out, the rig and
// the bench, with the progress callback of leave-one-out's folds. Pixels,
// degrees and millimetres as the fields say; frames named
// target_from_source.
#ifndef HANDEYE_TOOLS_CALIB_CHAIN_EVALUATION_H_
#define HANDEYE_TOOLS_CALIB_CHAIN_EVALUATION_H_

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "io/formats/report_data.h"
#include "refine/refinement.h"

namespace handeye {

// A calibrated chain: the two unknowns, and what the refinement changed
// beyond them (all optional: a closed form has none of these).
struct ChainEstimate {
  Rigid3d robot_side;  // flange_from_camera | flange_from_target
  Rigid3d world_side;  // base_from_target | base_from_camera
  std::optional<RobotModel> robot;    // refined kinematics
  std::optional<CameraModel> camera;  // refined intrinsics
  // Per-view robot corrections by sample id (RefineResult's).
  std::map<std::string, std::vector<double>> joint_corrections;
  std::map<std::string, Rigid3d> corrected_base_from_flange;
};
ChainEstimate EstimateOf(const RefineResult& refined);
ChainEstimate EstimateOf(const Rigid3d& robot_side, const Rigid3d& world_side);

// base_from_flange of a sample under `estimate`: the corrected pose, else
// the forward kinematics of (joints + correction) through the refined (else
// the dataset's) robot, else the measured pose. False when the sample has
// no robot pose.
bool EstimatedBaseFromFlange(const Dataset& dataset,
                             const Sample& sample,
                             const ChainEstimate& estimate,
                             Rigid3d* base_from_flange);

// Observed minus predicted pixel of every corner of every sample with
// corners, through robot pose -> estimate -> camera (the refined camera when
// there is one). `rejected` holds "sample_id/corner_id" keys and whole
// sample ids of what the refinement rejected (kept = false). Values are
// rounded to 1e-4 px (the file stays short; far below any noise). Corners
// that project behind the camera are left out.
std::vector<CornerResidual> ComputeCornerResiduals(
    const Dataset& dataset,
    const ChainEstimate& estimate,
    const std::vector<std::string>& rejected);
// The `rejected` keys of a refinement's summary.
std::vector<std::string> RejectedKeys(const RefineSummary& summary);
// Per-corner Euclidean RMS of `residuals` (kept ones only when `kept_only`).
double ResidualRms(const std::vector<CornerResidual>& residuals,
                   bool kept_only);

// Per-view corrections of the robot measurement (joint or pose
// corrections) as measured^-1 * corrected: rotation angle and translation.
std::vector<ViewCorrection> ComputeViewCorrections(
    const Dataset& dataset, const ChainEstimate& estimate);

// Leave-one-out evaluates the chain fold by fold (tools/calib/leave_one_out.h,
// reached from the report and the rig): this is called after every fold
// with the folds done, the folds in all and the seconds since the start.
using LeaveOneOutProgress =
    std::function<void(int done, int total, double elapsed_s)>;

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_CHAIN_EVALUATION_H_
