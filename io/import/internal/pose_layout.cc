#include "io/import/internal/pose_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/rotation.h"
#include "io/import/internal/import_rotation.h"
#include "io/import/internal/import_util.h"

namespace handeye {
namespace internal {

namespace {

constexpr char kSeparators[] = " \t,;|[](){}";

bool IsComment(const std::string& trimmed) {
  return trimmed[0] == '#' || trimmed[0] == '%' ||
         trimmed.compare(0, 2, "//") == 0;
}

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

// Largest | |q| - 1 | of the quaternions at `first` in every pose.
double WorstNormError(const std::vector<PoseNumbers>& poses, int first) {
  double worst = 0.0;
  for (const PoseNumbers& p : poses) {
    const double n = Eigen::Vector4d(p.values[first], p.values[first + 1],
                                     p.values[first + 2], p.values[first + 3])
                         .norm();
    worst = std::max(worst, std::abs(n - 1.0));
  }
  return worst;
}

// RMS distance of the translations from their mean.
double Spread(const std::vector<Rigid3d>& poses) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Rigid3d& p : poses) mean += p.translation / poses.size();
  double sum = 0.0;
  for (const Rigid3d& p : poses) sum += (p.translation - mean).squaredNorm();
  return std::sqrt(sum / poses.size());
}

// How well the poses look at one spot: the smallest RMS distance of a
// point from the lines through each pose's origin along one direction fixed
// in the pose's frame, over directions on a Fibonacci sphere (~3 deg
// apart). A calibration's flange carries a camera aimed at the target (or
// a target shown to the camera), so base_from_flange passes this test and
// its inverse does not. Infinity when the lines are all parallel.
double LookAtResidual(const std::vector<Rigid3d>& poses) {
  const int directions = 4000;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < directions; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / directions;
    const double r = std::sqrt(1.0 - z * z);
    const double phi = k * M_PI * (3.0 - std::sqrt(5.0));
    const Eigen::Vector3d d(r * std::cos(phi), r * std::sin(phi), z);
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (const Rigid3d& p : poses) {
      const Eigen::Vector3d u = p.RotationMatrix() * d;
      const Eigen::Matrix3d q = Eigen::Matrix3d::Identity() - u * u.transpose();
      a += q;
      b += q * p.translation;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
    if (eig.eigenvalues()[0] < 1e-3 * poses.size()) continue;
    const Eigen::Vector3d x = a.ldlt().solve(b);
    double sum = 0.0;
    for (const Rigid3d& p : poses) {
      const Eigen::Vector3d u = p.RotationMatrix() * d;
      const Eigen::Vector3d off = x - p.translation;
      sum += (off - u * u.dot(off)).squaredNorm();
    }
    best = std::min(best, std::sqrt(sum / poses.size()));
  }
  return best;
}

// A 4x4 (or 3x4) row-major block, or the transpose of a 4x4 when
// `column_major`, as a checked rigid transform.
bool MatrixPose(const PoseNumbers& p, bool column_major,
                RotationTolerance* tolerance, Rigid3d* pose,
                std::string* error) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  const int rows = p.values.size() == 16 ? 4 : 3;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < 4; ++c) {
      m(r, c) = column_major ? p.values[c * 4 + r] : p.values[r * 4 + c];
    }
  }
  Eigen::Matrix3d rotation;
  double deviation = 0.0;
  std::string why;
  if (!CheckedRotation(m.topLeftCorner<3, 3>(), &rotation, &deviation, &why)) {
    *error = Where(p.file, p.line) + ": the rotation block is not a rotation (" +
             why + ")";
    return false;
  }
  tolerance->AddMatrix(deviation);
  *pose = Rigid3d::FromRotationTranslation(rotation, m.block<3, 1>(0, 3));
  return true;
}

bool BottomRowIsRigid(const std::vector<double>& v, bool column_major) {
  const double tol = 1e-6;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(column_major ? v[k * 4 + 3] : v[12 + k]) > tol) return false;
  }
  return std::abs(v[15] - 1.0) <= tol;
}

bool MatrixPoses(const std::vector<PoseNumbers>& poses,
                 RotationTolerance* tolerance, std::vector<Rigid3d>* out,
                 std::vector<std::string>* notes, std::string* error) {
  const bool is_4x4 = poses.front().values.size() == 16;
  bool column_major = false;
  if (is_4x4) {
    bool all_rows = true, all_columns = true;
    for (const PoseNumbers& p : poses) {
      all_rows &= BottomRowIsRigid(p.values, false);
      all_columns &= BottomRowIsRigid(p.values, true);
    }
    if (!all_rows && !all_columns) {
      for (const PoseNumbers& p : poses) {
        if (!BottomRowIsRigid(p.values, false)) {
          *error = Where(p.file, p.line) +
                   ": 16 numbers but neither the last row nor the last "
                   "column of the 4x4 matrix is 0 0 0 1";
          return false;
        }
      }
    }
    column_major = !all_rows;
  }
  notes->push_back(
      std::string("robot poses: ") + std::to_string(poses.size()) + " " +
      (is_4x4 ? (column_major
                     ? "4x4 matrices, column-major (the 0 0 0 1 is the last "
                       "column, so the numbers run down the columns)"
                     : "4x4 matrices, row-major")
              : "3x4 [R | t] matrices, row-major"));
  for (const PoseNumbers& p : poses) {
    Rigid3d pose;
    if (!MatrixPose(p, column_major, tolerance, &pose, error)) return false;
    out->push_back(pose);
  }
  return true;
}

bool QuaternionPoses(const std::vector<PoseNumbers>& poses,
                     const PoseConventions& given,
                     RotationTolerance* tolerance, std::vector<Rigid3d>* out,
                     std::vector<std::string>* notes, std::string* error) {
  // Which four numbers are the quaternion: the block of unit norm.
  const double tail = WorstNormError(poses, 3);
  const double head = WorstNormError(poses, 0);
  const double unit = 1e-2;
  if (tail > unit && head > unit) {
    for (const PoseNumbers& p : poses) {
      if (WorstNormError({p}, 3) > unit && WorstNormError({p}, 0) > unit) {
        *error = Where(p.file, p.line) +
                 ": 7 numbers (position + quaternion) but neither the last "
                 "four nor the first four have unit norm";
        return false;
      }
    }
  }
  const bool position_first = tail <= unit;
  std::string order = given.quaternion_order;
  const bool order_given = !order.empty();
  if (!order_given) order = position_first ? "xyzw" : "wxyz";
  notes->push_back(
      "robot poses: " + std::to_string(poses.size()) + " of 7 numbers, " +
      (position_first ? "position then quaternion" : "quaternion then position") +
      " (the " + (position_first ? "last" : "first") +
      " four have unit norm" +
      (head <= unit && tail <= unit ? " -- so do the first four: ambiguous, "
                                      "the position-first order assumed"
                                    : "") +
      ")");
  notes->push_back(
      "choice: quaternion order " + order + " (" +
      (order_given ? std::string("given")
                   : std::string(position_first
                                     ? "ROS's x y z w after the position; "
                                     : "w first before the position; ") +
                         "the numbers cannot tell, override with "
                         "--quaternion_order=" +
                         (order == "xyzw" ? "wxyz" : "xyzw")) +
      ")");
  const int q0 = position_first ? 3 : 0, t0 = position_first ? 0 : 4;
  for (const PoseNumbers& p : poses) {
    const double* q = p.values.data() + q0;
    const double x = order == "xyzw" ? q[0] : q[1];
    const double y = order == "xyzw" ? q[1] : q[2];
    const double z = order == "xyzw" ? q[2] : q[3];
    const double w = order == "xyzw" ? q[3] : q[0];
    Eigen::Quaterniond quaternion;
    double norm = 0.0;
    std::string why;
    if (!CheckedQuaternion(x, y, z, w, &quaternion, &norm, &why)) {
      *error = Where(p.file, p.line) + ": " + why;
      return false;
    }
    tolerance->AddQuaternion(norm);
    out->push_back(Rigid3d(quaternion, Eigen::Vector3d(p.values[t0],
                                                       p.values[t0 + 1],
                                                       p.values[t0 + 2])));
  }
  return true;
}

bool AnglePoses(const std::vector<PoseNumbers>& poses,
                const PoseConventions& given, std::vector<Rigid3d>* out,
                std::vector<std::string>* notes) {
  double largest = 0.0, largest_norm = 0.0;
  for (const PoseNumbers& p : poses) {
    const Eigen::Vector3d a(p.values[3], p.values[4], p.values[5]);
    largest = std::max(largest, a.cwiseAbs().maxCoeff());
    largest_norm = std::max(largest_norm, a.norm());
  }
  std::string unit = given.angle_unit;
  std::string unit_why = "given";
  if (unit.empty()) {
    unit = largest > 2.0 * M_PI + 1e-6 ? "deg" : "rad";
    unit_why = "the largest angle is " + Fixed(largest, 3) +
               (unit == "deg" ? ", more than 2 pi" : ", within 2 pi") +
               "; override with --angle_unit=" + (unit == "deg" ? "rad" : "deg");
  }
  const double to_rad = unit == "deg" ? M_PI / 180.0 : 1.0;
  std::string rotation = given.rotation;
  std::string rotation_why = "given";
  if (rotation.empty()) {
    if (unit == "deg") {
      rotation = "euler_xyz";
      rotation_why = "angles in degrees are Euler angles in the controllers "
                     "that write them";
    } else if (largest_norm > M_PI + 1e-6) {
      rotation = "euler_xyz";
      rotation_why = "a rotation vector is at most pi long, the longest "
                     "here is " + Fixed(largest_norm, 3);
    } else {
      rotation = "rotvec";
      rotation_why = "every angle triple is at most pi long, as a rotation "
                     "vector (UR's pose) is";
    }
    rotation_why += "; the order of Euler angles cannot be told from the "
                    "numbers: euler_xyz = roll, pitch, yaw about the fixed "
                    "x, y, z; override with --rotation=rotvec|euler_xyz|"
                    "euler_ZYX|...";
  }
  notes->push_back("robot poses: " + std::to_string(poses.size()) +
                   " of 6 numbers, position then three angles");
  notes->push_back("choice: angle unit " + unit + " (" + unit_why + ")");
  notes->push_back("choice: rotation " + rotation + " (" + rotation_why + ")");
  for (const PoseNumbers& p : poses) {
    const Eigen::Vector3d a =
        Eigen::Vector3d(p.values[3], p.values[4], p.values[5]) * to_rad;
    const Eigen::Matrix3d r = rotation == "rotvec"
                                  ? ExpSO3(a)
                                  : EulerRotation(rotation.substr(6), a);
    out->push_back(Rigid3d::FromRotationTranslation(
        r, Eigen::Vector3d(p.values[0], p.values[1], p.values[2])));
  }
  return true;
}

}  // namespace

bool ReadNumberLines(const std::string& text, const std::string& file,
                     std::vector<PoseNumbers>* lines, std::string* header,
                     std::string* error) {
  const std::vector<std::string> all = SplitLines(text);
  bool first = true;
  for (size_t i = 0; i < all.size(); ++i) {
    std::string content = all[i];
    if (i == 0 && content.compare(0, 3, "\xEF\xBB\xBF") == 0) {
      content.erase(0, 3);  // UTF-8 byte order mark
    }
    const std::string trimmed = Trim(content);
    if (trimmed.empty() || IsComment(trimmed)) continue;
    const std::vector<std::string> fields = Split(trimmed, kSeparators, true);
    if (fields.empty()) continue;
    PoseNumbers row;
    row.file = file;
    row.line = static_cast<int>(i) + 1;
    int words = 0;
    std::string bad;
    for (const std::string& f : fields) {
      double v = 0.0;
      if (ParseDouble(f, &v)) {
        row.values.push_back(v);
      } else {
        ++words;
        if (bad.empty()) bad = f;
      }
    }
    if (first && row.values.empty() && header != nullptr) {
      *header = trimmed;
      first = false;
      continue;
    }
    first = false;
    if (words > 0) {
      *error = Where(file, row.line) + ": '" + bad + "' is not a number";
      return false;
    }
    lines->push_back(row);
  }
  return true;
}

bool IsRotationName(const std::string& name) {
  if (name == "rotvec") return true;
  if (name.size() != 9 || name.compare(0, 6, "euler_") != 0) return false;
  const std::string axes = name.substr(6);
  const bool lower = std::all_of(axes.begin(), axes.end(), [](char c) {
    return c == 'x' || c == 'y' || c == 'z';
  });
  const bool upper = std::all_of(axes.begin(), axes.end(), [](char c) {
    return c == 'X' || c == 'Y' || c == 'Z';
  });
  return (lower || upper) && axes[0] != axes[1] && axes[1] != axes[2];
}

Eigen::Matrix3d EulerRotation(const std::string& axes,
                              const Eigen::Vector3d& angles) {
  const bool intrinsic = std::isupper(static_cast<unsigned char>(axes[0]));
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (int k = 0; k < 3; ++k) {
    const char c = static_cast<char>(std::tolower(axes[k]));
    const Eigen::Vector3d axis = c == 'x'   ? Eigen::Vector3d::UnitX()
                                 : c == 'y' ? Eigen::Vector3d::UnitY()
                                            : Eigen::Vector3d::UnitZ();
    const Eigen::Matrix3d step =
        Eigen::AngleAxisd(angles[k], axis).toRotationMatrix();
    r = intrinsic ? Eigen::Matrix3d(r * step) : Eigen::Matrix3d(step * r);
  }
  return r;
}

bool PosesFromNumbers(const std::vector<PoseNumbers>& poses,
                      const PoseConventions& given,
                      std::vector<Rigid3d>* base_from_flange,
                      std::vector<std::string>* notes, std::string* error) {
  base_from_flange->clear();
  if (poses.empty()) {
    *error = "no poses";
    return false;
  }
  const size_t count = poses.front().values.size();
  if (count != 16 && count != 12 && count != 7 && count != 6) {
    *error = Where(poses.front().file, poses.front().line) + ": " +
             std::to_string(count) +
             " numbers; a pose has 16 or 12 (a row-major 4x4 or 3x4 "
             "matrix), 7 (position + quaternion) or 6 (position + rotation "
             "vector or Euler angles)";
    return false;
  }
  for (const PoseNumbers& p : poses) {
    if (p.values.size() != count) {
      *error = Where(p.file, p.line) + ": " + std::to_string(p.values.size()) +
               " numbers, the poses before have " + std::to_string(count);
      return false;
    }
  }
  RotationTolerance tolerance;
  std::vector<Rigid3d> as_read;
  if (count >= 12) {
    if (!MatrixPoses(poses, &tolerance, &as_read, notes, error)) return false;
  } else if (count == 7) {
    if (!QuaternionPoses(poses, given, &tolerance, &as_read, notes, error)) {
      return false;
    }
  } else {
    AnglePoses(poses, given, &as_read, notes);
  }
  tolerance.Report(poses.front().file, notes);

  // Length unit: a robot's reach is a few metres, so translations above
  // 10 are millimetres.
  double largest = 0.0;
  for (const Rigid3d& p : as_read) {
    largest = std::max(largest, p.translation.cwiseAbs().maxCoeff());
  }
  double scale = 1.0;
  if (given.metres_per_unit.has_value()) {
    scale = *given.metres_per_unit;
    std::ostringstream s;
    s << "choice: lengths scaled by " << scale << " m per unit (given)";
    notes->push_back(s.str());
  } else {
    const bool mm = largest > 10.0;
    scale = mm ? 1e-3 : 1.0;
    notes->push_back(
        std::string("choice: lengths in ") +
        (mm ? "millimetres (the largest translation is " + Fixed(largest, 1) +
                  ", more than a robot's reach in metres; override with "
                  "--metres_per_unit=1)"
            : "metres (the largest translation is " + Fixed(largest, 3) +
                  ", within a robot's reach; override with "
                  "--metres_per_unit=0.001 for millimetres)"));
  }
  for (Rigid3d& p : as_read) p.translation *= scale;

  // Direction: a calibration moves the flange around a small region while
  // turning it, so base_from_flange's translations (the flange positions)
  // spread less than those of its inverse (-R^T p, turned with the flange).
  std::vector<Rigid3d> inverted;
  for (const Rigid3d& p : as_read) inverted.push_back(p.Inverse());
  const double spread_given = Spread(as_read);
  const double spread_inverted = Spread(inverted);
  std::string direction = given.robot_pose;
  std::string why = "given";
  if (direction.empty()) {
    std::ostringstream s;
    s.precision(3);
    // First test: which reading aims one axis of the flange at one spot.
    const double aim_given = poses.size() >= 4 ? LookAtResidual(as_read) : 0.0;
    const double aim_inverted =
        poses.size() >= 4 ? LookAtResidual(inverted) : 0.0;
    const double aim_ratio = 2.0;
    if (std::isfinite(aim_given) && std::isfinite(aim_inverted) &&
        (aim_given * aim_ratio < aim_inverted ||
         aim_inverted * aim_ratio < aim_given)) {
      direction = aim_given < aim_inverted ? "base_from_flange"
                                           : "flange_from_base";
      s << "an axis of the flange points at one spot within "
        << 1e3 * std::min(aim_given, aim_inverted) << " mm RMS read so, "
        << 1e3 * std::max(aim_given, aim_inverted)
        << " mm read the other way: a calibration aims the camera at the "
           "target";
    } else {
      // Second: the flange turns within a small region.
      const double ratio = 1.5;
      direction = spread_given * ratio < spread_inverted ? "base_from_flange"
                  : spread_inverted * ratio < spread_given
                      ? "flange_from_base"
                      : "";
      s << "the translations spread " << 1e3 * spread_given
        << " mm as given, " << 1e3 * spread_inverted << " mm inverted";
      if (direction.empty()) {
        direction = "base_from_flange";
        s << ": too close to tell, taken as given";
      } else {
        s << "; a flange turning in a small region is base_from_flange";
      }
    }
    s << "; override with --robot_pose="
      << (direction == "base_from_flange" ? "flange_from_base"
                                          : "base_from_flange");
    why = s.str();
  }
  notes->push_back("choice: the poses are " + direction +
                   (direction == "flange_from_base" ? ", inverted here ("
                                                    : ", taken as is (") +
                   why + ")");
  *base_from_flange =
      direction == "flange_from_base" ? inverted : as_read;
  return true;
}

}  // namespace internal
}  // namespace handeye
