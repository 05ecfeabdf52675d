// Which parameters can the data separate? Evaluated on the Jacobian at the
// starting point, before a solve that frees DH offsets or intrinsics.
//
// The Jacobian over the listed blocks (their free tangent coordinates, in the
// order given, which is the order of preference for keeping a parameter) is
// column-normalised; then a greedy Gram-Schmidt with re-orthogonalisation
// keeps a column when the sine of its angle to the span of the columns kept
// so far exceeds `tolerance`. Columns that fail are the parameters the data
// cannot separate from the earlier ones: each is reported with the kept
// parameters it trades against and the multiple correlation sqrt(1 - sin^2).
// This is a pivoted QR whose pivot order is fixed by preference rather than
// by column norm (all norms are 1 after normalisation), so poses are kept
// before intrinsics and intrinsics before DH offsets.
#ifndef HANDEYE_REFINE_INTERNAL_IDENTIFIABILITY_H_
#define HANDEYE_REFINE_INTERNAL_IDENTIFIABILITY_H_

#include <string>
#include <vector>

#include <ceres/problem.h>

#include "refine/parameter_labels.h"

namespace handeye {

struct IdentifiabilityOptions {
  // Sine of the angle between a normalised column and the span of the kept
  // ones below which the parameter counts as not separable (1e-6 ~ a
  // condition number of 1e6 on the normalised Jacobian).
  double tolerance = 1e-6;
};

struct UnidentifiableParameter {
  int block = 0;       // index into the `blocks` argument
  int coordinate = 0;  // index into that block's names / free mask
  std::string name;    // e.g. "robot.joint1.theta"
  std::string reason;  // e.g. "trades against base_from_target (rz, tx)
                       //  (correlation 1.000)"
  double correlation = 1.0;
};

// Evaluates `problem` (its residuals at the current parameter values,
// without any robust loss it has) with respect to the free coordinates of
// `blocks` only (other blocks count as constant), and lists the coordinates
// that the data cannot separate. Blocks that are constant in the problem
// are skipped. Returns false (with `error`) only when the evaluation fails.
bool FindUnidentifiableParameters(ceres::Problem* problem,
                                  const std::vector<LabeledBlock>& blocks,
                                  const IdentifiabilityOptions& options,
                                  std::vector<UnidentifiableParameter>* out,
                                  std::string* error);

// A direction of the free coordinates of the listed blocks along which the
// residuals do not change (to first order): the right singular vectors of
// the column-normalised Jacobian whose singular value is at most
// `tolerance` (IdentifiabilityOptions). A SCARA's rotations, all about one
// axis, leave X's and Y's translations along it undetermined together; a
// single parameter then trades against the other and the Gram-Schmidt test
// above names one of them, this names the pair.
struct UndeterminedDirection {
  std::vector<int> block;       // index into the `blocks` argument
  std::vector<int> coordinate;  // into that block's names
  std::vector<double> weights;  // SI (unnormalised columns), unit norm
  double singular_value = 0.0;  // of the normalised Jacobian
};

// Evaluates `problem` like FindUnidentifiableParameters and lists the
// undetermined directions (each with the coordinates whose |weight| is at
// least 0.1 of the largest). False (with `error`) only when the evaluation
// fails.
bool FindUndeterminedDirections(ceres::Problem* problem,
                                const std::vector<LabeledBlock>& blocks,
                                const IdentifiabilityOptions& options,
                                std::vector<UndeterminedDirection>* out,
                                std::string* error);

}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_IDENTIFIABILITY_H_
