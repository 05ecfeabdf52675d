// Internal to the rig calibration (tools/calib/calibrate_rig.cc): leave one
// robot pose (sample) out of a camera rig, with every view of it.
//
// Each fold removes one sample from the rig, solves the joint refinement
// (refine/rig_refinement.h, seeded by the full answer, covariance off) and
// each camera's closed form on its remaining views, and predicts the held-
// out sample's views of every camera through that camera's chain
// (tools/calib/leave_one_out.h HeldOutRms, HeldOutPoseResidual), so a row
// is one held-out view "<sample>/<camera>". The jackknife scatter of every
// unknown and every derived camera-to-camera transform is the single
// camera's (JackknifeStd: one definition), applied transform by transform.
#ifndef HANDEYE_TOOLS_CALIB_INTERNAL_RIG_LEAVE_ONE_OUT_H_
#define HANDEYE_TOOLS_CALIB_INTERNAL_RIG_LEAVE_ONE_OUT_H_

#include <map>
#include <string>
#include <vector>

#include "core/closed_form.h"
#include "core/dataset.h"
#include "io/formats/report_data.h"
#include "refine/rig_refinement.h"
#include "tools/calib/leave_one_out.h"

namespace handeye {

struct RigLeaveOneOut {
  std::vector<LeaveOneOutRow> rows;  // one per held-out view
  // Folds run (samples held out) and those the refinement failed on or
  // that left a camera with fewer than kMinRigSamplesPerCamera samples.
  int folds = 0;
  int failed = 0;
  // Keyed as the uncertainty rows (<transform>.rx .. .tz, deg and mm);
  // empty unless every fold answered (and there are at least two).
  std::map<std::string, double> jackknife_std;
  // The RMS pooled over every held-out corner, refined and closed form
  // (< 0 when there was none).
  double pooled_refined_px = -1.0;
  double pooled_closed_form_px = -1.0;
};

// `rig`: the dataset the joint refinement used (corners detected, views set
// aside removed); `full`: its answer; `options`: its options.
RigLeaveOneOut RigLeaveOneSampleOut(const Dataset& rig,
                                    ClosedFormMethod method,
                                    const RigRefineResult& full,
                                    const RefineOptions& options,
                                    const LeaveOneOutProgress& progress);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_INTERNAL_RIG_LEAVE_ONE_OUT_H_
