// Plausibility guards: QA checks (tools/calib/qa_verdict.h) whose failure
// means the data's conventions, not the camera or the robot, are wrong:
//   "plausible robot noise"       an estimated robot component above what
//                                 any robot has (QaLimits::max_plausible_*);
//   "plausible flange motion"     the flange moving less than a few mm in
//                                 all while turning tens of degrees (robot
//                                 lengths in m read as mm);
//   "plausible camera-target distance"  the distances PnP measures from the
//                                 target's size against those the answer
//                                 implies through the robot (a length unit);
//   "plausible distance from the base"  a camera or target farther than
//                                 20 m from the robot's base.
// Their cause is "the data's conventions"; `handeye diagnose` names which.
#ifndef HANDEYE_TOOLS_CALIB_PLAUSIBILITY_H_
#define HANDEYE_TOOLS_CALIB_PLAUSIBILITY_H_

#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/rigid3.h"
#include "io/formats/report_data.h"
#include "io/formats/result_io.h"

namespace handeye {

struct ViewRecord;  // tools/calib/pipeline.h
struct QaLimits;    // tools/calib/qa_verdict.h

inline constexpr char kConventionsCause[] = "data's conventions";
// The cause of a failing guard when the diagnosis clears the conventions.
inline constexpr char kConventionsClearedCause[] =
    "camera model or detection (the file's conventions fit best: not the "
    "robot, not the conventions)";

// What the guards need beyond result.yaml, from the run's views.
struct PlausibilityFacts {
  bool available = false;
  double flange_travel_m = 0.0;  // largest distance from the first flange
  double flange_turn_rad = 0.0;  // largest rotation from the first flange
  // Median over the views with corners of |t| of PnP's camera_from_target
  // over |t| of the answer's (through the measured robot pose); 0: none.
  double pnp_distance_ratio = 0.0;
  double farthest_m = 0.0;       // camera or target from the base
  std::string farthest;          // "the camera" | "the target"
  // The diagnosis (tools/calib/diagnose.h) ranks the file as given first:
  // a failing guard is then not the conventions' doing, and its cause
  // says so.
  bool conventions_fit = false;
};

// The facts of the used views under the answer (robot_side, world_side as
// named by core/axyb_mapping.h).
PlausibilityFacts ComputePlausibilityFacts(
    const Dataset& dataset, const std::vector<ViewRecord>& records,
    const Rigid3d& robot_side, const Rigid3d& world_side);

// Appends those of the four checks that apply (the robot one with an
// estimated robot component; the others with `facts`: the flange one when
// the flange turns at least plausible_turn_deg, the distance one with PnP
// poses). Checks that do not apply are left out, not listed as n/a.
void AddPlausibilityChecks(const CalibrationResult& result,
                           const PlausibilityFacts* facts,
                           const QaLimits& limits,
                           std::vector<QaCheck>* checks);

// True for the checks above (their cause is kConventionsCause).
bool IsPlausibilityCheck(const std::string& name);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_CALIB_PLAUSIBILITY_H_
