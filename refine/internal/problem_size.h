// The size of a built Ceres problem, shared by the single-camera and the
// rig refinement.
#ifndef HANDEYE_REFINE_INTERNAL_PROBLEM_SIZE_H_
#define HANDEYE_REFINE_INTERNAL_PROBLEM_SIZE_H_

#include <vector>

#include <ceres/problem.h>

namespace handeye {
namespace internal {

// The free coordinates of `problem`: the tangent sizes of its non-constant
// parameter blocks (a subset manifold's held coordinates are not counted).
inline int NumFreeParameters(const ceres::Problem& problem) {
  std::vector<double*> blocks;
  problem.GetParameterBlocks(&blocks);
  int n = 0;
  for (double* b : blocks) {
    if (!problem.IsParameterBlockConstant(b)) {
      n += problem.ParameterBlockTangentSize(b);
    }
  }
  return n;
}

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_PROBLEM_SIZE_H_
