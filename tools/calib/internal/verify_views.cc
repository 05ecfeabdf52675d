#include "tools/calib/internal/verify_views.h"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "core/camera.h"
#include "core/kinematics.h"
#include "core/rotation.h"
#include "core/target.h"

namespace handeye {
namespace internal {
namespace {

// R <- R Exp(w), t <- t + dt (the covariance tangent).
Rigid3d Plus(const Rigid3d& pose, const double* d) {
  Rigid3d out = pose;
  out.rotation =
      pose.rotation * QuaternionExp(Eigen::Vector3d(d[0], d[1], d[2]));
  out.translation += Eigen::Vector3d(d[3], d[4], d[5]);
  return out;
}

struct ViewModel {
  const StoredCalibration* stored;
  const Dataset* dataset;
  const Sample* sample;
  std::vector<Eigen::Vector3d> points;  // the target's corners
  bool joints = false;                  // the robot component on the joints
  int robot_size = 0;                   // 0 | 6 | joints

  // The whitened residuals at the stored answer moved by `delta` and the
  // robot moved by `robot` (robot_size entries).
  bool Residuals(const Vector12d& delta, const Eigen::VectorXd& robot,
                 Eigen::VectorXd* r) const {
    const StoredCalibration& c = *stored;
    Rigid3d b;
    if (joints) {
      std::vector<double> q = *sample->joints;
      for (size_t j = 0; j < q.size(); ++j) q[j] += robot[j];
      b = ForwardKinematics(*dataset->robot, q);
    } else {
      if (!SampleBaseFromFlange(*dataset, *sample, &b)) return false;
      if (robot_size == 6) b = Plus(b, robot.data());
    }
    const Rigid3d x = Plus(c.robot_side, delta.data());
    const Rigid3d y = Plus(c.world_side, delta.data() + 6);
    const Rigid3d camera_from_target = c.setup == Setup::kEyeInHand
                                           ? (b * x).Inverse() * y
                                           : y.Inverse() * b * x;
    if (sample->corners.empty()) {
      const Rigid3d& m = *sample->camera_from_target;
      const Eigen::Vector3d w = QuaternionLog<double>(
          m.rotation.conjugate() * camera_from_target.rotation);
      r->resize(6);
      r->head<3>() = w / c.pose_rotation_rad;
      r->tail<3>() = (camera_from_target.translation - m.translation) /
                     c.pose_translation_m;
      return true;
    }
    r->resize(2 * sample->corners.size());
    for (size_t i = 0; i < sample->corners.size(); ++i) {
      const CornerObservation& o = sample->corners[i];
      if (o.id < 0 || o.id >= static_cast<int>(points.size())) return false;
      Eigen::Vector2d uv;
      if (!Project(*dataset->camera, camera_from_target * points[o.id], &uv)) {
        return false;
      }
      r->segment<2>(2 * i) = (uv - o.uv) / c.sigma_px;
    }
    return true;
  }
};

}  // namespace

bool TestView(const StoredCalibration& stored, const Dataset& dataset,
              const Sample& sample, ViewTest* test, std::string* reason) {
  *test = ViewTest();
  ViewModel model{&stored, &dataset, &sample, {}, false, 0};
  test->pose = sample.corners.empty();
  if (test->pose) {
    if (!sample.camera_from_target.has_value() ||
        !(stored.pose_rotation_rad > 0.0) ||
        !(stored.pose_translation_m > 0.0)) {
      *reason = "a pose-only view needs the stored target_pose components";
      return false;
    }
  } else {
    if (!dataset.camera.has_value() || !dataset.target.has_value() ||
        !(stored.sigma_px > 0.0)) {
      *reason = "corners without a camera, a target or a stored pixel sigma";
      return false;
    }
    model.points = CornersInTarget(*dataset.target);
  }
  if (stored.robot_noise == RobotNoise::kJoints && sample.joints.has_value() &&
      dataset.robot.has_value() && stored.robot_joint_rad > 0.0) {
    model.joints = true;
    model.robot_size = static_cast<int>(sample.joints->size());
  } else if (stored.robot_noise == RobotNoise::kPose &&
             stored.robot_rotation_rad > 0.0) {
    model.robot_size = 6;
  }
  Eigen::VectorXd r, plus, minus;
  const Vector12d zero = Vector12d::Zero();
  Eigen::VectorXd robot = Eigen::VectorXd::Zero(model.robot_size);
  if (!model.Residuals(zero, robot, &r)) {
    *reason = "its corners do not project through the stored answer "
              "(behind the camera, or ids outside the target)";
    return false;
  }
  // Central differences (1e-6 rad or m: the truncation error is ~1e-12 of
  // a residual, far below its noise).
  const double h = 1e-6;
  const int rows = static_cast<int>(r.size());
  Eigen::MatrixXd j(rows, 12), jr(rows, model.robot_size);
  for (int k = 0; k < 12 + model.robot_size; ++k) {
    Vector12d dp = zero, dm = zero;
    Eigen::VectorXd rp = robot, rm = robot;
    if (k < 12) {
      dp[k] = h;
      dm[k] = -h;
    } else {
      rp[k - 12] = h;
      rm[k - 12] = -h;
    }
    if (!model.Residuals(dp, rp, &plus) || !model.Residuals(dm, rm, &minus)) {
      *reason = "its residuals cannot be differentiated at the stored answer";
      return false;
    }
    (k < 12 ? j.col(k) : jr.col(k - 12)) = (plus - minus) / (2.0 * h);
  }
  Eigen::MatrixXd d = Eigen::MatrixXd::Identity(rows, rows);
  if (model.robot_size > 0) {
    Eigen::VectorXd s(model.robot_size);
    if (model.joints) {
      s.setConstant(stored.robot_joint_rad);
    } else {
      s << Eigen::Vector3d::Constant(stored.robot_rotation_rad),
          Eigen::Vector3d::Constant(stored.robot_translation_m);
    }
    d += jr * s.cwiseAbs2().asDiagonal() * jr.transpose();
  }
  const Eigen::LDLT<Eigen::MatrixXd> d_ldlt(d);
  const Eigen::VectorXd d_r = d_ldlt.solve(r);
  const Eigen::MatrixXd d_j = d_ldlt.solve(j);
  test->s = r.dot(d_r);
  test->a = j.transpose() * d_r;
  test->m = j.transpose() * d_j;
  const Eigen::MatrixXd c = d + j * stored.covariance * j.transpose();
  test->chi2 = r.dot(Eigen::LDLT<Eigen::MatrixXd>(c).solve(r));
  test->dof = rows;
  if (test->pose) {
    test->rot_deg = r.head<3>().norm() * stored.pose_rotation_rad * kRadToDeg;
    test->trans_mm = r.tail<3>().norm() * stored.pose_translation_m * 1e3;
  } else {
    test->corners = rows / 2;
    test->rms_px = std::sqrt(r.squaredNorm() / test->corners) *
                   stored.sigma_px;
  }
  return true;
}

double ResidualChi2(const Matrix12d& covariance, double s, const Vector12d& a,
                    const Matrix12d& m) {
  // (P^-1 + M)^-1 = P (I + M P)^-1, without inverting P.
  const Matrix12d inner = Matrix12d::Identity() + m * covariance;
  const Vector12d x = inner.fullPivLu().solve(a);
  return s - a.dot(covariance * x);
}

}  // namespace internal
}  // namespace handeye
