// Validated rotations for the importers: the tolerances of
// io/formats/FORMATS.md, and one note summarising what was adjusted.
// Internal to io/import.
#ifndef HANDEYE_IO_IMPORT_INTERNAL_IMPORT_ROTATION_H_
#define HANDEYE_IO_IMPORT_INTERNAL_IMPORT_ROTATION_H_

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace handeye {
namespace internal {

// Checks and re-orthonormalises a rotation matrix with io/formats/FORMATS.md's
// tolerances: refused past 1e-3 (||R^T R - I||_max) or with det < 0, snapped
// silently below 1e-9 and otherwise with `*deviation` > 1e-9 for the caller
// to report. Returns false with `why` set when refused.
bool CheckedRotation(const Eigen::Matrix3d& m,
                     Eigen::Matrix3d* rotation,
                     double* deviation,
                     std::string* why);
// A unit quaternion from (x, y, z, w) Hamilton coefficients; refuses a zero or
// non-finite quaternion. `norm` receives the input's norm.
bool CheckedQuaternion(double x,
                       double y,
                       double z,
                       double w,
                       Eigen::Quaterniond* q,
                       double* norm,
                       std::string* why);

// Summarises and records the largest deviations seen while importing, for
// one note at the end ("re-orthonormalised 3 rotations, max deviation ...").
struct RotationTolerance {
  int snapped = 0;
  double max_deviation = 0.0;
  int renormalised = 0;
  double max_norm_error = 0.0;
  void AddMatrix(double deviation);
  void AddQuaternion(double norm);
  // Appends the notes, if anything was adjusted, naming `what`.
  void Report(const std::string& what, std::vector<std::string>* notes) const;
};

}  // namespace internal
}  // namespace handeye

#endif  // HANDEYE_IO_IMPORT_INTERNAL_IMPORT_ROTATION_H_
