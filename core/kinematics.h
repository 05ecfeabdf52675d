// Forward kinematics of serial revolute chains in modified DH (Craig; the
// paper's Table 4) and standard DH, templated on the scalar type so that
// refine/ can differentiate through it with ceres::Jet.
//
// Modified DH (Craig), joint i with row (a_{i-1}, alpha_{i-1}, d_i, theta_i):
//   link_{i-1}_from_link_i = RotX(alpha) TransX(a) RotZ(theta + q_i) TransZ(d)
// Standard DH, row (a_i, alpha_i, d_i, theta_i):
//   link_{i-1}_from_link_i = RotZ(theta + q_i) TransZ(d) TransX(a) RotX(alpha)
// base_from_flange = base_from_link0 * prod_i link_{i-1}_from_link_i
//                    * last_from_flange.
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

// One revolute joint. In modified DH, `a` and `alpha` are a_{i-1} and
// alpha_{i-1} (the row of the joint as in Craig's table); `theta` is the
// joint's zero offset, added to the joint reading.
struct DhJoint {
  double a = 0.0;
  double alpha = 0.0;
  double d = 0.0;
  double theta = 0.0;
};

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

// A robot model by name ("paper"). Returns false for an unknown name.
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
    m = (m * internal::DhLink<T>(model.convention, a, alpha, d,
                                 theta + joints[i]))
            .eval();
  }
  return m * model.last_from_flange.Matrix().template cast<T>();
}

// Convenience: base_from_flange as a Rigid3d. `joints` must have
// model.NumJoints() entries.
Rigid3d ForwardKinematics(const RobotModel& model,
                          const std::vector<double>& joints,
                          const std::vector<double>* dh_offsets = nullptr);

}  // namespace handeye

#endif  // HANDEYE_CORE_KINEMATICS_H_
