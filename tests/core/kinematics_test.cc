#include "core/kinematics.h"

#include <cmath>
#include <vector>

#include <ceres/jet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/rigid3.h"
#include "core/rotation.h"
#include "tests/test_util.h"

namespace handeye {

// The autodiff path of refine/: FK must compile and differentiate on Jets.
using Jet2 = ceres::Jet<double, 2>;
template Matrix4<Jet2> ForwardKinematicsMatrix<Jet2>(const RobotModel& model,
                                                     const Jet2* joints,
                                                     const Jet2* dh_offsets);

namespace {

using testing::Rigid3Near;

constexpr double kDeg = M_PI / 180.0;
constexpr double kTol = 1e-12;

Eigen::Matrix3d RotX(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d RotZ(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Rigid3d Pose(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  return Rigid3d::FromRotationTranslation(r, t);
}

void ExpectPoseNear(const Rigid3d& actual,
                    const Eigen::Matrix3d& r,
                    const Eigen::Vector3d& t,
                    double tol) {
  EXPECT_LT((actual.RotationMatrix() - r).cwiseAbs().maxCoeff(), tol)
      << "rotation\n"
      << actual.RotationMatrix() << "\nexpected\n"
      << r;
  EXPECT_LT((actual.translation - t).cwiseAbs().maxCoeff(), tol)
      << "translation " << actual.translation.transpose() << " expected "
      << t.transpose();
}

std::vector<double> Degrees(std::vector<double> q) {
  for (double& v : q) v *= kDeg;
  return q;
}

// Hand derivation for the paper arm (Table 4, modified DH; every theta
// offset is zero). With c = RotX(-90 deg) = [1 0 0; 0 0 1; 0 -1 0]:
//   link0_from_link1 = RotZ(q1)
//   link1_from_link2 = RotX(-90) TransX(0.155) RotZ(q2)
//   link2_from_link3 = TransX(0.360) RotZ(q3)
//   link3_from_link4 = RotX(-90) TransX(0.100) RotZ(q4) TransZ(0.365)
//   link4_from_link5 = RotX(+90) RotZ(q5)
//   link5_from_link6 = RotX(-90) RotZ(q6) TransZ(0.116)
// At q = 0: origin 2 = (0.155, 0, 0), origin 3 = (0.515, 0, 0), R_03 = c;
// link 4's origin is origin 3 + c (0.100, 0.365, 0) = (0.615, 0, -0.365)
// with R_04 = RotX(-180) = diag(1, -1, -1); R_05 = RotX(-90); the flange is
// R_05 RotX(-90) (0, 0, 0.116) = (0, 0, -0.116) further:
//   base_from_flange(0) = [diag(1, -1, -1), (0.615, 0, -0.481)].
TEST(PaperRobotFk, ZeroConfiguration) {
  const RobotModel robot = PaperRobot();
  ASSERT_EQ(robot.NumJoints(), 6);
  const Rigid3d pose = ForwardKinematics(robot, std::vector<double>(6, 0.0));
  ExpectPoseNear(pose,
                 Eigen::Vector3d(1, -1, -1).asDiagonal(),
                 Eigen::Vector3d(0.615, 0.0, -0.481),
                 kTol);
}

// q1 = 90 deg rotates the whole zero pose about the base z axis:
//   R = RotZ(90) diag(1, -1, -1) = [0 1 0; 1 0 0; 0 0 -1], t = (0, 0.615,
//   -0.481).
TEST(PaperRobotFk, BaseJoint) {
  const Rigid3d pose =
      ForwardKinematics(PaperRobot(), Degrees({90, 0, 0, 0, 0, 0}));
  Eigen::Matrix3d r;
  r << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  ExpectPoseNear(pose, r, Eigen::Vector3d(0.0, 0.615, -0.481), kTol);
}

// Shoulder: in link 2 the rest of the zero chain is [RotX(-90), (0.460,
// 0.481, 0)] (upper arm 0.360 + 0.100 along x2, forearm 0.365 + 0.116 along
// y2). With q2 = -90: RotZ(-90) (0.460, 0.481, 0) = (0.481, -0.460, 0), and c
// maps (x, y, z) to (x, z, -y): the flange is at (0.155 + 0.481, 0, 0.460),
// R = c RotZ(-90) c = [0 0 1; 0 -1 0; 1 0 0] (the arm points up, the tool
// forward).
TEST(PaperRobotFk, ShoulderJoint) {
  const Rigid3d pose =
      ForwardKinematics(PaperRobot(), Degrees({0, -90, 0, 0, 0, 0}));
  Eigen::Matrix3d r;
  r << 0, 0, 1, 0, -1, 0, 1, 0, 0;
  ExpectPoseNear(pose, r, Eigen::Vector3d(0.636, 0.0, 0.460), kTol);
}

// Elbow: in link 3 the rest is [RotX(-90), (0.100, 0.481, 0)]. With q3 = 90:
// RotZ(90) (0.100, 0.481, 0) = (-0.481, 0.100, 0) -> c -> (-0.481, 0, -0.100)
// from origin 3 (0.515, 0, 0): (0.034, 0, -0.100); R = c RotZ(90) c =
// [0 0 -1; 0 -1 0; -1 0 0].
TEST(PaperRobotFk, ElbowJoint) {
  const Rigid3d pose =
      ForwardKinematics(PaperRobot(), Degrees({0, 0, 90, 0, 0, 0}));
  Eigen::Matrix3d r;
  r << 0, 0, -1, 0, -1, 0, -1, 0, 0;
  ExpectPoseNear(pose, r, Eigen::Vector3d(0.034, 0.0, -0.100), kTol);
}

// Wrist: origin 5 = (0.615, 0, -0.365), R_05(0) = RotX(-90); the flange is
// (0, 0.116, 0) in link 5 before RotZ(q5). With q5 = 90: RotZ(90) (0, 0.116,
// 0) = (-0.116, 0, 0), unchanged by RotX(-90): (0.499, 0, -0.365); R =
// c RotZ(90) c = [0 0 -1; 0 -1 0; -1 0 0].
TEST(PaperRobotFk, WristJoint) {
  const Rigid3d pose =
      ForwardKinematics(PaperRobot(), Degrees({0, 0, 0, 0, 90, 0}));
  Eigen::Matrix3d r;
  r << 0, 0, -1, 0, -1, 0, -1, 0, 0;
  ExpectPoseNear(pose, r, Eigen::Vector3d(0.499, 0.0, -0.365), kTol);
}

// Joints 4 and 6 at q5 = 0 are coaxial with the flange z axis (-z of the
// base): q4 + q6 spins the zero pose about it, whatever the split.
TEST(PaperRobotFk, CoaxialWristJointsAddUp) {
  const Rigid3d pose =
      ForwardKinematics(PaperRobot(), Degrees({0, 0, 0, 25, 0, 35}));
  const Eigen::Matrix3d r =
      Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix() * RotZ(60 * kDeg);
  ExpectPoseNear(pose, r, Eigen::Vector3d(0.615, 0.0, -0.481), kTol);
}

// Standard DH, two-link planar arm (a1 = 0.4, a2 = 0.3, alpha = d = 0):
//   t = (a1 c1 + a2 c12, a1 s1 + a2 s12, 0), R = RotZ(q1 + q2).
TEST(StandardDhFk, TwoLinkPlanarArm) {
  RobotModel robot;
  robot.convention = DhConvention::kStandard;
  robot.joints = {{0.4, 0.0, 0.0, 0.0}, {0.3, 0.0, 0.0, 0.0}};
  for (const auto& q : std::vector<std::vector<double>>{
           {0, 0}, {M_PI / 2, 0}, {0.3, -1.1}, {-2.0, 2.5}}) {
    const Rigid3d pose = ForwardKinematics(robot, q);
    const double q12 = q[0] + q[1];
    ExpectPoseNear(pose,
                   RotZ(q12),
                   Eigen::Vector3d(0.4 * std::cos(q[0]) + 0.3 * std::cos(q12),
                                   0.4 * std::sin(q[0]) + 0.3 * std::sin(q12),
                                   0.0),
                   kTol);
  }
}

// Standard DH, one joint (a, alpha = 90 deg, d, theta offset):
//   RotZ(th) TransZ(d) TransX(a) RotX(90) = [c 0 s a c; s 0 -c a s; 0 1 0 d].
TEST(StandardDhFk, OneJointWithTwistAndOffset) {
  RobotModel robot;
  robot.convention = DhConvention::kStandard;
  robot.joints = {{0.2, M_PI / 2, 0.3, 0.25}};
  const double q = 0.5;
  const double c = std::cos(q + 0.25), s = std::sin(q + 0.25);
  Eigen::Matrix3d r;
  r << c, 0, s, s, 0, -c, 0, 1, 0;
  ExpectPoseNear(ForwardKinematics(robot, {q}),
                 r,
                 Eigen::Vector3d(0.2 * c, 0.2 * s, 0.3),
                 kTol);
}

// The same one-joint row in modified DH: RotX(alpha) TransX(a) RotZ(th)
// TransZ(d) puts a and alpha *before* the joint:
//   t = (a, -sin(alpha) d, cos(alpha) d) = (0.2, -0.3, 0).
TEST(ModifiedDhFk, OneJointWithTwistAndOffset) {
  RobotModel robot;
  robot.convention = DhConvention::kModified;
  robot.joints = {{0.2, M_PI / 2, 0.3, 0.25}};
  const double q = 0.5;
  ExpectPoseNear(ForwardKinematics(robot, {q}),
                 RotX(M_PI / 2) * RotZ(q + 0.25),
                 Eigen::Vector3d(0.2, -0.3, 0.0),
                 kTol);
}

std::vector<double> SomeJoints() { return {0.3, -0.7, 0.4, 1.1, -0.6, 2.0}; }

TEST(DhOffsets, ThetaOffsetEqualsAddingToTheJoint) {
  const RobotModel robot = PaperRobot();
  for (int joint = 0; joint < 6; ++joint) {
    std::vector<double> offsets(kDhParametersPerJoint * 6, 0.0);
    offsets[kDhParametersPerJoint * joint + 3] = 0.05;
    std::vector<double> q = SomeJoints();
    const Rigid3d with_offset = ForwardKinematics(robot, q, &offsets);
    q[joint] += 0.05;
    EXPECT_THAT(with_offset,
                Rigid3Near(ForwardKinematics(robot, q), 1e-14, 1e-14))
        << "joint " << joint;
  }
}

TEST(DhOffsets, ZeroOffsetsAreTheNominalModel) {
  const RobotModel robot = PaperRobot();
  const std::vector<double> zeros(kDhParametersPerJoint * 6, 0.0);
  EXPECT_THAT(ForwardKinematics(robot, SomeJoints(), &zeros),
              Rigid3Near(ForwardKinematics(robot, SomeJoints()), 0.0, 0.0));
}

// Joint 1's row (a0, alpha0, d1) sits before/after RotZ(q1) in the base
// frame: da0 is TransX on the left, dalpha0 RotX on the left, dd1 TransZ on
// the left (d1 is along z1 = z0, which RotZ(q1) keeps).
TEST(DhOffsets, FirstJointLengthsAndTwistMoveTheWholeArm) {
  const RobotModel robot = PaperRobot();
  const std::vector<double> q = SomeJoints();
  const Rigid3d nominal = ForwardKinematics(robot, q);
  std::vector<double> offsets(kDhParametersPerJoint * 6, 0.0);

  offsets[0] = 0.01;  // da0
  EXPECT_THAT(ForwardKinematics(robot, q, &offsets),
              Rigid3Near(Pose(Eigen::Matrix3d::Identity(),
                              Eigen::Vector3d(0.01, 0, 0)) *
                             nominal,
                         1e-14,
                         1e-14));
  offsets[0] = 0.0;
  offsets[1] = 0.02;  // dalpha0
  EXPECT_THAT(
      ForwardKinematics(robot, q, &offsets),
      Rigid3Near(
          Pose(RotX(0.02), Eigen::Vector3d::Zero()) * nominal, 1e-14, 1e-14));
  offsets[1] = 0.0;
  offsets[2] = -0.003;  // dd1
  EXPECT_THAT(ForwardKinematics(robot, q, &offsets),
              Rigid3Near(Pose(Eigen::Matrix3d::Identity(),
                              Eigen::Vector3d(0, 0, -0.003)) *
                             nominal,
                         1e-14,
                         1e-14));
}

// The last row's d6 is along the flange z axis: dd6 is TransZ on the right.
TEST(DhOffsets, LastJointLengthMovesAlongTheFlangeAxis) {
  const RobotModel robot = PaperRobot();
  const std::vector<double> q = SomeJoints();
  std::vector<double> offsets(kDhParametersPerJoint * 6, 0.0);
  offsets[kDhParametersPerJoint * 5 + 2] = 0.004;
  EXPECT_THAT(ForwardKinematics(robot, q, &offsets),
              Rigid3Near(ForwardKinematics(robot, q) *
                             Pose(Eigen::Matrix3d::Identity(),
                                  Eigen::Vector3d(0, 0, 0.004)),
                         1e-14,
                         1e-14));
}

TEST(MountingTransforms, BaseOnTheLeftFlangeOnTheRight) {
  RobotModel robot = PaperRobot();
  const std::vector<double> q = SomeJoints();
  const Rigid3d bare = ForwardKinematics(robot, q);
  robot.base_from_link0 = Pose(ExpSO3(Eigen::Vector3d(0.1, -0.4, 0.7)),
                               Eigen::Vector3d(0.5, -0.2, 0.9));
  robot.last_from_flange = Pose(ExpSO3(Eigen::Vector3d(-0.3, 0.2, 0.5)),
                                Eigen::Vector3d(0.0, 0.01, 0.05));
  const Rigid3d expected =
      robot.base_from_link0 * bare * robot.last_from_flange;
  EXPECT_THAT(ForwardKinematics(robot, q), Rigid3Near(expected, 1e-14, 1e-14));
  // The two sides do not commute, so swapping them is visibly wrong.
  const Rigid3d swapped = robot.last_from_flange * bare * robot.base_from_link0;
  EXPECT_THAT(ForwardKinematics(robot, q),
              ::testing::Not(Rigid3Near(swapped, 1e-3, 1e-3)));
}

TEST(ForwardKinematics, MatrixAndRigidAgree) {
  const RobotModel robot = PaperRobot();
  const std::vector<double> q = SomeJoints();
  const Eigen::Matrix4d m = ForwardKinematicsMatrix<double>(robot, q.data());
  EXPECT_LT((ForwardKinematics(robot, q).Matrix() - m).cwiseAbs().maxCoeff(),
            1e-15);
  EXPECT_LT((m.block<3, 3>(0, 0).transpose() * m.block<3, 3>(0, 0) -
             Eigen::Matrix3d::Identity())
                .cwiseAbs()
                .maxCoeff(),
            1e-14);
  EXPECT_EQ(m.row(3), Eigen::RowVector4d(0, 0, 0, 1));
}

// Jet derivatives of FK against central differences: one joint (q3) in the
// first derivative slot and one DH offset (joint 2's dalpha) in the second.
TEST(ForwardKinematicsJet, MatchesCentralDifferences) {
  for (DhConvention convention :
       {DhConvention::kModified, DhConvention::kStandard}) {
    RobotModel robot = PaperRobot();
    robot.convention = convention;
    robot.base_from_link0 = Pose(ExpSO3(Eigen::Vector3d(0.2, 0.1, -0.3)),
                                 Eigen::Vector3d(0.1, 0.2, 0.3));
    robot.last_from_flange = Pose(ExpSO3(Eigen::Vector3d(0.0, 0.4, 0.1)),
                                  Eigen::Vector3d(0.0, 0.0, 0.08));
    const std::vector<double> q = SomeJoints();
    std::vector<double> offsets(kDhParametersPerJoint * 6, 0.0);
    for (size_t i = 0; i < offsets.size(); ++i) offsets[i] = 1e-3 * (i % 5);
    const int kJoint = 2;
    const int kOffset = kDhParametersPerJoint * 1 + 1;

    std::vector<Jet2> q_jet(q.size()), offsets_jet(offsets.size());
    for (size_t i = 0; i < q.size(); ++i) q_jet[i] = Jet2(q[i]);
    for (size_t i = 0; i < offsets.size(); ++i)
      offsets_jet[i] = Jet2(offsets[i]);
    q_jet[kJoint].v[0] = 1.0;
    offsets_jet[kOffset].v[1] = 1.0;
    const Matrix4<Jet2> m =
        ForwardKinematicsMatrix<Jet2>(robot, q_jet.data(), offsets_jet.data());

    const double h = 1e-6;
    auto fk = [&](const std::vector<double>& qq,
                  const std::vector<double>& oo) -> Eigen::Matrix4d {
      return ForwardKinematicsMatrix<double>(robot, qq.data(), oo.data());
    };
    std::vector<double> qp = q, qm = q;
    qp[kJoint] += h;
    qm[kJoint] -= h;
    const Eigen::Matrix4d d_joint =
        (fk(qp, offsets) - fk(qm, offsets)) / (2 * h);
    std::vector<double> op = offsets, om = offsets;
    op[kOffset] += h;
    om[kOffset] -= h;
    const Eigen::Matrix4d d_offset = (fk(q, op) - fk(q, om)) / (2 * h);

    const Eigen::Matrix4d value = fk(q, offsets);
    double max_joint = 0.0, max_offset = 0.0;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        EXPECT_NEAR(m(r, c).a, value(r, c), 1e-15);
        EXPECT_NEAR(m(r, c).v[0], d_joint(r, c), 1e-8) << r << "," << c;
        EXPECT_NEAR(m(r, c).v[1], d_offset(r, c), 1e-8) << r << "," << c;
        max_joint = std::max(max_joint, std::abs(d_joint(r, c)));
        max_offset = std::max(max_offset, std::abs(d_offset(r, c)));
      }
    }
    // The derivatives are not trivially zero.
    EXPECT_GT(max_joint, 0.1);
    EXPECT_GT(max_offset, 0.1);
  }
}

}  // namespace
}  // namespace handeye
