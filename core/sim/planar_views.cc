#include "core/sim/planar_views.h"

#include <cmath>

#include <Eigen/Geometry>

namespace handeye {

Eigen::Vector3d PlanarChainAxis(const RobotModel& robot) {
  return robot.base_from_link0.RotationMatrix().col(2);
}

Rigid3d SamplePlanarFlangePose(const Rigid3d& home_flange,
                               const Rigid3d& flange_from_moving,
                               const Eigen::Vector3d& axis,
                               const Eigen::Vector3d& pivot,
                               const PlanarViewRange& range,
                               SceneRandom* rng) {
  const double turn = rng->Uniform(-range.max_turn, range.max_turn);
  const double radius = range.max_shift * std::sqrt(rng->Uniform());
  const double azimuth = rng->Uniform(0.0, 2.0 * M_PI);
  const double lift = rng->Uniform(-range.max_lift, range.max_lift);
  // Two directions across the axis.
  const Eigen::Vector3d u = axis.unitOrthogonal();
  const Eigen::Vector3d v = axis.cross(u);
  const Eigen::Vector3d shift =
      radius * (std::cos(azimuth) * u + std::sin(azimuth) * v) + lift * axis;
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(turn, axis.normalized()).toRotationMatrix();
  const Rigid3d moving = home_flange * flange_from_moving;
  const Rigid3d turned = Rigid3d::FromRotationTranslation(
      r * moving.RotationMatrix(),
      pivot + r * (moving.translation - pivot) + shift);
  return turned * flange_from_moving.Inverse();
}

}  // namespace handeye
