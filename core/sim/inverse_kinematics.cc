#include "core/sim/inverse_kinematics.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/rotation.h"

namespace handeye {

namespace {
double WrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }
}  // namespace

bool SolveInverseKinematics(const RobotModel& robot,
                            const Rigid3d& goal,
                            const std::vector<double>& start,
                            std::vector<double>* joints) {
  constexpr int kMaxIterations = 60;
  constexpr int kMaxStagnation = 6;  // iterations without a 1% improvement
  constexpr double kTolerance = 1e-10;
  constexpr double kDamping = 1e-3;
  constexpr double kMaxStep = 0.3;  // rad, per joint per iteration
  constexpr double kMinSingular = 1e-2;
  const int n = robot.NumJoints();
  std::vector<double> q = start;
  const Eigen::Matrix3d goal_rotation = goal.RotationMatrix();
  const Eigen::Matrix4d last = robot.last_from_flange.Matrix();
  Eigen::MatrixXd jacobian(6, n);
  Eigen::VectorXd dq(n);
  std::vector<Eigen::Vector3d> axes(n), origins(n);
  double best_error = std::numeric_limits<double>::infinity();
  int best_iteration = 0;
  for (int iteration = 0; iteration <= kMaxIterations; ++iteration) {
    // Forward pass recording each joint's axis (z) and a point on it.
    Eigen::Matrix4d t = robot.base_from_link0.Matrix();
    for (int i = 0; i < n; ++i) {
      const DhJoint& j = robot.joints[i];
      if (robot.IsUrdf()) {
        // Joint i moves about / along its axis through its frame's origin.
        const UrdfJoint& g = robot.urdf[i];
        const Eigen::Matrix4d frame =
            t * g.fixed_before.Matrix() * g.origin.Matrix();
        axes[i] = frame.block<3, 3>(0, 0) * g.axis;
        origins[i] = frame.block<3, 1>(0, 3);
        t = (t * internal::UrdfLink<double>(robot, i, q[i], nullptr)).eval();
        continue;
      }
      if (robot.convention == DhConvention::kStandard) {
        // Joint i turns about z of frame i-1.
        axes[i] = t.block<3, 1>(0, 2);
        origins[i] = t.block<3, 1>(0, 3);
      }
      const bool prismatic = j.type == JointType::kPrismatic;
      t = (t * internal::DhLink<double>(robot.convention, j.a, j.alpha,
                                        j.d + (prismatic ? q[i] : 0.0),
                                        j.theta + (prismatic ? 0.0 : q[i])))
              .eval();
      if (robot.convention == DhConvention::kModified) {
        // Joint i turns about z of frame i (RotZ, TransZ keep the axis).
        axes[i] = t.block<3, 1>(0, 2);
        origins[i] = t.block<3, 1>(0, 3);
      }
    }
    t = (t * last).eval();
    const Eigen::Vector3d p = t.block<3, 1>(0, 3);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = goal.translation - p;
    e.tail<3>() = LogSO3(goal_rotation * t.block<3, 3>(0, 0).transpose());
    for (int i = 0; i < n; ++i) {
      if (robot.joints[i].type == JointType::kPrismatic) {
        jacobian.block<3, 1>(0, i) = axes[i];
        jacobian.block<3, 1>(3, i).setZero();
      } else {
        jacobian.block<3, 1>(0, i) = axes[i].cross(p - origins[i]);
        jacobian.block<3, 1>(3, i) = axes[i];
      }
    }
    const Eigen::Matrix<double, 6, 6> jjt = jacobian * jacobian.transpose();
    if (e.head<3>().norm() < kTolerance && e.tail<3>().norm() < kTolerance) {
      // Smallest singular value of J = sqrt of the smallest eigenvalue of
      // J J^T (6 x 6, cheaper than an SVD of J); of J^T J for fewer than six
      // joints (a SCARA), whose J J^T is singular by construction.
      const double smallest =
          n >= 6 ? Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(
                       jjt, Eigen::EigenvaluesOnly)
                       .eigenvalues()[0]
                 : Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(
                       jacobian.transpose() * jacobian, Eigen::EigenvaluesOnly)
                       .eigenvalues()[0];
      if (!(smallest >= kMinSingular * kMinSingular)) return false;
      for (int i = 0; i < n; ++i) {
        if (robot.joints[i].type == JointType::kRevolute) {
          q[i] = WrapAngle(q[i]);
        }
      }
      *joints = q;
      return true;
    }
    // An unreachable goal plateaus: stop early instead of iterating on.
    const double error = e.norm();
    if (error < 0.99 * best_error) {
      best_error = error;
      best_iteration = iteration;
    } else if (iteration - best_iteration > kMaxStagnation) {
      return false;
    }
    if (iteration == kMaxIterations) break;
    dq = jacobian.transpose() *
         (jjt + kDamping * kDamping * Eigen::Matrix<double, 6, 6>::Identity())
             .ldlt()
             .solve(e);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > kMaxStep) dq *= kMaxStep / largest;
    for (int i = 0; i < n; ++i) q[i] += dq[i];
  }
  return false;
}

}  // namespace handeye
