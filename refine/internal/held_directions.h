// The refinement's handling of held parameters: the directions the data do
// not determine (found on the Jacobian, refine/internal/identifiability.h, and held
// at the user's value or the start's), and the check of the user's values
// against the data.
#ifndef HANDEYE_REFINE_INTERNAL_HELD_DIRECTIONS_H_
#define HANDEYE_REFINE_INTERNAL_HELD_DIRECTIONS_H_

#include <ceres/problem.h>

#include "refine/internal/refinement_problem.h"
#include "refine/refinement.h"

namespace handeye {
namespace internal {

// Finds the undetermined directions of the two pose blocks (every
// coordinate free, whatever is held) and holds one translation coordinate
// of each: the one the user held when there is one, else the first whose
// |weight| is at least half the largest (the robot side first), at its
// current value. Fills summary->unobservable. False (summary failed,
// kDegenerate) when a direction has no translation coordinate to hold, or
// when options.hold_undetermined is off and a direction exists.
bool HoldUndetermined(const RefineOptions& options, RefinementProblem* rp,
                      RefineSummary* summary);

// The user's held values that the data determine, checked at the solution:
// the score statistic g^T (J^T J)^+ g / variance_scale of the problem with
// them freed (g = J^T r, whitened), i.e. the rise of chi-square that
// freeing them would undo, against its 99.9 % quantile. Fills
// summary->held_check (absent when there is nothing to check).
void CheckHeldValues(double variance_scale, RefinementProblem* rp,
                     RefineSummary* summary);

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_HELD_DIRECTIONS_H_
