#include "core/kinematics.h"

#include <cmath>
#include <cstdio>

#include <glog/logging.h>

namespace handeye {

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr double kMm = 1e-3;
}  // namespace

RobotModel PaperRobot() {
  RobotModel model;
  model.name = "paper";
  model.convention = DhConvention::kModified;
  // {a_{i-1}, alpha_{i-1}, d_i, theta_offset}
  model.joints = {
      {0.0 * kMm, 0.0 * kDeg, 0.0 * kMm, 0.0},
      {155.0 * kMm, -90.0 * kDeg, 0.0 * kMm, 0.0},
      {360.0 * kMm, 0.0 * kDeg, 0.0 * kMm, 0.0},
      {100.0 * kMm, -90.0 * kDeg, 365.0 * kMm, 0.0},
      {0.0 * kMm, 90.0 * kDeg, 0.0 * kMm, 0.0},
      {0.0 * kMm, -90.0 * kDeg, 116.0 * kMm, 0.0},
  };
  return model;
}

namespace {

DhJoint Revolute(double a, double alpha, double d, double lower,
                 double upper) {
  DhJoint joint;
  joint.a = a;
  joint.alpha = alpha;
  joint.d = d;
  joint.has_limits = true;
  joint.lower = lower;
  joint.upper = upper;
  return joint;
}

}  // namespace

RobotModel PandaRobot() {
  RobotModel model;
  model.name = "panda";
  model.convention = DhConvention::kModified;
  // {a_{i-1} [m], alpha_{i-1}, d_i [m], limits [rad]}
  model.joints = {
      Revolute(0.0, 0.0, 0.333, -2.8973, 2.8973),
      Revolute(0.0, -90.0 * kDeg, 0.0, -1.7628, 1.7628),
      Revolute(0.0, 90.0 * kDeg, 0.316, -2.8973, 2.8973),
      Revolute(0.0825, 90.0 * kDeg, 0.0, -3.0718, -0.0698),
      Revolute(-0.0825, -90.0 * kDeg, 0.384, -2.8973, 2.8973),
      Revolute(0.0, 90.0 * kDeg, 0.0, -0.0175, 3.7525),
      Revolute(0.088, 90.0 * kDeg, 0.0, -2.8973, 2.8973),
  };
  model.last_from_flange =
      Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0.107));
  return model;
}

RobotModel PositionerRobot() {
  RobotModel model;
  model.name = "positioner";
  model.convention = DhConvention::kModified;
  // Tilt about a horizontal axis (link1 z = -y of the base), then the
  // rotary table whose axis is vertical at zero tilt, 0.25 m above.
  model.joints = {
      Revolute(0.0, 90.0 * kDeg, 0.0, -135.0 * kDeg, 135.0 * kDeg),
      Revolute(0.0, -90.0 * kDeg, 0.25, -360.0 * kDeg, 360.0 * kDeg),
  };
  model.base_from_link0 =
      Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0.6));
  return model;
}

bool BuiltinRobot(const std::string& name, RobotModel* model) {
  CHECK(model != nullptr);
  if (name == "paper") {
    *model = PaperRobot();
    return true;
  }
  if (name == "panda") {
    *model = PandaRobot();
    return true;
  }
  if (name == "positioner") {
    *model = PositionerRobot();
    return true;
  }
  return false;
}

bool JointReadingInRange(const DhJoint& joint, double q) {
  if (!std::isfinite(q)) return false;
  if (joint.has_limits) return q >= joint.lower && q <= joint.upper;
  if (joint.type == JointType::kRevolute) {
    return std::abs(q) <= kMaxRevoluteReading;
  }
  return true;
}

std::string JointRangeText(const DhJoint& joint) {
  const char* unit = joint.type == JointType::kPrismatic ? "m" : "rad";
  char buffer[96];
  if (joint.has_limits) {
    std::snprintf(buffer, sizeof(buffer), "[%g, %g] %s", joint.lower,
                  joint.upper, unit);
  } else if (joint.type == JointType::kRevolute) {
    std::snprintf(buffer, sizeof(buffer), "|q| <= 4 pi rad");
  } else {
    std::snprintf(buffer, sizeof(buffer), "finite");
  }
  return buffer;
}

Rigid3d ForwardKinematics(const RobotModel& model,
                          const std::vector<double>& joints,
                          const std::vector<double>* dh_offsets) {
  CHECK_EQ(static_cast<int>(joints.size()), model.NumJoints());
  if (dh_offsets != nullptr) {
    CHECK_EQ(static_cast<int>(dh_offsets->size()),
             kDhParametersPerJoint * model.NumJoints());
  }
  const Eigen::Matrix4d m = ForwardKinematicsMatrix<double>(
      model, joints.data(),
      dh_offsets != nullptr ? dh_offsets->data() : nullptr);
  return Rigid3d::FromMatrix(m);
}

namespace {

// 4 x 4 generators of the elementary motions: rotation about x / z and
// translation along x / z.
Eigen::Matrix4d Generator(int kind) {
  Eigen::Matrix4d g = Eigen::Matrix4d::Zero();
  switch (kind) {
    case 0: g(0, 3) = 1.0; break;                  // along x
    case 1: g(2, 1) = 1.0; g(1, 2) = -1.0; break;  // about x
    case 2: g(2, 3) = 1.0; break;                  // along z
    case 3: g(1, 0) = 1.0; g(0, 1) = -1.0; break;  // about z
  }
  return g;
}

}  // namespace

void ForwardKinematicsWithJacobian(const RobotModel& model,
                                   const double* joints,
                                   const double* dh_offsets,
                                   Eigen::Matrix4d* base_from_flange,
                                   std::vector<Eigen::Matrix4d>* d_dh,
                                   std::vector<Eigen::Matrix4d>* d_joints) {
  CHECK(base_from_flange != nullptr);
  const int n = model.NumJoints();
  // Each link factors as RotX(alpha) TransX(a) RotZ(theta) TransZ(d)
  // (modified) or RotZ(theta) TransZ(d) TransX(a) RotX(alpha) (standard);
  // every generator commutes with its neighbour of the same axis, so the
  // derivative of a link is G * L (the first pair) or L * G (the second).
  std::vector<Eigen::Matrix4d> links(n);
  for (int i = 0; i < n; ++i) {
    const DhJoint& joint = model.joints[i];
    double a = joint.a, alpha = joint.alpha, d = joint.d, theta = joint.theta;
    if (dh_offsets != nullptr) {
      const double* o = dh_offsets + kDhParametersPerJoint * i;
      a += o[0];
      alpha += o[1];
      d += o[2];
      theta += o[3];
    }
    if (joint.type == JointType::kPrismatic) {
      d += joints[i];
    } else {
      theta += joints[i];
    }
    links[i] = internal::DhLink<double>(model.convention, a, alpha, d, theta);
  }
  // prefix[i] = base_from_link0 * L_0 ... L_{i-1};
  // suffix[i] = L_{i+1} ... L_{n-1} * last_from_flange.
  std::vector<Eigen::Matrix4d> prefix(n + 1), suffix(n);
  prefix[0] = model.base_from_link0.Matrix();
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] * links[i];
  Eigen::Matrix4d tail = model.last_from_flange.Matrix();
  for (int i = n - 1; i >= 0; --i) {
    suffix[i] = tail;
    tail = (links[i] * tail).eval();
  }
  *base_from_flange = prefix[n] * model.last_from_flange.Matrix();
  if (d_dh == nullptr && d_joints == nullptr) return;
  if (d_dh != nullptr) d_dh->resize(kDhParametersPerJoint * n);
  if (d_joints != nullptr) d_joints->resize(n);
  const bool modified = model.convention == DhConvention::kModified;
  // Order of the offsets: a (along x), alpha (about x), d (along z),
  // theta (about z).
  static const Eigen::Matrix4d kGenerators[4] = {Generator(0), Generator(1),
                                                 Generator(2), Generator(3)};
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix4d derivative[4];
    for (int k = 0; k < 4; ++k) {
      const bool left = modified ? k < 2 : k >= 2;
      derivative[k] =
          left ? Eigen::Matrix4d(prefix[i] * kGenerators[k] * links[i] *
                                 suffix[i])
               : Eigen::Matrix4d(prefix[i + 1] * kGenerators[k] * suffix[i]);
    }
    if (d_dh != nullptr) {
      for (int k = 0; k < 4; ++k) {
        (*d_dh)[kDhParametersPerJoint * i + k] = derivative[k];
      }
    }
    if (d_joints != nullptr) {
      (*d_joints)[i] = model.joints[i].type == JointType::kPrismatic
                           ? derivative[2]
                           : derivative[3];
    }
  }
}

}  // namespace handeye
