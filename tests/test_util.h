// Shared test helpers: the seeded PRNG, random rotations and transforms, and
// the Rigid3Near matcher.
#ifndef HANDEYE_TESTS_TEST_UTIL_H_
#define HANDEYE_TESTS_TEST_UTIL_H_

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gmock/gmock.h>

#include "core/rigid3.h"
#include "core/rotation.h"

namespace handeye {
namespace testing {

inline constexpr unsigned kTestSeed = 20261213u;

// Re-seeded with kTestSeed before every test by the test main.
inline std::mt19937_64& Rng() {
  static std::mt19937_64 rng(kTestSeed);
  return rng;
}

inline double Uniform(double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(Rng());
}
inline double Gaussian(double sigma) {
  return std::normal_distribution<double>(0.0, sigma)(Rng());
}
inline Eigen::Vector3d GaussianVector(double sigma) {
  return Eigen::Vector3d(Gaussian(sigma), Gaussian(sigma), Gaussian(sigma));
}

// Uniformly distributed rotation (normalised Gaussian quaternion).
inline Eigen::Matrix3d RandomRotation() {
  Eigen::Quaterniond q(Gaussian(1.0), Gaussian(1.0), Gaussian(1.0),
                       Gaussian(1.0));
  q.normalize();
  return q.toRotationMatrix();
}

// A rotation Exp(w) with w uniform in a ball of radius `max_angle` (rad).
inline Eigen::Matrix3d RandomRotationInBall(double max_angle) {
  Eigen::Vector3d w;
  do {
    w = Eigen::Vector3d(Uniform(-1, 1), Uniform(-1, 1), Uniform(-1, 1));
  } while (w.squaredNorm() > 1.0);
  return ExpSO3(max_angle * w);
}

inline Rigid3d RandomRigid(double translation_sigma) {
  return Rigid3d::FromRotationTranslation(RandomRotation(),
                                          GaussianVector(translation_sigma));
}

// Rigid3Near(expected, rot_tol_rad, trans_tol): rotation angle of
// expected^-1 * actual <= rot_tol and |t - t_expected| <= trans_tol.
MATCHER_P3(Rigid3Near, expected, rot_tol, trans_tol, "") {
  const double rot = RotationDistance(expected.RotationMatrix(),
                                      arg.RotationMatrix());
  const double trans = (arg.translation - expected.translation).norm();
  *result_listener << "rotation error " << rot << " rad, translation error "
                   << trans;
  return rot <= rot_tol && trans <= trans_tol;
}

// Everything written to `file` so far (e.g. a std::tmpfile a progress line
// wrote to).
inline std::string FileContents(std::FILE* file) {
  std::fflush(file);
  std::rewind(file);
  std::string text;
  char buffer[256];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), file)) > 0) {
    text.append(buffer, n);
  }
  return text;
}

}  // namespace testing
}  // namespace handeye

#endif  // HANDEYE_TESTS_TEST_UTIL_H_
