// OpenCV's hand-eye solvers as comparators for `handeye bench`, on the same
// A_i X = Y B_i data as core/closed_form.h (io/formats/FORMATS.md's mapping: for
// eye_in_hand A_i = base_from_flange, X = flange_from_camera,
// Y = base_from_target, B_i = target_from_camera; for eye_to_hand
// A_i = flange_from_base, X = base_from_camera, Y = flange_from_target).
//
// OpenCV's conventions, and how the mapping meets them:
//  * cv::calibrateRobotWorldHandEye solves cTw_i * wTb = cTg * gTb_i
//    ("world2cam", "base2world", "gripper2cam", "base2gripper"): the form
//    A_i X = Y B_i itself, so it is given our equation term for term,
//    world2cam_i = A_i and base2gripper_i = B_i, and returns X = base2world
//    and Y = gripper2cam (the names are OpenCV's eye-in-hand reading; the
//    algebra does not care). Li and Shah then solve the same least-squares
//    problem as core/closed_form.h's Li and Shah. (Given the inverted
//    equation B_i^-1 Y^-1 = X^-1 A_i^-1, with the frames' own meaning, they
//    would solve another problem: the same answer on exact data, one that
//    differs at the noise level on real data.)
//  * cv::calibrateHandEye solves the AX = XB form from absolute poses
//    gripper2base_i = A_i and target2cam_i = B_i^-1 and returns
//    cam2gripper = X (flange_from_camera, or base_from_camera when given
//    flange_from_base as "gripper2base" for eye_to_hand). It does not give
//    Y; we take the chordal mean of the per-view Y_i = A_i X B_i^-1.
#ifndef HANDEYE_TOOLS_BENCH_BENCH_OPENCV_H_
#define HANDEYE_TOOLS_BENCH_BENCH_OPENCV_H_

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/rigid3.h"
#include "core/target.h"

namespace handeye {

enum class OpenCvMethod {
  kShah,        // calibrateRobotWorldHandEye, CALIB_ROBOT_WORLD_HAND_EYE_SHAH
  kLi,          // calibrateRobotWorldHandEye, CALIB_ROBOT_WORLD_HAND_EYE_LI
  kPark,        // calibrateHandEye, CALIB_HAND_EYE_PARK (+ mean Y)
  kTsai,        // CALIB_HAND_EYE_TSAI
  kHoraud,      // CALIB_HAND_EYE_HORAUD
  kAndreff,     // CALIB_HAND_EYE_ANDREFF
  kDaniilidis,  // CALIB_HAND_EYE_DANIILIDIS
};

// "shah", "li", "park", "tsai", "horaud", "andreff", "daniilidis".
const char* OpenCvMethodName(OpenCvMethod method);
// All seven, in the order above.
std::vector<OpenCvMethod> AllOpenCvMethods();

// The poses converted once to OpenCV's containers (3x3 and 3x1 CV_64F).
struct OpenCvAxybInput {
  // A_i (gripper2base of calibrateHandEye, world2cam of
  // calibrateRobotWorldHandEye).
  std::vector<cv::Mat> r_a, t_a;
  std::vector<cv::Mat> r_b_inv, t_b_inv;  // B_i^-1 (target2cam)
  std::vector<cv::Mat> r_b, t_b;          // B_i (base2gripper)
  std::vector<Rigid3d> a, b;              // for the mean Y
};

OpenCvAxybInput ToOpenCv(const std::vector<Rigid3d>& a,
                         const std::vector<Rigid3d>& b);

// Solves A_i X = Y B_i with one of OpenCV's methods. Returns false with
// *error when OpenCV throws or returns a non-finite or non-rotation answer.
bool SolveAxybOpenCv(const OpenCvAxybInput& input, OpenCvMethod method,
                     Rigid3d* x, Rigid3d* y, std::string* error);

// camera_from_target of one view by cv::solvePnP (SOLVEPNP_ITERATIVE, the
// default: homography start for a planar target, then Levenberg-Marquardt)
// with the camera's distortion. False when there are fewer than 4 corners or
// OpenCV fails.
bool OpenCvCameraFromTarget(const CameraModel& camera,
                            const TargetSpec& target,
                            const std::vector<CornerObservation>& corners,
                            Rigid3d* camera_from_target);

// The chordal L2 mean of rigid transforms: the rotation nearest (Frobenius)
// to the mean rotation matrix, the mean translation.
Rigid3d MeanRigid(const std::vector<Rigid3d>& poses);

}  // namespace handeye

#endif  // HANDEYE_TOOLS_BENCH_BENCH_OPENCV_H_
