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

#include <cmath>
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

// A view's rotation-angle residual against the others: the median over
// views i != j of |angle(A_i^-1 A_j) - angle(B_i^-1 B_j)| (radians). Zero
// for noise-free data with a correct robot, whatever X and Y are.
std::vector<double> MotionAngleResiduals(const std::vector<Rigid3d>& a,
                                         const std::vector<Rigid3d>& b);

// A turned view's residual must fall to this after its relabelling for the
// relabelling to count as explaining it (radians; far above the angle noise
// of a usable robot and PnP, far below what a half turn changes).
inline constexpr double kRelabelToleranceRad = 2.0 * M_PI / 180.0;

// The guarded choice of labellings behind the pipeline's relabelling.
struct TargetLabelDecision {
  // The symmetry to apply to each view (index into `symmetries`; 0 keeps
  // the detector's labelling), after the guard below.
  std::vector<int> choice;
  // Views whose labelling disagrees with the robot motion, counted against
  // the labelling most views share (so a turned first view is not all the
  // others turned).
  int proposed = 0;
  // Of those, the views the residual test accepted: relabelled, the view's
  // MotionAngleResiduals falls to kRelabelToleranceRad or less; rejected
  // ones keep their labelling.
  int relabelled = 0;
  int rejected = 0;
  // More than a third of the views disagree: a symmetric board does not
  // explain that, a wrong robot model or inverted poses do. `choice` is
  // then all zeros.
  bool implausible = false;
  std::vector<double> residual_before;  // per view, radians
  std::vector<double> residual_after;
};

// ChooseTargetSymmetries, re-referenced to the majority labelling, with the
// residual test and the one-third guard (TargetLabelDecision).
TargetLabelDecision DecideTargetLabels(
    const std::vector<Rigid3d>& a, const std::vector<Rigid3d>& b,
    const std::vector<TargetSymmetry>& symmetries);

}  // namespace handeye

#endif  // HANDEYE_CORE_TARGET_SYMMETRY_H_
