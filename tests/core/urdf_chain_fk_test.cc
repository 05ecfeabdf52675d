// URDF chains (general joint origin + axis): forward kinematics against the
// same chain as modified DH, the offsets and their analytic Jacobian.
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/kinematics.h"
#include "core/rigid3.h"
#include "tests/core/urdf_test_util.h"

namespace handeye {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The gantry with its wrist turned 10 deg, a tilted base and an offset
// flange.
RobotModel Gantry() {
  RobotModel robot = testing::DhGantry();
  robot.joints[3].theta = 10 * kDeg;
  robot.base_from_link0 = Rigid3d::FromRotationTranslation(
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())
          .toRotationMatrix(),
      Eigen::Vector3d(0.1, -0.2, 0.5));
  robot.last_from_flange =
      Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0.01, 0.1));
  return robot;
}

std::vector<double> RandomJoints(int n, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<double> q(n);
  for (double& v : q) v = u(*rng);
  return q;
}

double MaxAbs(const Eigen::Matrix4d& m) { return m.cwiseAbs().maxCoeff(); }

TEST(UrdfChainFk, MatchesTheSameChainAsDh) {
  std::mt19937_64 rng(7);
  for (const RobotModel& dh :
       {PandaRobot(), PositionerRobot(), PaperRobot(), Gantry()}) {
    const RobotModel urdf = testing::UrdfModelFromDh(dh);
    ASSERT_TRUE(urdf.IsUrdf());
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<double> q = RandomJoints(dh.NumJoints(), &rng);
      const Eigen::Matrix4d a =
          ForwardKinematicsMatrix<double>(dh, q.data());
      const Eigen::Matrix4d b =
          ForwardKinematicsMatrix<double>(urdf, q.data());
      EXPECT_LT(MaxAbs(a - b), 1e-12) << dh.name;
      Eigen::Matrix4d c;
      ForwardKinematicsWithJacobian(urdf, q.data(), nullptr, &c, nullptr,
                                    nullptr);
      EXPECT_LT(MaxAbs(a - c), 1e-12) << dh.name;
    }
  }
}

// An offset of a URDF joint: the zero offset adds to the reading; x, y, z
// move the origin in the parent's frame; rx, ry, rz rotate it about its own
// axes. Checked against the definition composed by hand.
TEST(UrdfChainFk, OffsetsAsDefinedAndAppliedToTheModel) {
  const RobotModel urdf = testing::UrdfModelFromDh(Gantry());
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 0.02);
  std::vector<double> offsets(kUrdfParametersPerJoint * urdf.NumJoints());
  for (double& o : offsets) o = g(rng);
  const std::vector<double> q = RandomJoints(urdf.NumJoints(), &rng);
  Eigen::Matrix4d expected = Eigen::Matrix4d::Identity();
  for (int i = 0; i < urdf.NumJoints(); ++i) {
    const double* o = offsets.data() + kUrdfParametersPerJoint * i;
    const UrdfJoint& j = urdf.urdf[i];
    Eigen::Matrix4d origin = Eigen::Matrix4d::Identity();
    origin.block<3, 3>(0, 0) =
        j.origin.RotationMatrix() *
        Eigen::AngleAxisd(o[4], Eigen::Vector3d::UnitX()).toRotationMatrix() *
        Eigen::AngleAxisd(o[5], Eigen::Vector3d::UnitY()).toRotationMatrix() *
        Eigen::AngleAxisd(o[6], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    origin.block<3, 1>(0, 3) =
        j.origin.translation + Eigen::Vector3d(o[1], o[2], o[3]);
    Eigen::Matrix4d motion = Eigen::Matrix4d::Identity();
    if (urdf.joints[i].type == JointType::kPrismatic) {
      motion.block<3, 1>(0, 3) = j.axis * (q[i] + o[0]);
    } else {
      motion.block<3, 3>(0, 0) =
          Eigen::AngleAxisd(q[i] + o[0], j.axis).toRotationMatrix();
    }
    expected = expected * j.fixed_before.Matrix() * origin * motion;
  }
  expected = expected * urdf.last_from_flange.Matrix();
  const Eigen::Matrix4d fk =
      ForwardKinematicsMatrix<double>(urdf, q.data(), offsets.data());
  EXPECT_LT(MaxAbs(fk - expected), 1e-12);
  const RobotModel applied = ApplyKinematicOffsets(urdf, offsets);
  EXPECT_LT(MaxAbs(ForwardKinematicsMatrix<double>(applied, q.data()) -
                   expected),
            1e-12);
}

TEST(UrdfChainFk, AnalyticJacobianMatchesCentralDifferences) {
  const RobotModel urdf = testing::UrdfModelFromDh(Gantry());
  const int n = urdf.NumJoints();
  const int p = kUrdfParametersPerJoint * n;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 0.05);
  std::vector<double> offsets(p);
  for (double& o : offsets) o = g(rng);
  const std::vector<double> q = RandomJoints(n, &rng);
  Eigen::Matrix4d m;
  std::vector<Eigen::Matrix4d> d_offsets, d_joints;
  ForwardKinematicsWithJacobian(urdf, q.data(), offsets.data(), &m,
                                &d_offsets, &d_joints);
  ASSERT_EQ(static_cast<int>(d_offsets.size()), p);
  ASSERT_EQ(static_cast<int>(d_joints.size()), n);
  constexpr double kStep = 1e-6;
  for (int k = 0; k < p + n; ++k) {
    std::vector<double> op = offsets, om = offsets, qp = q, qm = q;
    if (k < p) {
      op[k] += kStep;
      om[k] -= kStep;
    } else {
      qp[k - p] += kStep;
      qm[k - p] -= kStep;
    }
    const Eigen::Matrix4d numeric =
        (ForwardKinematicsMatrix<double>(urdf, qp.data(), op.data()) -
         ForwardKinematicsMatrix<double>(urdf, qm.data(), om.data())) /
        (2 * kStep);
    const Eigen::Matrix4d& analytic = k < p ? d_offsets[k] : d_joints[k - p];
    EXPECT_LT(MaxAbs(numeric - analytic), 1e-8) << "column " << k;
  }
}

TEST(UrdfChainFk, ParameterNamesAndUnits) {
  const RobotModel urdf = testing::UrdfModelFromDh(Gantry());
  EXPECT_EQ(KinematicParametersPerJoint(urdf), 7);
  EXPECT_EQ(KinematicParametersPerJoint(Gantry()), 4);
  EXPECT_EQ(KinematicParameterName(urdf, 0), "robot.j1.offset");
  EXPECT_EQ(KinematicParameterName(urdf, 7 * 3 + 5), "robot.j4.ry");
  EXPECT_EQ(KinematicParameterName(Gantry(), 5), "robot.joint2.alpha");
  EXPECT_FALSE(KinematicParameterIsAngle(urdf, 0));     // prismatic offset
  EXPECT_TRUE(KinematicParameterIsAngle(urdf, 7 * 3));  // revolute offset
  EXPECT_FALSE(KinematicParameterIsAngle(urdf, 2));     // y
  EXPECT_TRUE(KinematicParameterIsAngle(urdf, 6));      // rz
}

}  // namespace
}  // namespace handeye
