#include "core/axyb_mapping.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace handeye {
namespace {

using testing::RandomRigid;

double PoseDifference(const Rigid3d& a, const Rigid3d& b) {
  return (a.Matrix() - b.Matrix()).cwiseAbs().maxCoeff();
}

// camera_from_target from the chain satisfies A_i X = Y B_i with A, B, X, Y
// as FORMATS.md names them, in both setups.
TEST(SceneCameraFromTarget, SatisfiesAxEqualsYb) {
  for (const handeye::Setup setup :
       {handeye::Setup::kEyeInHand, handeye::Setup::kEyeToHand}) {
    for (int i = 0; i < 50; ++i) {
      const Rigid3d x = RandomRigid(0.3), y = RandomRigid(1.0);
      const Rigid3d base_from_flange = RandomRigid(1.0);
      Rigid3d robot_side, world_side;
      AxybToNamed(setup, x, y, &robot_side, &world_side);
      const Rigid3d camera_from_target = SceneCameraFromTarget(
          setup, robot_side, world_side, base_from_flange);
      EXPECT_LT(PoseDifference(AxybA(setup, base_from_flange) * x,
                               y * AxybB(camera_from_target)),
                1e-12);
    }
  }
}

// The frames by name: eye_in_hand, a target point seen by the camera equals
// the point carried camera <- flange <- base <- target.
TEST(SceneCameraFromTarget, ChainsTheNamedFrames) {
  const Rigid3d flange_from_camera = RandomRigid(0.2);
  const Rigid3d base_from_target = RandomRigid(1.0);
  const Rigid3d base_from_flange = RandomRigid(1.0);
  const Eigen::Vector3d p_target(0.1, -0.2, 0.05);
  const Eigen::Vector3d p_base = base_from_target * p_target;
  const Eigen::Vector3d p_flange = base_from_flange.Inverse() * p_base;
  const Eigen::Vector3d p_camera = flange_from_camera.Inverse() * p_flange;
  EXPECT_LT((SceneCameraFromTarget(Setup::kEyeInHand,
                                   flange_from_camera,
                                   base_from_target,
                                   base_from_flange) *
                 p_target -
             p_camera)
                .norm(),
            1e-12);
  // eye_to_hand: robot side flange_from_target, world side base_from_camera.
  const Rigid3d flange_from_target = RandomRigid(0.2);
  const Rigid3d base_from_camera = RandomRigid(1.0);
  const Eigen::Vector3d q_camera =
      base_from_camera.Inverse() *
      (base_from_flange * (flange_from_target * p_target));
  EXPECT_LT((SceneCameraFromTarget(Setup::kEyeToHand,
                                   flange_from_target,
                                   base_from_camera,
                                   base_from_flange) *
                 p_target -
             q_camera)
                .norm(),
            1e-12);
}

}  // namespace
}  // namespace handeye
