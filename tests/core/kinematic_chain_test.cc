// Chains of any length: the Franka Panda's table against poses derived by
// hand, prismatic joints, joint ranges and the analytic chain Jacobian.
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/kinematics.h"
#include "core/rigid3.h"
#include "tests/test_util.h"

namespace handeye {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Matrix4d RotX(double angle) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) =
      Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return m;
}
Eigen::Matrix4d RotZ(double angle) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) =
      Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return m;
}
Eigen::Matrix4d Trans(double x, double y, double z) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 3) = Eigen::Vector3d(x, y, z);
  return m;
}

// Craig's modified DH composed from elementary motions (independent of
// DhLink): RotX(alpha) TransX(a) RotZ(theta) TransZ(d) per joint.
Eigen::Matrix4d ElementaryFk(const RobotModel& robot,
                             const std::vector<double>& q) {
  Eigen::Matrix4d m = robot.base_from_link0.Matrix();
  for (int i = 0; i < robot.NumJoints(); ++i) {
    const DhJoint& j = robot.joints[i];
    const bool prismatic = j.type == JointType::kPrismatic;
    const double theta = j.theta + (prismatic ? 0.0 : q[i]);
    const double d = j.d + (prismatic ? q[i] : 0.0);
    if (robot.convention == DhConvention::kModified) {
      m = m * RotX(j.alpha) * Trans(j.a, 0, 0) * RotZ(theta) * Trans(0, 0, d);
    } else {
      m = m * RotZ(theta) * Trans(0, 0, d) * Trans(j.a, 0, 0) * RotX(j.alpha);
    }
  }
  return m * robot.last_from_flange.Matrix();
}

TEST(PandaFk, ZeroPoseFlangeFromTheTableByHand) {
  // At q = 0 every joint turn is zero; the twists alternate so that the
  // offsets add up along base z (0.333 + 0.316 + 0.384, then 0.107 back
  // down by the last two +90 twists) and along base x (0.0825 - 0.0825 +
  // 0.088); the flange z points down, its x along base x.
  const RobotModel panda = PandaRobot();
  ASSERT_EQ(panda.NumJoints(), 7);
  const Rigid3d flange = ForwardKinematics(panda, std::vector<double>(7, 0.0));
  EXPECT_NEAR(flange.translation.x(), 0.088, 1e-12);
  EXPECT_NEAR(flange.translation.y(), 0.0, 1e-12);
  EXPECT_NEAR(flange.translation.z(), 0.333 + 0.316 + 0.384 - 0.107, 1e-12);
  const Eigen::Matrix3d expected =
      Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  EXPECT_LT((flange.RotationMatrix() - expected).norm(), 1e-12);
}

TEST(PandaFk, ReadyPoseAsPublished) {
  // Franka's ready pose (0, -45, 0, -135, 0, 90, 45 deg): the end effector
  // of the Franka hand (0.1034 m beyond the flange) is published at
  // (0.307, 0, 0.487) with z pointing down, so the flange is at z = 0.590.
  const RobotModel panda = PandaRobot();
  const std::vector<double> ready = {0,          -M_PI / 4, 0,
                                     -3 * M_PI / 4, 0,      M_PI / 2,
                                     M_PI / 4};
  const Rigid3d flange = ForwardKinematics(panda, ready);
  EXPECT_NEAR(flange.translation.x(), 0.307, 1e-3);
  EXPECT_NEAR(flange.translation.y(), 0.0, 1e-9);
  EXPECT_NEAR(flange.translation.z(), 0.487 + 0.1034, 1e-3);
  EXPECT_NEAR(flange.RotationMatrix()(2, 2), -1.0, 1e-9);
}

TEST(PandaFk, MatchesElementaryCompositionAndRespectsLimits) {
  const RobotModel panda = PandaRobot();
  for (const DhJoint& j : panda.joints) {
    ASSERT_TRUE(j.has_limits);
    EXPECT_LT(j.lower, j.upper);
  }
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> q(7);
    for (int i = 0; i < 7; ++i) {
      q[i] = testing::Uniform(panda.joints[i].lower, panda.joints[i].upper);
    }
    const Eigen::Matrix4d fk =
        ForwardKinematicsMatrix<double>(panda, q.data());
    EXPECT_LT((fk - ElementaryFk(panda, q)).norm(), 1e-12);
  }
}

RobotModel Gantry(DhConvention convention) {
  // Three prismatic axes (z, then y, then x by the twists) and a revolute
  // wrist.
  RobotModel robot;
  robot.convention = convention;
  DhJoint z;
  z.type = JointType::kPrismatic;
  z.d = 0.2;
  DhJoint y = z;
  y.alpha = -90 * kDeg;
  y.d = 0.1;
  DhJoint x = z;
  x.alpha = 90 * kDeg;
  x.theta = 90 * kDeg;
  x.d = 0.05;
  x.has_limits = true;
  x.lower = -0.5;
  x.upper = 0.5;
  DhJoint wrist;
  wrist.a = 0.03;
  wrist.alpha = 30 * kDeg;
  wrist.d = 0.07;
  robot.joints = {z, y, x, wrist};
  robot.last_from_flange =
      Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0.01));
  return robot;
}

TEST(PrismaticFk, ReadingMovesTheFlangeAlongTheJointAxis) {
  for (DhConvention c : {DhConvention::kModified, DhConvention::kStandard}) {
    const RobotModel robot = Gantry(c);
    const std::vector<double> q0 = {0.1, -0.2, 0.3, 0.4};
    const Eigen::Matrix4d m0 =
        ForwardKinematicsMatrix<double>(robot, q0.data());
    EXPECT_LT((m0 - ElementaryFk(robot, q0)).norm(), 1e-12);
    for (int i = 0; i < 3; ++i) {
      std::vector<double> q = q0;
      q[i] += 0.25;
      const Eigen::Matrix4d m =
          ForwardKinematicsMatrix<double>(robot, q.data());
      // The joint's z axis in the base: of frame i (modified) or i-1
      // (standard), which a prismatic reading does not turn.
      Eigen::Matrix4d frame = robot.base_from_link0.Matrix();
      for (int k = 0; k < (c == DhConvention::kModified ? i + 1 : i); ++k) {
        std::vector<double> partial(q0.begin(), q0.begin() + k + 1);
        RobotModel head = robot;
        head.joints.resize(k + 1);
        head.last_from_flange = Rigid3d();
        frame = ElementaryFk(head, partial);
      }
      const Eigen::Vector3d axis = frame.block<3, 1>(0, 2);
      EXPECT_LT((m.block<3, 1>(0, 3) - m0.block<3, 1>(0, 3) - 0.25 * axis)
                    .norm(),
                1e-12);
      EXPECT_LT((m.block<3, 3>(0, 0) - m0.block<3, 3>(0, 0)).norm(), 1e-12);
    }
  }
}

TEST(ForwardKinematicsJacobian, MatchesCentralDifferences) {
  std::vector<RobotModel> robots = {PandaRobot(), PositionerRobot(),
                                    Gantry(DhConvention::kModified),
                                    Gantry(DhConvention::kStandard)};
  for (const RobotModel& robot : robots) {
    const int n = robot.NumJoints();
    std::vector<double> q(n), dh(kDhParametersPerJoint * n);
    for (double& v : q) v = testing::Uniform(-1.0, 1.0);
    for (double& v : dh) v = testing::Gaussian(1e-2);
    Eigen::Matrix4d m;
    std::vector<Eigen::Matrix4d> d_dh, d_q;
    ForwardKinematicsWithJacobian(robot, q.data(), dh.data(), &m, &d_dh, &d_q);
    EXPECT_LT((m - ForwardKinematicsMatrix<double>(robot, q.data(), dh.data()))
                  .norm(),
              1e-12);
    ASSERT_EQ(static_cast<int>(d_dh.size()), kDhParametersPerJoint * n);
    ASSERT_EQ(static_cast<int>(d_q.size()), n);
    const double h = 1e-6;
    for (int k = 0; k < 5 * n; ++k) {
      std::vector<double> qp = q, qm = q, dp = dh, dm = dh;
      if (k < 4 * n) {
        dp[k] += h;
        dm[k] -= h;
      } else {
        qp[k - 4 * n] += h;
        qm[k - 4 * n] -= h;
      }
      const Eigen::Matrix4d numeric =
          (ForwardKinematicsMatrix<double>(robot, qp.data(), dp.data()) -
           ForwardKinematicsMatrix<double>(robot, qm.data(), dm.data())) /
          (2 * h);
      const Eigen::Matrix4d& analytic = k < 4 * n ? d_dh[k] : d_q[k - 4 * n];
      EXPECT_LT((numeric - analytic).norm(), 1e-8)
          << robot.name << " derivative " << k;
    }
  }
}

TEST(JointRange, LimitsWhenGivenElseFourPiForRevolute) {
  DhJoint revolute;
  EXPECT_TRUE(JointReadingInRange(revolute, 4 * M_PI));
  EXPECT_FALSE(JointReadingInRange(revolute, 4 * M_PI + 1e-9));
  EXPECT_FALSE(JointReadingInRange(revolute, -1e6));
  EXPECT_FALSE(JointReadingInRange(revolute, std::nan("")));
  DhJoint prismatic;
  prismatic.type = JointType::kPrismatic;
  EXPECT_TRUE(JointReadingInRange(prismatic, 100.0));
  EXPECT_FALSE(JointReadingInRange(prismatic, INFINITY));
  DhJoint limited;
  limited.has_limits = true;
  limited.lower = -1.0;
  limited.upper = 0.5;
  EXPECT_TRUE(JointReadingInRange(limited, -1.0));
  EXPECT_FALSE(JointReadingInRange(limited, 0.6));
}

}  // namespace
}  // namespace handeye
