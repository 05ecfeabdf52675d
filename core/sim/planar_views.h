// Candidate flange poses of a robot whose joint axes are all parallel (a
// SCARA or a palletiser, core/kinematics.h IsPlanarChain): such a robot can
// only turn the flange about that axis, so the simulator samples the moving
// frame (the camera for eye_in_hand, the target for eye_to_hand) by a turn
// about the axis through a pivot and a shift, and solves the inverse
// kinematics for the flange pose that realises it.
#ifndef HANDEYE_CORE_SIM_PLANAR_VIEWS_H_
#define HANDEYE_CORE_SIM_PLANAR_VIEWS_H_

#include <Eigen/Core>

#include "core/kinematics.h"
#include "core/rigid3.h"
#include "core/sim/synthetic_scene.h"

namespace handeye {

// How far a planar robot's views spread from the home view.
struct PlanarViewRange {
  double max_turn = 60.0 * M_PI / 180.0;  // about the axis, radians
  double max_shift = 0.15;                // across the axis, m (a disc)
  double max_lift = 0.12;                 // along the axis, m
};

// The common joint axis of a planar chain, in the base frame.
Eigen::Vector3d PlanarChainAxis(const RobotModel& robot);

// A candidate base_from_flange: the moving frame of the home pose
// (base_from_moving = home_flange * flange_from_moving) turned by a uniform
// angle in +-max_turn about `axis` through `pivot` (base frame), then
// shifted by a uniform point of the disc across the axis and a uniform lift
// along it; the flange follows: base_from_flange = base_from_moving *
// flange_from_moving^-1.
Rigid3d SamplePlanarFlangePose(const Rigid3d& home_flange,
                               const Rigid3d& flange_from_moving,
                               const Eigen::Vector3d& axis,
                               const Eigen::Vector3d& pivot,
                               const PlanarViewRange& range,
                               SceneRandom* rng);

}  // namespace handeye

#endif  // HANDEYE_CORE_SIM_PLANAR_VIEWS_H_
