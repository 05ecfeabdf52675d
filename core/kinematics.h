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

struct RobotModel {
  std::string name;
  DhConvention convention = DhConvention::kModified;
  std::vector<DhJoint> joints;
  Rigid3d base_from_link0;
  Rigid3d last_from_flange;

  int NumJoints() const { return static_cast<int>(joints.size()); }
};

// Number of DH parameters per joint in an offset vector: (da, dalpha, dd,
// dtheta), in that order.
inline constexpr int kDhParametersPerJoint = 4;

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

// A robot model by name ("paper", "panda", "positioner"). Returns false for
// an unknown name.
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

}  // namespace internal

// base_from_flange for joint readings `joints` (model.NumJoints() values,
// radians). `dh_offsets`, when not null, holds kDhParametersPerJoint values
// per joint (da, dalpha, dd, dtheta) added to the nominal parameters.
template <typename T>
Matrix4<T> ForwardKinematicsMatrix(const RobotModel& model, const T* joints,
                                   const T* dh_offsets = nullptr) {
  Matrix4<T> m = model.base_from_link0.Matrix().template cast<T>();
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
// offsets (da, dalpha, dd, dtheta per joint, as in ForwardKinematicsMatrix)
// and to the joint readings, analytically for any chain length: `d_dh` gets
// 4N matrices, `d_joints` N (either may be null). `dh_offsets` may be null.
void ForwardKinematicsWithJacobian(const RobotModel& model,
                                   const double* joints,
                                   const double* dh_offsets,
                                   Eigen::Matrix4d* base_from_flange,
                                   std::vector<Eigen::Matrix4d>* d_dh,
                                   std::vector<Eigen::Matrix4d>* d_joints);

}  // namespace handeye

#endif  // HANDEYE_CORE_KINEMATICS_H_
