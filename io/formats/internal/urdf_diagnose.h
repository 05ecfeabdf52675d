// What is wrong with a URDF that urdfdom refuses (it says only that it
// failed), found with tinyxml2: the first joint or link at fault, named.
#ifndef HANDEYE_IO_FORMATS_INTERNAL_URDF_DIAGNOSE_H_
#define HANDEYE_IO_FORMATS_INTERNAL_URDF_DIAGNOSE_H_

#include <string>

namespace handeye {
namespace internal {

// "" when no fault is found; else one line (without the file name), e.g.
// "joint 'elbow': parent link 'upper_arm' is not a link of the URDF" or
// "joint 'wrist_1': origin xyz '0 nan 0': expected 3 finite numbers".
// Checks: well-formed XML with a <robot> root; every <link> and <joint>
// named, no name twice; every joint's type known, its <parent> and
// <child> links present; origin xyz / rpy and axis xyz three finite
// numbers; limits finite.
std::string DiagnoseUrdf(const std::string& file);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_INTERNAL_URDF_DIAGNOSE_H_
