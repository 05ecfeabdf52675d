#include "core/sim/synthetic_axyb.h"

#include <cmath>
#include <random>

#include "core/rotation.h"

namespace handeye {

namespace {

// A deterministic normal deviate (Box-Muller on mt19937_64), identical on
// every standard library, unlike std::normal_distribution.
class Gaussian {
 public:
  explicit Gaussian(uint64_t seed) : rng_(seed) {}
  double Uniform() {
    return (static_cast<double>(rng_() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }
  double Normal() {
    const double u1 = Uniform(), u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  Eigen::Vector3d NormalVector(double sigma) {
    return sigma * Eigen::Vector3d(Normal(), Normal(), Normal());
  }
  Eigen::Matrix3d RandomRotation() {
    Eigen::Quaterniond q(Normal(), Normal(), Normal(), Normal());
    q.normalize();
    return q.toRotationMatrix();
  }
  Eigen::Vector3d InBall(double radius) {
    Eigen::Vector3d w;
    do {
      w = Eigen::Vector3d(2 * Uniform() - 1, 2 * Uniform() - 1, 2 * Uniform() - 1);
    } while (w.squaredNorm() > 1.0);
    return radius * w;
  }

 private:
  std::mt19937_64 rng_;
};

Rigid3d Perturb(const Rigid3d& pose, double rotation_noise,
                double translation_noise, Gaussian* g) {
  if (rotation_noise <= 0.0 && translation_noise <= 0.0) return pose;
  const Eigen::Matrix3d r =
      pose.RotationMatrix() * ExpSO3(g->NormalVector(rotation_noise));
  return Rigid3d::FromRotationTranslation(
      r, pose.translation + g->NormalVector(translation_noise));
}

}  // namespace

AxybProblem MakeAxybProblem(const AxybProblemOptions& options) {
  Gaussian g(options.seed);
  AxybProblem problem;
  problem.x = Rigid3d::FromRotationTranslation(g.RandomRotation(),
                                               g.NormalVector(0.080));
  problem.y = Rigid3d::FromRotationTranslation(
      g.RandomRotation(),
      Eigen::Vector3d(0.700, 0.0, 0.0) + g.NormalVector(0.150));
  const Eigen::Matrix3d r0 = g.RandomRotation();
  for (int i = 0; i < options.poses; ++i) {
    const Eigen::Matrix3d r = options.rotation_spread > 0.0
                                  ? Eigen::Matrix3d(r0 * ExpSO3(g.InBall(
                                                             options.rotation_spread)))
                                  : g.RandomRotation();
    const Eigen::Vector3d t(0.5 + 0.4 * (g.Uniform() - 0.5),
                            0.4 * (g.Uniform() - 0.5),
                            0.4 + 0.4 * (g.Uniform() - 0.5));
    const Rigid3d a = Rigid3d::FromRotationTranslation(r, t);
    const Rigid3d b = problem.y.Inverse() * a * problem.x;
    problem.a.push_back(Perturb(a, options.rotation_noise,
                                options.translation_noise, &g));
    problem.b.push_back(Perturb(b, options.rotation_noise,
                                options.translation_noise, &g));
  }
  return problem;
}

}  // namespace handeye
