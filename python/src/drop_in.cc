#include "python/src/drop_in.h"

#include <string>
#include <vector>

#include "core/closed_form.h"
#include "core/dataset.h"
#include "core/rotation.h"
#include "python/src/convert.h"
#include "refine/refinement.h"

namespace handeye {
namespace python {

namespace {

// The measured pairs of A_i X = Y B_i (eye in hand).
struct Pairs {
  std::vector<Rigid3d> base_from_flange;
  std::vector<Rigid3d> camera_from_target;
};

std::vector<Rigid3d> Poses(const py::handle& r, const py::handle& t,
                           const char* r_name, const char* t_name,
                           bool invert) {
  const std::vector<Eigen::Matrix3d> rotations = ToRotations(r, r_name);
  const std::vector<Eigen::Vector3d> translations = ToTranslations(t, t_name);
  if (rotations.size() != translations.size()) {
    throw Error(std::string(r_name) + " has " +
                std::to_string(rotations.size()) + " entries and " + t_name +
                " " + std::to_string(translations.size()) +
                ": one translation per rotation");
  }
  std::vector<Rigid3d> poses;
  poses.reserve(rotations.size());
  for (size_t i = 0; i < rotations.size(); ++i) {
    const Rigid3d pose(QuaternionFromMatrix(rotations[i]), translations[i]);
    poses.push_back(invert ? pose.Inverse() : pose);
  }
  return poses;
}

void CheckSameCount(const Pairs& pairs, const char* robot, const char* camera) {
  if (pairs.base_from_flange.size() != pairs.camera_from_target.size()) {
    throw Error(std::string(robot) + " has " +
                std::to_string(pairs.base_from_flange.size()) +
                " poses and " + camera + " " +
                std::to_string(pairs.camera_from_target.size()) +
                ": one camera pose per robot pose");
  }
}

ClosedFormMethod ParseMethod(const std::string& name) {
  ClosedFormMethod method;
  if (!ParseClosedFormMethod(name, &method)) {
    throw Error("method: unknown method '" + name +
                "' (dq_two_step | quat_two_step | dq_one_step | li | shah)");
  }
  return method;
}

struct Solution {
  Rigid3d flange_from_camera;
  Rigid3d base_from_target;
  // [flange_from_camera, base_from_target] in the tangent of result.yaml
  // (R <- R Exp(dr), t <- t + dt), when asked for.
  Eigen::MatrixXd covariance;
};

// How the closed form is set up: the eye-in-hand equation of the dataset
// files (A_i = base_from_flange, B_i = target_from_camera, X =
// flange_from_camera, Y = base_from_target), or OpenCV's robot-world one
// term for term (A_i = world2cam = camera_from_target, B_i = base2gripper =
// flange_from_base, X = base2world = target_from_base, Y = gripper2cam =
// camera_from_flange), so that li and shah give OpenCV's answer to
// rounding on noisy data too (the two are different least-squares problems,
// whose answers differ at the noise level).
enum class Arrangement { kEyeInHand, kOpenCvRobotWorld };

// The closed form, then with `refine` the pose-only refinement (robust
// loss, outlier pairs rejected, plain least squares on the rest) seeded by
// it. Runs without the GIL.
Solution Solve(const Pairs& pairs, ClosedFormMethod method, bool refine,
               bool covariance, Arrangement arrangement) {
  if (covariance && !refine) {
    throw Error("return_covariance=True needs refine=True (the covariance is "
                "the refinement's)");
  }
  const size_t n = pairs.camera_from_target.size();
  const bool opencv = arrangement == Arrangement::kOpenCvRobotWorld;
  std::vector<Rigid3d> a, b;
  a.reserve(n);
  b.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    a.push_back(opencv ? pairs.camera_from_target[i]
                       : pairs.base_from_flange[i]);
    b.push_back(opencv ? pairs.base_from_flange[i].Inverse()
                       : pairs.camera_from_target[i].Inverse());
  }
  Solution out;
  ClosedFormOptions options;
  options.method = method;
  ClosedFormSummary summary;
  Rigid3d x, y;
  bool solved = false;
  {
    py::gil_scoped_release release;
    solved = SolveAxyb(a, b, options, &x, &y, &summary);
  }
  if (!solved) throw Error(summary.message);
  out.flange_from_camera = opencv ? y.Inverse() : x;
  out.base_from_target = opencv ? x.Inverse() : y;
  if (!refine) return out;

  Dataset dataset;
  dataset.setup = Setup::kEyeInHand;
  for (size_t i = 0; i < n; ++i) {
    Sample sample;
    sample.id = std::to_string(i);
    sample.base_from_flange = pairs.base_from_flange[i];
    sample.camera_from_target = pairs.camera_from_target[i];
    dataset.samples.push_back(std::move(sample));
  }
  RefineOptions refine_options;
  refine_options.compute_covariance = covariance;
  RefineResult result;
  RefineSummary refine_summary;
  bool refined = false;
  {
    py::gil_scoped_release release;
    refined = Refine(dataset, {out.flange_from_camera, out.base_from_target},
                     refine_options, &result, &refine_summary);
  }
  if (!refined) throw Error(refine_summary.message);
  out.flange_from_camera = result.robot_side;
  out.base_from_target = result.world_side;
  if (!covariance) return out;
  if (!result.covariance.ok()) {
    throw Error("covariance: " + result.covariance.message);
  }
  // The two transforms' rows, found by label.
  const std::vector<std::string>& labels = result.covariance.labels;
  std::vector<int> rows;
  for (const char* frame : {"flange_from_camera", "base_from_target"}) {
    for (const char* c : {"rx", "ry", "rz", "tx", "ty", "tz"}) {
      const std::string label = std::string(frame) + "." + c;
      int row = -1;
      for (size_t k = 0; k < labels.size(); ++k) {
        if (labels[k] == label) row = static_cast<int>(k);
      }
      if (row < 0) {
        throw Error("covariance: " + label + " is not free in the refinement");
      }
      rows.push_back(row);
    }
  }
  out.covariance.resize(12, 12);
  for (int r = 0; r < 12; ++r) {
    for (int c = 0; c < 12; ++c) {
      out.covariance(r, c) = result.covariance.covariance(rows[r], rows[c]);
    }
  }
  return out;
}

// d(inverse) / d(pose) in the tangent R <- R Exp(dr), t <- t + dt: with
// T^-1 = (R^T, t' = -R^T t), dr' = -R dr and dt' = [t']x dr - R^T dt.
Eigen::Matrix<double, 6, 6> InverseJacobian(const Rigid3d& pose) {
  const Eigen::Matrix3d r = pose.RotationMatrix();
  const Eigen::Vector3d t_inv = -(r.transpose() * pose.translation);
  Eigen::Matrix<double, 6, 6> j = Eigen::Matrix<double, 6, 6>::Zero();
  j.block<3, 3>(0, 0) = -r;
  j.block<3, 3>(3, 0) = Hat(t_inv);
  j.block<3, 3>(3, 3) = -r.transpose();
  return j;
}

py::tuple CalibrateHandEye(const py::handle& r_gripper2base,
                           const py::handle& t_gripper2base,
                           const py::handle& r_target2cam,
                           const py::handle& t_target2cam,
                           const std::string& method, bool refine,
                           bool return_covariance) {
  Pairs pairs;
  pairs.base_from_flange = Poses(r_gripper2base, t_gripper2base,
                                 "R_gripper2base", "t_gripper2base", false);
  pairs.camera_from_target = Poses(r_target2cam, t_target2cam, "R_target2cam",
                                   "t_target2cam", false);
  CheckSameCount(pairs, "R_gripper2base", "R_target2cam");
  const Solution s = Solve(pairs, ParseMethod(method), refine,
                           return_covariance, Arrangement::kEyeInHand);
  const Rigid3d& x = s.flange_from_camera;
  if (!return_covariance) {
    return py::make_tuple(ToArray3x3(x.RotationMatrix()),
                          ToArray3x1(x.translation));
  }
  return py::make_tuple(ToArray3x3(x.RotationMatrix()),
                        ToArray3x1(x.translation),
                        ToArray(s.covariance.topLeftCorner(6, 6)));
}

py::tuple CalibrateRobotWorldHandEye(const py::handle& r_world2cam,
                                     const py::handle& t_world2cam,
                                     const py::handle& r_base2gripper,
                                     const py::handle& t_base2gripper,
                                     const std::string& method, bool refine,
                                     bool return_covariance) {
  Pairs pairs;
  pairs.camera_from_target = Poses(r_world2cam, t_world2cam, "R_world2cam",
                                   "t_world2cam", false);
  pairs.base_from_flange = Poses(r_base2gripper, t_base2gripper,
                                 "R_base2gripper", "t_base2gripper", true);
  CheckSameCount(pairs, "R_base2gripper", "R_world2cam");
  const Solution s = Solve(pairs, ParseMethod(method), refine,
                           return_covariance, Arrangement::kOpenCvRobotWorld);
  const Rigid3d base2world = s.base_from_target.Inverse();
  const Rigid3d gripper2cam = s.flange_from_camera.Inverse();
  py::list out;
  out.append(ToArray3x3(base2world.RotationMatrix()));
  out.append(ToArray3x1(base2world.translation));
  out.append(ToArray3x3(gripper2cam.RotationMatrix()));
  out.append(ToArray3x1(gripper2cam.translation));
  if (return_covariance) {
    // Solution order [flange_from_camera, base_from_target] -> the returned
    // [base2world, gripper2cam], each through its inverse's Jacobian.
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(12, 12);
    j.block<6, 6>(0, 6) = InverseJacobian(s.base_from_target);
    j.block<6, 6>(6, 0) = InverseJacobian(s.flange_from_camera);
    out.append(ToArray(j * s.covariance * j.transpose()));
  }
  return py::tuple(out);
}

constexpr char kHandEyeDoc[] =
    "calibrate_hand_eye(R_gripper2base, t_gripper2base, R_target2cam, t_target2cam,\n"
    "                   method=\"dq_two_step\", refine=False, return_covariance=False)\n"
    "\n"
    "cv2.calibrateHandEye's arguments and answer: R_gripper2base / t_gripper2base\n"
    "(base_from_flange, the robot's poses), R_target2cam / t_target2cam\n"
    "(camera_from_target, the target's poses in the camera) as lists of 3x3 (or\n"
    "3x1 rotation vectors) and 3x1 arrays, or N x 3 x 3 and N x 3 (x 1) arrays.\n"
    "Returns (R_cam2gripper (3, 3), t_cam2gripper (3, 1)), float64: the camera in\n"
    "the gripper (flange_from_camera). refine=True polishes the closed form on the\n"
    "pose residuals (robust loss, outlier pairs rejected, translations in metres);\n"
    "return_covariance=True (with refine) appends the 6x6 covariance of\n"
    "cam2gripper in result.yaml's tangent [rx ry rz tx ty tz] (R <- R Exp(dr),\n"
    "t <- t + dt; radians, metres). method: one of handeye.METHODS.\n";

constexpr char kRobotWorldDoc[] =
    "calibrate_robot_world_hand_eye(R_world2cam, t_world2cam, R_base2gripper,\n"
    "                               t_base2gripper, method=\"dq_two_step\",\n"
    "                               refine=False, return_covariance=False)\n"
    "\n"
    "cv2.calibrateRobotWorldHandEye's arguments and answer: R_world2cam /\n"
    "t_world2cam (camera_from_world, the world being the target's frame),\n"
    "R_base2gripper / t_base2gripper (gripper_from_base, the robot's poses\n"
    "inverted). Returns (R_base2world, t_base2world, R_gripper2cam,\n"
    "t_gripper2cam), float64 (3, 3) and (3, 1): world_from_base and\n"
    "camera_from_gripper. return_covariance=True (with refine=True) appends the\n"
    "12x12 covariance of [base2world, gripper2cam] in result.yaml's tangent.\n";

}  // namespace

void DefineDropIns(py::module_& m) {
  m.def("calibrate_hand_eye", &CalibrateHandEye, py::arg("R_gripper2base"),
        py::arg("t_gripper2base"), py::arg("R_target2cam"),
        py::arg("t_target2cam"), py::arg("method") = "dq_two_step",
        py::arg("refine") = false, py::arg("return_covariance") = false,
        kHandEyeDoc);
  m.def("calibrate_robot_world_hand_eye", &CalibrateRobotWorldHandEye,
        py::arg("R_world2cam"), py::arg("t_world2cam"),
        py::arg("R_base2gripper"), py::arg("t_base2gripper"),
        py::arg("method") = "dq_two_step", py::arg("refine") = false,
        py::arg("return_covariance") = false, kRobotWorldDoc);
}

}  // namespace python
}  // namespace handeye
