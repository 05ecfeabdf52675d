// The symmetries of a target's corner layout, and the choice of one
// labelling per view that is consistent with the robot motion.
//
// A rectangular chessboard or circle grid looks the same after a half turn
// (a square one after a quarter turn too), so a detector can label the same
// physical corner 0 in one view and N-1 in the next. Such a view is not bad:
// its target frame is the true one turned about the board normal. For views
// i, j of A_i X = Y B_i, A_i^-1 A_j X = X B_i^-1 B_j, so the rotation angle
// of A_i^-1 A_j equals that of B_i^-1 B_j whatever X is. The labelling of
// each view is chosen to make those angles agree with the views already
// fixed, starting from the first view's labelling.
#ifndef HANDEYE_CORE_TARGET_SYMMETRY_H_
#define HANDEYE_CORE_TARGET_SYMMETRY_H_

#include <vector>

#include "core/rigid3.h"
#include "core/target.h"

namespace handeye {

struct TargetSymmetry {
  int quarter_turns = 0;  // 0 (identity), 1, 2 or 3
  // new id of the corner labelled k by the detector: id_map[k].
  std::vector<int> id_map;
  // new_from_old: maps points in the detector's target frame into the
  // relabelled one. camera_from_new = camera_from_old * new_from_old^-1.
  Rigid3d new_from_old;
};

// The identity first, then the half turn, then (square grids only) the
// quarter turns. Only chessboards and symmetric circle grids have more than
// the identity; ChArUco ids come from the markers and an asymmetric grid has
// no symmetry.
std::vector<TargetSymmetry> TargetSymmetries(const TargetSpec& target);

// For each view, the index into `symmetries` to apply to its labelling.
// a[i], b[i] are the view's A_i and B_i (B_i = target_from_camera in the
// detector's labelling). View 0 keeps its labelling.
std::vector<int> ChooseTargetSymmetries(
    const std::vector<Rigid3d>& a, const std::vector<Rigid3d>& b,
    const std::vector<TargetSymmetry>& symmetries);

}  // namespace handeye

#endif  // HANDEYE_CORE_TARGET_SYMMETRY_H_
