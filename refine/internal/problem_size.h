// The size of a built Ceres problem and the options of its solve, shared by
// the single-camera and the rig refinement.
#ifndef HANDEYE_REFINE_INTERNAL_PROBLEM_SIZE_H_
#define HANDEYE_REFINE_INTERNAL_PROBLEM_SIZE_H_

#include <memory>
#include <vector>

#include <ceres/problem.h>
#include <ceres/solver.h>

#include "refine/refinement.h"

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

// The options of a refinement solve: the options' iteration limit and
// tolerances, silent, one thread. When a block of `nuisance` (the per-view
// robot corrections) is in `problem` and free, DENSE_SCHUR with them
// eliminated first (every residual touches at most one, so the system left
// is dense in the shared parameters only); else `otherwise`.
inline ceres::Solver::Options SolverOptions(
    const RefineOptions& options, ceres::Problem* problem,
    const std::vector<double*>& nuisance, ceres::LinearSolverType otherwise) {
  ceres::Solver::Options solver;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.parameter_tolerance = options.parameter_tolerance;
  solver.gradient_tolerance = options.gradient_tolerance;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  solver.num_threads = 1;
  solver.linear_solver_type = otherwise;
  bool free_nuisance = false;
  for (double* b : nuisance) {
    free_nuisance |= problem->HasParameterBlock(b) &&
                     !problem->IsParameterBlockConstant(b);
  }
  if (!free_nuisance) return solver;
  solver.linear_solver_type = ceres::DENSE_SCHUR;
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  std::vector<double*> blocks;
  problem->GetParameterBlocks(&blocks);
  for (double* b : blocks) ordering->AddElementToGroup(b, 1);
  for (double* b : nuisance) {
    if (problem->HasParameterBlock(b)) ordering->AddElementToGroup(b, 0);
  }
  solver.linear_solver_ordering = ordering;
  return solver;
}

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_PROBLEM_SIZE_H_
