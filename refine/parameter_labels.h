// Names, units and free coordinates of the parameter blocks of a refinement
// problem, shared by the identifiability analysis and the covariance.
#ifndef HANDEYE_REFINE_PARAMETER_LABELS_H_
#define HANDEYE_REFINE_PARAMETER_LABELS_H_

#include <string>
#include <vector>

namespace handeye {

// One parameter block as the analyses see it.
//  * A pose block (kind kPose) lives on RigidRightManifold; its coordinates
//    are its 6 tangent directions [rx ry rz tx ty tz] and are always free.
//  * A Euclidean block (kind kEuclidean) has one coordinate per double; the
//    `free` mask says which ones are refined (the others are held by a
//    ceres::SubsetManifold, or the whole block is constant when none is).
// `names`, `units`, `to_human` and `values` have one entry per coordinate:
// full labels ("robot.joint2.theta"), the human unit ("deg", "mm", "px",
// ""), the factor from SI to that unit, and the current value in SI (for a
// pose: the rotation vector and translation of the pose itself).
struct LabeledBlock {
  enum class Kind { kPose, kEuclidean };

  double* values_ptr = nullptr;  // the block as registered in the problem
  Kind kind = Kind::kEuclidean;
  std::string block_name;  // "flange_from_camera", "robot", "camera"
  std::vector<std::string> names;
  std::vector<std::string> units;
  std::vector<double> to_human;
  std::vector<double> values;
  std::vector<bool> free;

  int NumFree() const {
    int n = 0;
    for (bool f : free) n += f ? 1 : 0;
    return n;
  }
};

}  // namespace handeye

#endif  // HANDEYE_REFINE_PARAMETER_LABELS_H_
