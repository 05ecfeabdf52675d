#include "io/import/internal/import_rotation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/rotation.h"

namespace handeye {
namespace internal {

bool CheckedRotation(const Eigen::Matrix3d& m,
                     Eigen::Matrix3d* rotation,
                     double* deviation,
                     std::string* why) {
  if (!m.allFinite()) {
    *why = "rotation has a non-finite entry";
    return false;
  }
  bool det_negative = false;
  const Eigen::Matrix3d r = Orthonormalize(m, deviation, &det_negative);
  if (det_negative) {
    *why = "rotation has a negative determinant (a reflection)";
    return false;
  }
  if (*deviation > 1e-3) {
    std::ostringstream s;
    s << "rotation is not orthonormal (|R^T R - I|max = " << *deviation
      << " > 1e-3)";
    *why = s.str();
    return false;
  }
  *rotation = r;
  return true;
}

bool CheckedQuaternion(double x,
                       double y,
                       double z,
                       double w,
                       Eigen::Quaterniond* q,
                       double* norm,
                       std::string* why) {
  const Eigen::Vector4d v(x, y, z, w);
  if (!v.allFinite()) {
    *why = "quaternion has a non-finite entry";
    return false;
  }
  *norm = v.norm();
  if (*norm < 1e-12) {
    *why = "quaternion is zero";
    return false;
  }
  *q = Eigen::Quaterniond(w / *norm, x / *norm, y / *norm, z / *norm);
  return true;
}

void RotationTolerance::AddMatrix(double deviation) {
  if (deviation > 1e-9) ++snapped;
  max_deviation = std::max(max_deviation, deviation);
}

void RotationTolerance::AddQuaternion(double norm) {
  const double e = std::abs(norm - 1.0);
  if (e > 1e-9) ++renormalised;
  max_norm_error = std::max(max_norm_error, e);
}

void RotationTolerance::Report(const std::string& what,
                               std::vector<std::string>* notes) const {
  if (snapped > 0) {
    std::ostringstream s;
    s << "warning: re-orthonormalised " << snapped << " rotation matri"
      << (snapped == 1 ? "x" : "ces") << " of " << what
      << " (largest |R^T R - I|max " << max_deviation << ")";
    notes->push_back(s.str());
  }
  if (renormalised > 0) {
    std::ostringstream s;
    s << "normalised " << renormalised << " quaternion"
      << (renormalised == 1 ? "" : "s") << " of " << what
      << " (largest | |q| - 1 | " << max_norm_error << ")";
    notes->push_back(s.str());
  }
}

}  // namespace internal
}  // namespace handeye
