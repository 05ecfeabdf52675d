// URDF robot models (io/formats/FORMATS.md "Robot models"): the serial chain
// between two links of a URDF file, read with urdfdom, as a RobotModel of
// core/kinematics.h (fixed joints folded into the links; revolute,
// continuous and prismatic joints with their axes and limits), and the
// refined chain written back as a URDF whose joint origins carry the
// calibration.
#ifndef HANDEYE_IO_FORMATS_URDF_CHAIN_H_
#define HANDEYE_IO_FORMATS_URDF_CHAIN_H_

#include <string>

#include "core/kinematics.h"

namespace handeye {

// Loads the chain from `base_link` down to `tip_link` of the URDF `file`.
// Fails (false, one line in *error naming the file and the link or joint)
// on an unreadable or malformed file, an unknown link, a tip that is not
// below the base, a floating or planar joint on the chain, or a joint with
// a zero axis. The model keeps `file`, `base_link` and `tip_link` in
// urdf_source; base_from_link0 is the identity.
bool LoadUrdfChain(const std::string& file, const std::string& base_link,
                   const std::string& tip_link, RobotModel* model,
                   std::string* error);

// Writes `robot` (a URDF chain, e.g. a refined model) to `path` as its
// source URDF (read with tinyxml2, everything else kept) with the chain's
// joint origins replaced by the model's, to full precision: each
// joint's zero offset is folded into its origin (a rotation about, or a
// translation along, the joint's axis), so that the file's kinematics are
// the model's. Atomic; false with *error on failure.
bool ExportUrdf(const RobotModel& robot, const std::string& path,
                std::string* error);

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_URDF_CHAIN_H_
