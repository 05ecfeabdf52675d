// Uses the installed package: solves a small noise-free AX = YB problem.
#include <cstdio>
#include <vector>

#include "core/closed_form.h"
#include "core/kinematics.h"

int main() {
  using handeye::Rigid3d;
  const handeye::RobotModel robot = handeye::PaperRobot();
  const Rigid3d flange_from_camera(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(0.05, -0.02, 0.1));
  const Rigid3d base_from_target(
      Eigen::Quaterniond(Eigen::AngleAxisd(2.0, Eigen::Vector3d(0, 1, 1).normalized())),
      Eigen::Vector3d(0.6, 0.1, -0.2));
  std::vector<Rigid3d> a, b;
  for (int i = 0; i < 6; ++i) {
    const std::vector<double> q = {0.1 * i, -0.5 + 0.2 * i, 0.3 - 0.1 * i,
                                   0.2 * i, 0.4 - 0.15 * i, 0.25 * i * i};
    const Rigid3d base_from_flange = handeye::ForwardKinematics(robot, q);
    a.push_back(base_from_flange);
    b.push_back(base_from_target.Inverse() * base_from_flange * flange_from_camera);
  }
  Rigid3d x, y;
  handeye::ClosedFormSummary summary;
  if (!handeye::SolveAxyb(a, b, handeye::ClosedFormOptions(), &x, &y, &summary)) {
    std::fprintf(stderr, "consumer: %s\n", summary.message.c_str());
    return 1;
  }
  const double error = (x.translation - flange_from_camera.translation).norm();
  std::printf("consumer: flange_from_camera error %.3g m\n", error);
  return error < 1e-9 ? 0 : 1;
}
