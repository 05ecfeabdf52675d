// Forward kinematics of serial chains of any length, revolute and prismatic
// joints, in modified DH (Craig; the paper's Table 4) and standard DH,
// templated on the scalar type so that refine/ can differentiate through it
// with ceres::Jet, plus its analytic Jacobian for chains of any length.
//
// Modified DH (Craig), joint i with row (a_{i-1}, alpha_{i-1}, d_i, theta_i):
//   link_{i-1}_from_link_i = RotX(alpha) TransX(a) RotZ(theta + q_i) TransZ(d)
// Standard DH, row (a_i, alpha_i, d_i, theta_i):
//   link_{i-1}_from_link_i = RotZ(theta + q_i) TransZ(d) TransX(a) RotX(alpha)
// base_from_flange = base_from_link0 * prod_i link_{i-1}_from_link_i
//                    * last_from_flange.
// A prismatic joint adds its reading q_i to d instead of theta.
//
// A URDF chain (RobotModel::urdf not empty) has, per movable joint i,
//   link_{i-1}_from_link_i = F_i * O_i * Motion(axis_i, q_i + theta_i)
// with F_i the fixed joints folded between the previous movable joint's
// child link and this joint's parent link, O_i the joint's <origin> and
// Motion a rotation about (revolute, continuous) or a translation along
// (prismatic) the unit axis; theta_i is the joint's zero offset (0 in a URDF
// file, the calibration's in a refined model). Fixed joints after the last
// movable one are folded into last_from_flange.
// Units: metres and radians.
#ifndef HANDEYE_CORE_KINEMATICS_H_
#define HANDEYE_CORE_KINEMATICS_H_

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/rigid3.h"

namespace handeye {

enum class DhConvention { kModified, kStandard };

enum class JointType { kRevolute, kPrismatic };

// One joint. In modified DH, `a` and `alpha` are a_{i-1} and alpha_{i-1}
// (the row of the joint as in Craig's table); `theta` is the joint's zero
// offset, added to a revolute joint's reading; a prismatic joint's reading
// (metres) is added to `d`. `lower`/`upper` are the joint limits (radians or
// metres) when `has_limits`.
struct DhJoint {
  double a = 0.0;
  double alpha = 0.0;
  double d = 0.0;
  double theta = 0.0;
  JointType type = JointType::kRevolute;
  bool has_limits = false;
  double lower = 0.0;
  double upper = 0.0;
};

// The range a joint reading must lie in: the joint limits when the model
// has them, else |q| <= kMaxRevoluteReading for a revolute joint (any finite
// value for a prismatic one). Readings outside are refused on reading.
inline constexpr double kMaxRevoluteReading = 4.0 * M_PI;
bool JointReadingInRange(const DhJoint& joint, double q);
// "[-2.8973, 2.8973] rad" / "|q| <= 12.566 rad" / "finite", for messages
// (SI units).
std::string JointRangeText(const DhJoint& joint);

// The geometry of one movable joint of a URDF chain (see the top).
struct UrdfJoint {
  std::string name;
  Rigid3d fixed_before;  // F_i
  Rigid3d origin;        // O_i: parent_link_from_joint at zero reading
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, joint frame
};

// Where a URDF chain came from: the file (as resolved when read) and the
// chain's two links.
struct UrdfSource {
  std::string file;
  std::string base_link;
  std::string tip_link;
};

// A serial chain. A DH chain has `joints` only; a URDF chain also has
// `urdf` (one entry per joint): its `joints[i]` then carry the type, the
// limits and the zero offset (`theta`) only, a, alpha and d being unused.
struct RobotModel {
  std::string name;
  DhConvention convention = DhConvention::kModified;
  std::vector<DhJoint> joints;
  Rigid3d base_from_link0;
  Rigid3d last_from_flange;
  std::vector<UrdfJoint> urdf;
  UrdfSource urdf_source;

  int NumJoints() const { return static_cast<int>(joints.size()); }
  bool IsUrdf() const { return !urdf.empty(); }
};

// Number of DH parameters per joint in an offset vector: (da, dalpha, dd,
// dtheta), in that order.
inline constexpr int kDhParametersPerJoint = 4;
// Number of parameters per joint of a URDF chain in an offset vector: the
// zero offset, then the joint origin's translation (x, y, z, in the parent
// link's frame) and rotation (rx, ry, rz: O_i becomes
// Trans(t + (x, y, z)) * R * RotX(rx) RotY(ry) RotZ(rz)).
inline constexpr int kUrdfParametersPerJoint = 7;

// kDhParametersPerJoint or kUrdfParametersPerJoint for `model`.
int KinematicParametersPerJoint(const RobotModel& model);
// The label of offset `index` ("robot.joint2.alpha"; for a URDF chain
// "robot.<joint name>.offset|x|y|z|rx|ry|rz") and whether it is an angle
// (else a length).
std::string KinematicParameterName(const RobotModel& model, int index);
bool KinematicParameterIsAngle(const RobotModel& model, int index);
// `model` with the offsets applied (the refined model): DH parameters
// added; for a URDF chain the zero offset added to theta and the origin
// moved as described above.
RobotModel ApplyKinematicOffsets(const RobotModel& model,
                                 const std::vector<double>& offsets);

// The six-joint arm of the paper's Table 4 (modified DH):
//   alpha_{i-1} [deg], a_{i-1} [mm], d_i [mm]:
//   0,0,0 / -90,155,0 / 0,360,0 / -90,100,365 / 90,0,0 / -90,0,116.
RobotModel PaperRobot();

// The Franka Emika Panda as published by Franka (modified DH, metres):
//   a_{i-1}: 0, 0, 0, 0.0825, -0.0825, 0, 0.088; d_i: 0.333, 0, 0.316, 0,
//   0.384, 0, 0; alpha_{i-1}: 0, -90, 90, 90, -90, 90, 90 deg; the flange
//   0.107 m along z of the last link; with the published joint limits.
RobotModel PandaRobot();

// A two-axis part positioner (tilt, then rotate; modified DH): the tilt
// axis horizontal at 0.6 m height, the rotary table 0.25 m above it; both
// revolute with limits [-135, 135] and [-360, 360] deg.
RobotModel PositionerRobot();

// A SCARA arm, R R P R with every axis vertical (modified DH): the shoulder
// 0.45 m above the base origin, links of 0.35 m and 0.30 m, the quill
// (prismatic, 0-0.30 m, positive down: alpha = 180 deg, so the flange's z
// points down) and the wrist; limits +-130, +-145 deg, 0-0.30 m, +-360 deg.
// Every flange rotation is about the vertical.
RobotModel ScaraRobot();

// True for a DH chain whose joint axes are all parallel (every alpha_i,
// i >= 1, 0 or 180 deg): a SCARA or a palletiser, whose flange turns about
// one axis only. Its views are realised by inverse kinematics on poses that
// turn about that axis.
bool IsPlanarChain(const RobotModel& model);

// A robot model by name ("paper", "panda", "positioner", "scara"). Returns
// false for an unknown name.
bool BuiltinRobot(const std::string& name, RobotModel* model);

namespace internal {

template <typename T>
Matrix4<T> DhLink(DhConvention convention, const T& a, const T& alpha,
                  const T& d, const T& theta) {
  using std::cos;
  using std::sin;
  const T ca = cos(alpha), sa = sin(alpha);
  const T ct = cos(theta), st = sin(theta);
  const T zero(0.0), one(1.0);
  Matrix4<T> m;
  if (convention == DhConvention::kModified) {
    // RotX(alpha) TransX(a) RotZ(theta) TransZ(d).
    m << ct, -st, zero, a,                 //
        st * ca, ct * ca, -sa, -sa * d,    //
        st * sa, ct * sa, ca, ca * d,      //
        zero, zero, zero, one;
  } else {
    // RotZ(theta) TransZ(d) TransX(a) RotX(alpha).
    m << ct, -st * ca, st * sa, a * ct,  //
        st, ct * ca, -ct * sa, a * st,   //
        zero, sa, ca, d,                 //
        zero, zero, zero, one;
  }
  return m;
}

// R(axis, angle) by Rodrigues' formula (axis a unit vector).
template <typename T>
Matrix3<T> AxisAngleRotation(const Eigen::Vector3d& axis, const T& angle) {
  using std::cos;
  using std::sin;
  Matrix3<T> k;
  k << T(0.0), T(-axis.z()), T(axis.y()),  //
      T(axis.z()), T(0.0), T(-axis.x()),   //
      T(-axis.y()), T(axis.x()), T(0.0);
  return Matrix3<T>::Identity() + sin(angle) * k +
         (T(1.0) - cos(angle)) * (k * k);
}

template <typename T>
Matrix3<T> ElementaryRotation(int axis, const T& angle) {
  return AxisAngleRotation<T>(Eigen::Vector3d::Unit(axis), angle);
}

// link_{i-1}_from_link_i of URDF joint i for the reading q (q + theta for
// the motion); `offset`, when not null, holds the joint's
// kUrdfParametersPerJoint offsets.
template <typename T>
Matrix4<T> UrdfLink(const RobotModel& model, int i, const T& q,
                    const T* offset) {
  const UrdfJoint& geometry = model.urdf[i];
  const DhJoint& joint = model.joints[i];
  T value = q + T(joint.theta);
  Vector3<T> t = geometry.origin.translation.template cast<T>();
  Matrix3<T> r = geometry.origin.RotationMatrix().template cast<T>();
  if (offset != nullptr) {
    value += offset[0];
    for (int k = 0; k < 3; ++k) t[k] += offset[1 + k];
    r = (r * ElementaryRotation<T>(0, offset[4]) *
         ElementaryRotation<T>(1, offset[5]) *
         ElementaryRotation<T>(2, offset[6]))
            .eval();
  }
  Matrix4<T> o = Matrix4<T>::Identity();
  o.template block<3, 3>(0, 0) = r;
  o.template block<3, 1>(0, 3) = t;
  Matrix4<T> motion = Matrix4<T>::Identity();
  if (joint.type == JointType::kPrismatic) {
    motion.template block<3, 1>(0, 3) =
        geometry.axis.template cast<T>() * value;
  } else {
    motion.template block<3, 3>(0, 0) =
        AxisAngleRotation<T>(geometry.axis, value);
  }
  return geometry.fixed_before.Matrix().template cast<T>() * o * motion;
}

}  // namespace internal

// base_from_flange for joint readings `joints` (model.NumJoints() values,
// radians). `dh_offsets`, when not null, holds kDhParametersPerJoint values
// per joint (da, dalpha, dd, dtheta) added to the nominal parameters (for a
// URDF chain kUrdfParametersPerJoint values, see above).
template <typename T>
Matrix4<T> ForwardKinematicsMatrix(const RobotModel& model, const T* joints,
                                   const T* dh_offsets = nullptr) {
  Matrix4<T> m = model.base_from_link0.Matrix().template cast<T>();
  if (model.IsUrdf()) {
    for (int i = 0; i < model.NumJoints(); ++i) {
      const T* offset = dh_offsets != nullptr
                            ? dh_offsets + kUrdfParametersPerJoint * i
                            : nullptr;
      m = (m * internal::UrdfLink<T>(model, i, joints[i], offset)).eval();
    }
    return m * model.last_from_flange.Matrix().template cast<T>();
  }
  for (int i = 0; i < model.NumJoints(); ++i) {
    const DhJoint& joint = model.joints[i];
    T a(joint.a), alpha(joint.alpha), d(joint.d), theta(joint.theta);
    if (dh_offsets != nullptr) {
      const T* offset = dh_offsets + kDhParametersPerJoint * i;
      a += offset[0];
      alpha += offset[1];
      d += offset[2];
      theta += offset[3];
    }
    if (joint.type == JointType::kPrismatic) {
      d += joints[i];
    } else {
      theta += joints[i];
    }
    m = (m * internal::DhLink<T>(model.convention, a, alpha, d, theta))
            .eval();
  }
  return m * model.last_from_flange.Matrix().template cast<T>();
}

// Convenience: base_from_flange as a Rigid3d. `joints` must have
// model.NumJoints() entries.
Rigid3d ForwardKinematics(const RobotModel& model,
                          const std::vector<double>& joints,
                          const std::vector<double>* dh_offsets = nullptr);

// base_from_flange (4 x 4) and its derivatives with respect to the DH
// offsets (da, dalpha, dd, dtheta per joint, as in ForwardKinematicsMatrix;
// the 7 offsets per joint of a URDF chain) and to the joint readings,
// analytically for any chain length: `d_dh` gets 4N (7N) matrices,
// `d_joints` N (either may be null). `dh_offsets` may be null.
void ForwardKinematicsWithJacobian(const RobotModel& model,
                                   const double* joints,
                                   const double* dh_offsets,
                                   Eigen::Matrix4d* base_from_flange,
                                   std::vector<Eigen::Matrix4d>* d_dh,
                                   std::vector<Eigen::Matrix4d>* d_joints);

}  // namespace handeye

#endif  // HANDEYE_CORE_KINEMATICS_H_
