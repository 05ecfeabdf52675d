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

RobotModel ScaraRobot() {
  RobotModel model;
  model.name = "scara";
  model.convention = DhConvention::kModified;
  // Shoulder and elbow about the vertical, the quill along it (alpha = 180
  // deg turns z down, so a positive reading lowers the flange), the wrist
  // about it again.
  DhJoint quill = Revolute(0.30, 180.0 * kDeg, 0.0, 0.0, 0.30);
  quill.type = JointType::kPrismatic;
  model.joints = {
      Revolute(0.0, 0.0, 0.0, -130.0 * kDeg, 130.0 * kDeg),
      Revolute(0.35, 0.0, 0.0, -145.0 * kDeg, 145.0 * kDeg),
      quill,
      Revolute(0.0, 0.0, 0.0, -360.0 * kDeg, 360.0 * kDeg),
  };
  model.base_from_link0 =
      Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0.45));
  return model;
}

bool IsPlanarChain(const RobotModel& model) {
  if (model.IsUrdf() || model.NumJoints() < 2) return false;
  for (int i = 1; i < model.NumJoints(); ++i) {
    const double s = std::sin(model.joints[i].alpha);
    if (std::abs(s) > 1e-9) return false;
  }
  return true;
}

bool BuiltinRobot(const std::string& name, RobotModel* model) {
  CHECK(model != nullptr);
  if (name == "scara") {
    *model = ScaraRobot();
    return true;
  }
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

int KinematicParametersPerJoint(const RobotModel& model) {
  return model.IsUrdf() ? kUrdfParametersPerJoint : kDhParametersPerJoint;
}

namespace {
const char* const kDhNames[kDhParametersPerJoint] = {"a", "alpha", "d",
                                                     "theta"};
const char* const kUrdfNames[kUrdfParametersPerJoint] = {
    "offset", "x", "y", "z", "rx", "ry", "rz"};
}  // namespace

std::string KinematicParameterName(const RobotModel& model, int index) {
  const int per_joint = KinematicParametersPerJoint(model);
  const int joint = index / per_joint;
  const int kind = index % per_joint;
  CHECK_GE(index, 0);
  CHECK_LT(joint, model.NumJoints());
  if (model.IsUrdf()) {
    return "robot." + model.urdf[joint].name + "." + kUrdfNames[kind];
  }
  return "robot.joint" + std::to_string(joint + 1) + "." + kDhNames[kind];
}

bool KinematicParameterIsAngle(const RobotModel& model, int index) {
  const int per_joint = KinematicParametersPerJoint(model);
  const int joint = index / per_joint;
  const int kind = index % per_joint;
  if (model.IsUrdf()) {
    if (kind == 0) return model.joints[joint].type == JointType::kRevolute;
    return kind >= 4;
  }
  return kind == 1 || kind == 3;
}

RobotModel ApplyKinematicOffsets(const RobotModel& model,
                                 const std::vector<double>& offsets) {
  const int per_joint = KinematicParametersPerJoint(model);
  CHECK_EQ(static_cast<int>(offsets.size()), per_joint * model.NumJoints());
  RobotModel out = model;
  for (int j = 0; j < model.NumJoints(); ++j) {
    const double* o = offsets.data() + per_joint * j;
    if (model.IsUrdf()) {
      out.joints[j].theta += o[0];
      Rigid3d& origin = out.urdf[j].origin;
      origin.translation += Eigen::Vector3d(o[1], o[2], o[3]);
      origin = Rigid3d::FromRotationTranslation(
          origin.RotationMatrix() *
              internal::ElementaryRotation<double>(0, o[4]) *
              internal::ElementaryRotation<double>(1, o[5]) *
              internal::ElementaryRotation<double>(2, o[6]),
          origin.translation);
    } else {
      out.joints[j].a += o[0];
      out.joints[j].alpha += o[1];
      out.joints[j].d += o[2];
      out.joints[j].theta += o[3];
    }
  }
  return out;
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
             KinematicParametersPerJoint(model) * model.NumJoints());
  }
  const Eigen::Matrix4d m = ForwardKinematicsMatrix<double>(
      model, joints.data(),
      dh_offsets != nullptr ? dh_offsets->data() : nullptr);
  return Rigid3d::FromMatrix(m);
}

namespace {

// 4 x 4 generators of the elementary motions: rotation about x / z and
// translation along x / z (and y).
Eigen::Matrix4d Generator(int kind) {
  Eigen::Matrix4d g = Eigen::Matrix4d::Zero();
  switch (kind) {
    case 0: g(0, 3) = 1.0; break;                  // along x
    case 1: g(2, 1) = 1.0; g(1, 2) = -1.0; break;  // about x
    case 2: g(2, 3) = 1.0; break;                  // along z
    case 3: g(1, 0) = 1.0; g(0, 1) = -1.0; break;  // about z
    case 4: g(1, 3) = 1.0; break;                  // along y
  }
  return g;
}

Eigen::Matrix4d Homogeneous(const Eigen::Matrix3d& r,
                            const Eigen::Vector3d& t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = r;
  m.block<3, 1>(0, 3) = t;
  return m;
}

Eigen::Matrix4d RotationGenerator(const Eigen::Vector3d& axis) {
  Eigen::Matrix4d g = Eigen::Matrix4d::Zero();
  g(0, 1) = -axis.z();
  g(0, 2) = axis.y();
  g(1, 0) = axis.z();
  g(1, 2) = -axis.x();
  g(2, 0) = -axis.y();
  g(2, 1) = axis.x();
  return g;
}

// A URDF link factors as
//   F * Trans(t + dt) * R * RotX(rx) RotY(ry) RotZ(rz) * Motion(q + theta)
// and each factor's derivative is the factor times its generator (the
// motion's generator commutes with the motion), so every derivative is a
// product of the factors with one generator inserted.
// The partial products of a chain's links L_0 .. L_{n-1}:
// prefix[i] = base_from_link0 * L_0 ... L_{i-1} (i = 0 .. n) and
// suffix[i] = L_{i+1} ... L_{n-1} * last_from_flange, and their whole.
void ChainProducts(const RobotModel& model,
                   const std::vector<Eigen::Matrix4d>& links,
                   std::vector<Eigen::Matrix4d>* prefix,
                   std::vector<Eigen::Matrix4d>* suffix,
                   Eigen::Matrix4d* base_from_flange) {
  const int n = static_cast<int>(links.size());
  prefix->resize(n + 1);
  suffix->resize(n);
  (*prefix)[0] = model.base_from_link0.Matrix();
  for (int i = 0; i < n; ++i) (*prefix)[i + 1] = (*prefix)[i] * links[i];
  Eigen::Matrix4d tail = model.last_from_flange.Matrix();
  for (int i = n - 1; i >= 0; --i) {
    (*suffix)[i] = tail;
    tail = (links[i] * tail).eval();
  }
  *base_from_flange = (*prefix)[n] * model.last_from_flange.Matrix();
}

void UrdfForwardKinematicsWithJacobian(const RobotModel& model,
                                       const double* joints,
                                       const double* offsets,
                                       Eigen::Matrix4d* base_from_flange,
                                       std::vector<Eigen::Matrix4d>* d_dh,
                                       std::vector<Eigen::Matrix4d>* d_joints) {
  const int n = model.NumJoints();
  constexpr int kP = kUrdfParametersPerJoint;
  // Per joint: head = F * Trans, the three elementary rotations (after R),
  // the motion and its generator.
  struct Factors {
    Eigen::Matrix4d head, rotation, rx, ry, rz, motion, generator;
  };
  std::vector<Factors> factors(n);
  std::vector<Eigen::Matrix4d> links(n);
  for (int i = 0; i < n; ++i) {
    const UrdfJoint& geometry = model.urdf[i];
    const DhJoint& joint = model.joints[i];
    const double* o = offsets != nullptr ? offsets + kP * i : nullptr;
    const double zero[kP] = {0, 0, 0, 0, 0, 0, 0};
    if (o == nullptr) o = zero;
    Factors& f = factors[i];
    const Eigen::Vector3d t =
        geometry.origin.translation + Eigen::Vector3d(o[1], o[2], o[3]);
    f.head = geometry.fixed_before.Matrix() *
             Homogeneous(Eigen::Matrix3d::Identity(), t);
    f.rotation = Homogeneous(geometry.origin.RotationMatrix(),
                             Eigen::Vector3d::Zero());
    f.rx = Homogeneous(internal::ElementaryRotation<double>(0, o[4]),
                       Eigen::Vector3d::Zero());
    f.ry = Homogeneous(internal::ElementaryRotation<double>(1, o[5]),
                       Eigen::Vector3d::Zero());
    f.rz = Homogeneous(internal::ElementaryRotation<double>(2, o[6]),
                       Eigen::Vector3d::Zero());
    const double value = joints[i] + joint.theta + o[0];
    f.generator = Eigen::Matrix4d::Zero();
    if (joint.type == JointType::kPrismatic) {
      f.motion = Homogeneous(Eigen::Matrix3d::Identity(),
                             geometry.axis * value);
      f.generator.block<3, 1>(0, 3) = geometry.axis;
    } else {
      f.motion = Homogeneous(
          internal::AxisAngleRotation<double>(geometry.axis, value),
          Eigen::Vector3d::Zero());
      f.generator = RotationGenerator(geometry.axis);
    }
    links[i] = f.head * f.rotation * f.rx * f.ry * f.rz * f.motion;
  }
  std::vector<Eigen::Matrix4d> prefix, suffix;
  ChainProducts(model, links, &prefix, &suffix, base_from_flange);
  if (d_dh == nullptr && d_joints == nullptr) return;
  if (d_dh != nullptr) d_dh->resize(kP * n);
  if (d_joints != nullptr) d_joints->resize(n);
  for (int i = 0; i < n; ++i) {
    const Factors& f = factors[i];
    const Eigen::Matrix4d before = prefix[i] * f.head;
    const Eigen::Matrix4d after_motion = f.motion * suffix[i];
    const Eigen::Matrix4d d_motion =
        prefix[i + 1] * f.generator * suffix[i];
    if (d_joints != nullptr) (*d_joints)[i] = d_motion;
    if (d_dh == nullptr) continue;
    std::vector<Eigen::Matrix4d>& d = *d_dh;
    d[kP * i] = d_motion;
    const Eigen::Matrix4d rest =
        f.rotation * f.rx * f.ry * f.rz * after_motion;
    for (int k = 0; k < 3; ++k) {
      // d/dt_k Trans(t) = E_k3 (a translation generator).
      d[kP * i + 1 + k] = before * Generator(k == 0 ? 0 : (k == 1 ? 4 : 2)) *
                          rest;
    }
    const Eigen::Matrix4d a = before * f.rotation;
    d[kP * i + 4] = a * f.rx * RotationGenerator(Eigen::Vector3d::UnitX()) *
                    f.ry * f.rz * after_motion;
    d[kP * i + 5] = a * f.rx * f.ry *
                    RotationGenerator(Eigen::Vector3d::UnitY()) * f.rz *
                    after_motion;
    d[kP * i + 6] = a * f.rx * f.ry * f.rz *
                    RotationGenerator(Eigen::Vector3d::UnitZ()) *
                    after_motion;
  }
}

}  // namespace

void ForwardKinematicsWithJacobian(const RobotModel& model,
                                   const double* joints,
                                   const double* dh_offsets,
                                   Eigen::Matrix4d* base_from_flange,
                                   std::vector<Eigen::Matrix4d>* d_dh,
                                   std::vector<Eigen::Matrix4d>* d_joints) {
  CHECK(base_from_flange != nullptr);
  if (model.IsUrdf()) {
    UrdfForwardKinematicsWithJacobian(model, joints, dh_offsets,
                                      base_from_flange, d_dh, d_joints);
    return;
  }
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
  std::vector<Eigen::Matrix4d> prefix, suffix;
  ChainProducts(model, links, &prefix, &suffix, base_from_flange);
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
