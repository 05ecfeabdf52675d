// Numerical inverse kinematics for the simulator: the robot joints that put
// the flange at a goal pose.
#ifndef HANDEYE_CORE_SIM_INVERSE_KINEMATICS_H_
#define HANDEYE_CORE_SIM_INVERSE_KINEMATICS_H_

#include <vector>

#include "core/kinematics.h"
#include "core/rigid3.h"

namespace handeye {

// Damped least-squares inverse kinematics (Levenberg-style, geometric
// Jacobian) of `robot` to `goal` (base_from_flange), from `start`. Converges
// to 1e-10 m / rad in a few iterations near the start; returns false when it
// does not within the iteration cap, or when the solution is within
// 1e-2 of a kinematic singularity (smallest singular value of the 6 x n
// Jacobian, of its n nonzero ones for fewer than six joints; the columns
// mix m and rad: for an arm of ~0.5 m scale the two are comparable).
bool SolveInverseKinematics(const RobotModel& robot,
                            const Rigid3d& goal,
                            const std::vector<double>& start,
                            std::vector<double>* joints);

}  // namespace handeye

#endif  // HANDEYE_CORE_SIM_INVERSE_KINEMATICS_H_
