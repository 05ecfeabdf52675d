#include "tools/calib/plausibility.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/axyb_mapping.h"
#include "core/rotation.h"
#include "core/statistics.h"
#include "tools/calib/pipeline.h"
#include "tools/calib/qa_verdict.h"

namespace handeye {
namespace {

constexpr char kFlangeCheck[] = "plausible flange motion";
constexpr char kDistanceCheck[] = "plausible camera-target distance";
constexpr char kBaseCheck[] = "plausible distance from the base";

// The largest estimated robot component against the plausible limits: the
// rotation and the revolute joints in deg, the translation in mm (each
// read in its own unit).
QaCheck RobotNoiseCheck(const CalibrationResult& result,
                        const QaLimits& limits) {
  double worst_ratio = -1.0, value = 0.0, limit = 0.0;
  std::string unit;
  if (result.noise.has_value()) {
    for (const ResultNoiseComponent& n : result.noise->components) {
      if (!n.estimated || n.name.rfind("robot.", 0) != 0) continue;
      double v = n.sigma, l = 0.0;
      std::string u;
      if (n.unit == "deg" || n.unit == "rad") {
        v *= n.unit == "rad" ? kRadToDeg : 1.0;
        l = limits.max_plausible_robot_deg;
        u = "deg";
      } else if (n.unit == "mm" || n.unit == "m") {
        if (n.name.rfind("robot.joint", 0) == 0) continue;  // prismatic
        v *= n.unit == "m" ? 1e3 : 1.0;
        l = limits.max_plausible_robot_mm;
        u = "mm";
      } else {
        continue;
      }
      const double ratio = l > 0.0 ? v / l : 0.0;
      if (ratio > worst_ratio) {
        worst_ratio = ratio;
        value = v;
        limit = l;
        unit = u;
      }
    }
  }
  if (worst_ratio < 0.0) {
    QaCheck c{kPlausibleRobotNoiseCheck,
              std::numeric_limits<double>::quiet_NaN(),
              limits.max_plausible_robot_deg, "deg", true,
              "no estimated robot component"};
    c.applies = false;
    return c;
  }
  return QaCheck{kPlausibleRobotNoiseCheck, value, limit, unit,
                 value <= limit, ""};
}

}  // namespace

bool IsPlausibilityCheck(const std::string& name) {
  return name == kPlausibleRobotNoiseCheck || name == kFlangeCheck ||
         name == kDistanceCheck || name == kBaseCheck;
}

PlausibilityFacts ComputePlausibilityFacts(
    const Dataset& dataset, const std::vector<ViewRecord>& records,
    const Rigid3d& robot_side, const Rigid3d& world_side) {
  PlausibilityFacts f;
  const ViewRecord* first = nullptr;
  std::vector<double> ratios;
  for (size_t i = 0; i < records.size(); ++i) {
    const ViewRecord& r = records[i];
    if (!r.used) continue;
    f.available = true;
    if (first == nullptr) first = &r;
    const Rigid3d& bff = r.base_from_flange;
    f.flange_travel_m =
        std::max(f.flange_travel_m,
                 (bff.translation - first->base_from_flange.translation).norm());
    f.flange_turn_rad = std::max(
        f.flange_turn_rad,
        RotationDistance(bff.RotationMatrix(),
                         first->base_from_flange.RotationMatrix()));
    // The camera and the target in the base frame.
    const Rigid3d base_from_camera = dataset.setup == Setup::kEyeInHand
                                         ? bff * robot_side
                                         : world_side;
    const Rigid3d base_from_target = dataset.setup == Setup::kEyeInHand
                                         ? world_side
                                         : bff * robot_side;
    for (const auto& [what, pose] :
         {std::make_pair("the camera", base_from_camera),
          std::make_pair("the target", base_from_target)}) {
      if (pose.translation.norm() > f.farthest_m) {
        f.farthest_m = pose.translation.norm();
        f.farthest = what;
      }
    }
    if (i < dataset.samples.size() && r.pnp_rms_px > 0.0 &&
        !dataset.samples[i].corners.empty()) {
      const double implied =
          SceneCameraFromTarget(dataset.setup, robot_side, world_side, bff)
              .translation.norm();
      if (implied > 0.0) {
        ratios.push_back(r.camera_from_target.translation.norm() / implied);
      }
    }
  }
  if (!ratios.empty()) f.pnp_distance_ratio = Median(ratios);
  return f;
}

void AddPlausibilityChecks(const CalibrationResult& result,
                           const PlausibilityFacts* facts,
                           const QaLimits& limits,
                           std::vector<QaCheck>* checks) {
  const QaCheck robot = RobotNoiseCheck(result, limits);
  if (robot.applies) checks->push_back(robot);
  if (facts == nullptr || !facts->available) return;
  const double turn_deg = facts->flange_turn_rad * kRadToDeg;
  if (turn_deg >= limits.plausible_turn_deg) {
    QaCheck c{kFlangeCheck, facts->flange_travel_m * 1e3,
              limits.min_plausible_travel_mm, "mm", true, ""};
    c.pass = c.value >= c.limit;
    checks->push_back(c);
  }
  if (facts->pnp_distance_ratio > 0.0) {
    const double r = facts->pnp_distance_ratio;
    QaCheck c{kDistanceCheck, r, limits.max_distance_ratio, "ratio", true,
              ""};
    c.pass = r <= limits.max_distance_ratio &&
             r >= 1.0 / limits.max_distance_ratio;
    checks->push_back(c);
  }
  QaCheck base{kBaseCheck, facts->farthest_m * 1e3,
               limits.max_distance_from_base_m * 1e3, "mm", true, ""};
  base.pass = facts->farthest_m <= limits.max_distance_from_base_m;
  checks->push_back(base);
}

}  // namespace handeye
