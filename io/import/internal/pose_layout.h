// Robot poses written as plain numbers (`handeye import --from=folder`): the
// layout told from how many numbers a pose has, and the conventions a bare
// list of numbers cannot state decided from the numbers themselves where
// they can (import_folder.cc documents each rule). Internal to io/import.
#ifndef HANDEYE_IO_IMPORT_INTERNAL_POSE_LAYOUT_H_
#define HANDEYE_IO_IMPORT_INTERNAL_POSE_LAYOUT_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/rigid3.h"

namespace handeye {
namespace internal {

// The numbers of one pose and where they start (file, 1-based line).
struct PoseNumbers {
  std::vector<double> values;
  std::string file;
  int line = 0;
};

// The numbers of each line of `text` that holds any: fields separated by
// blanks, commas, semicolons, '|' or brackets; lines starting with '#', '%'
// or "//" and blank lines skipped. A first line made only of words (a
// header) is skipped and its text returned in `header`. Refuses (error
// "file:line: ...") a field that is not a number.
bool ReadNumberLines(const std::string& text, const std::string& file,
                     std::vector<PoseNumbers>* lines, std::string* header,
                     std::string* error);

// Conventions given by the user; each unset one is decided from the data.
struct PoseConventions {
  std::optional<double> metres_per_unit;
  std::string robot_pose;        // "" | base_from_flange | flange_from_base
  std::string quaternion_order;  // "" | xyzw | wxyz
  std::string rotation;          // "" | rotvec | euler_<3 axes>
  std::string angle_unit;        // "" | rad | deg
};

// True for "rotvec" and "euler_" + three of x, y, z (no two neighbours
// alike), all lower case (about the fixed axes, extrinsic) or all upper
// case (about the moving axes, intrinsic), as SciPy names them.
bool IsRotationName(const std::string& name);

// The rotation of Euler angles (radians) in the order `axes` names them:
// "xyz" (extrinsic) is Rz(c) Ry(b) Rx(a), "XYZ" (intrinsic) Rx(a) Ry(b)
// Rz(c). `axes` must pass IsRotationName without its "euler_".
Eigen::Matrix3d EulerRotation(const std::string& axes,
                              const Eigen::Vector3d& angles);

// Every pose of `poses` (all the same count: 16 or 12 row-major numbers,
// 7 = position + quaternion, 6 = position + rotation vector or Euler
// angles) as base_from_flange in metres, each choice the numbers cannot
// state taken from `given` or decided from the data and recorded once in
// `notes` with the flag that overrides it. Refuses (error naming file and
// line) another count, a mixture of counts, a matrix that is not a rigid
// transform or a rotation past io/formats/FORMATS.md's tolerances.
bool PosesFromNumbers(const std::vector<PoseNumbers>& poses,
                      const PoseConventions& given,
                      std::vector<Rigid3d>* base_from_flange,
                      std::vector<std::string>* notes, std::string* error);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_IMPORT_INTERNAL_POSE_LAYOUT_H_
