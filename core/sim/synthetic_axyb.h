// Synthetic A_i X = Y B_i problems at the pose level (core/CLOSED_FORM.md §7):
// X a random rotation with t ~ N(0, 80 mm); Y a random rotation with
// t = (700, 0, 0) mm + N(0, 150 mm); A_i = R0 Exp(w), w uniform in a ball,
// t = (500, 0, 400) mm + U(+-200 mm); B_i = Y^-1 A_i X; then independent
// noise R <- R Exp(d), d ~ N(0, sigma_r^2 I), t <- t + N(0, sigma_t^2 I) on
// every A_i and B_i. Lengths in metres. Used by tests and benchmarks.
#ifndef HANDEYE_CORE_SIM_SYNTHETIC_AXYB_H_
#define HANDEYE_CORE_SIM_SYNTHETIC_AXYB_H_

#include <cstdint>
#include <vector>

#include "core/rigid3.h"

namespace handeye {

struct AxybProblemOptions {
  int poses = 20;
  // Radius of the ball of A_i's rotations around R0 (rad); <= 0 for
  // uniformly random orientations.
  double rotation_spread = 40.0 * M_PI / 180.0;
  double rotation_noise = 0.0;     // rad per axis
  double translation_noise = 0.0;  // m per axis
  uint64_t seed = 1;
};

struct AxybProblem {
  Rigid3d x;  // truth
  Rigid3d y;  // truth
  std::vector<Rigid3d> a;
  std::vector<Rigid3d> b;
};

AxybProblem MakeAxybProblem(const AxybProblemOptions& options);

}  // namespace handeye

#endif  // HANDEYE_CORE_SIM_SYNTHETIC_AXYB_H_
