// Rigid transforms named target_from_source.
//
// Conventions, stated once for the whole project:
//  * A transform `b_from_a` maps a point expressed in frame a into frame b:
//    p_in_b = b_from_a * p_in_a. Names cancel across a product:
//    camera_from_target = camera_from_flange * flange_from_base * base_from_target.
//  * Quaternions are Hamilton, active rotations (Eigen's convention). Eigen
//    stores coefficients as [x y z w]; the closed-form solvers work on
//    4-vectors ordered [w x y z]. The only conversions between the two are
//    QuaternionToWxyz / WxyzToQuaternion below.
//  * Units are SI: metres and radians.
#ifndef HANDEYE_CORE_RIGID3_H_
#define HANDEYE_CORE_RIGID3_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace handeye {

template <typename T>
using Vector3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Matrix3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Matrix4 = Eigen::Matrix<T, 4, 4>;

// A rigid transform: rotation (unit quaternion) and translation.
template <typename T>
struct Rigid3 {
  Eigen::Quaternion<T> rotation = Eigen::Quaternion<T>::Identity();
  Vector3<T> translation = Vector3<T>::Zero();

  Rigid3() = default;
  Rigid3(const Eigen::Quaternion<T>& r, const Vector3<T>& t)
      : rotation(r), translation(t) {}

  static Rigid3 Identity() { return Rigid3(); }

  // From a 4x4 homogeneous matrix whose upper-left block is a rotation. The
  // rotation is not checked here; io/ validates and re-orthonormalises input.
  static Rigid3 FromMatrix(const Matrix4<T>& m) {
    Rigid3 out;
    out.rotation = Eigen::Quaternion<T>(Matrix3<T>(m.template block<3, 3>(0, 0)));
    out.rotation.normalize();
    out.translation = m.template block<3, 1>(0, 3);
    return out;
  }

  static Rigid3 FromRotationTranslation(const Matrix3<T>& r,
                                        const Vector3<T>& t) {
    Rigid3 out;
    out.rotation = Eigen::Quaternion<T>(r);
    out.rotation.normalize();
    out.translation = t;
    return out;
  }

  Matrix3<T> RotationMatrix() const { return rotation.toRotationMatrix(); }

  Matrix4<T> Matrix() const {
    Matrix4<T> m = Matrix4<T>::Identity();
    m.template block<3, 3>(0, 0) = RotationMatrix();
    m.template block<3, 1>(0, 3) = translation;
    return m;
  }

  Rigid3 Inverse() const {
    const Eigen::Quaternion<T> inv = rotation.conjugate();
    return Rigid3(inv, -(inv * translation));
  }

  // Composition: (c_from_b * b_from_a) = c_from_a.
  Rigid3 operator*(const Rigid3& other) const {
    return Rigid3(rotation * other.rotation,
                  rotation * other.translation + translation);
  }

  Vector3<T> operator*(const Vector3<T>& point) const {
    return rotation * point + translation;
  }

  template <typename U>
  Rigid3<U> Cast() const {
    return Rigid3<U>(rotation.template cast<U>(),
                     translation.template cast<U>());
  }
};

using Rigid3d = Rigid3<double>;

// [w x y z] <-> Eigen quaternion. The only place the two orders meet.
inline Eigen::Vector4d QuaternionToWxyz(const Eigen::Quaterniond& q) {
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}
inline Eigen::Quaterniond WxyzToQuaternion(const Eigen::Vector4d& wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}

}  // namespace handeye

#endif  // HANDEYE_CORE_RIGID3_H_
