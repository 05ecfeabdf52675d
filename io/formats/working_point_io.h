// Working points (calibrate / verify --point_mm, --points): a point the
// robot works at, given in the camera frame, mapped into the base frame
// with its 3-sigma error ellipsoid split into the calibration's share (the
// answer's covariance) and the robot's share (the noise model's robot
// component). The specs in (flags, a points file), the results out (the
// `points:` key of result.yaml and verify.yaml).
#ifndef HANDEYE_IO_FORMATS_WORKING_POINT_IO_H_
#define HANDEYE_IO_FORMATS_WORKING_POINT_IO_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace handeye {

struct WorkingPointSpec {
  std::string name;                                 // "p1", ... unless named
  Eigen::Vector3d in_camera = Eigen::Vector3d::Zero();  // metres
  // The sample whose robot pose maps the camera frame into the base frame
  // (eye_in_hand) or places the flange (eye_to_hand's robot share); empty:
  // the first sample with a robot pose.
  std::string sample;
};

struct WorkingPoint {
  std::string name;
  Eigen::Vector3d in_camera = Eigen::Vector3d::Zero();  // metres
  std::string sample;                                   // the one used
  Eigen::Vector3d in_base = Eigen::Vector3d::Zero();    // metres
  // 3-sigma semi-axes, mm, descending, and their directions (columns).
  Eigen::Vector3d calibration_semi_axes_mm = Eigen::Vector3d::Zero();
  Eigen::Matrix3d calibration_axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d robot_semi_axes_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d total_semi_axes_mm = Eigen::Vector3d::Zero();
  // The covariances of in_base (m^2): the two shares.
  Eigen::Matrix3d calibration_covariance = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d robot_covariance = Eigen::Matrix3d::Zero();
  // verify only: where the new estimate puts the point minus where the
  // stored one does (mm), and the std of that along its direction.
  std::optional<Eigen::Vector3d> displacement_mm;
  double displacement_std_mm = 0.0;
};

// "x,y,z" in millimetres (the camera frame). False with *error naming the
// text.
bool ParsePointMm(const std::string& text, WorkingPointSpec* spec,
                  std::string* error);

// A points file (YAML or JSON): `points:` (or the document itself) a list
// of [x, y, z] or {name: ..., camera_mm: [x, y, z], sample: "003"}; lengths
// in mm. False with *error naming the file and the entry.
bool ReadPointsFile(const std::string& path,
                    std::vector<WorkingPointSpec>* specs, std::string* error);

// The console lines of the points: base-frame position, the 3-sigma
// semi-axes of both shares and their sum, mm.
std::vector<std::string> WorkingPointLines(
    const std::vector<WorkingPoint>& points);

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_WORKING_POINT_IO_H_
