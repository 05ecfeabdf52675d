// numpy <-> Eigen for the Python module, with the checks that keep bad
// arrays from reaching the solvers: every refusal is a handeye.Error (a
// ValueError) naming the argument, the entry and what is wrong.
#ifndef HANDEYE_PYTHON_SRC_CONVERT_H_
#define HANDEYE_PYTHON_SRC_CONVERT_H_

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "core/rigid3.h"

namespace handeye {
namespace python {

namespace py = pybind11;

// Raised for every refusal; translated to handeye.Error.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The largest |R^T R - I| accepted in a rotation (the dataset reader's
// limit, io/formats/FORMATS.md); below it the nearest rotation is used.
inline constexpr double kMaxRotationDeviation = 1e-3;

// Rotations: a list (or tuple) of 3x3 matrices or of 3-element rotation
// vectors (3x1, 1x3 or 3, axis times angle, as OpenCV accepts), or one array
// N x 3 x 3, N x 3 x 1 or N x 3. Each one checked: finite, a rotation to
// kMaxRotationDeviation, not a reflection.
std::vector<Eigen::Matrix3d> ToRotations(const py::handle& object,
                                         const char* name);
// Translations: a list of 3x1 / 1x3 / 3 vectors or an array N x 3 x 1 or
// N x 3; finite.
std::vector<Eigen::Vector3d> ToTranslations(const py::handle& object,
                                            const char* name);
// A rigid transform from a 4x4 array (last row [0 0 0 1]).
Rigid3d ToPose(const py::handle& object, const std::string& name);

// float64 arrays that own their data, C order.
py::array_t<double> ToArray(const Eigen::MatrixXd& m);
py::array_t<double> ToArray3x3(const Eigen::Matrix3d& m);
py::array_t<double> ToArray3x1(const Eigen::Vector3d& v);
py::array_t<double> ToArray4x4(const Rigid3d& pose);

}  // namespace python
}  // namespace handeye

#endif  // HANDEYE_PYTHON_SRC_CONVERT_H_
