#include "python/src/convert.h"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/rotation.h"

namespace handeye {
namespace python {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string ShapeText(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(a.shape(i));
  }
  return text + (a.ndim() == 1 ? ",)" : ")");
}

std::string TypeName(const py::handle& object) {
  return py::str(py::type::handle_of(object).attr("__name__"));
}

// `object` as a float64 array, or an Error naming `what`.
Array AsArray(const py::handle& object, const std::string& what) {
  Array array = Array::ensure(object);
  if (!array) {
    throw Error(what + ": expected an array of numbers, got " +
                TypeName(object));
  }
  return array;
}

bool IsSequence(const py::handle& object) {
  return py::isinstance<py::list>(object) || py::isinstance<py::tuple>(object);
}

// The entries of a list argument, or the slices along the first axis of one
// N x 3 x k or N x 3 array, as arrays.
std::vector<Array> Entries(const py::handle& object, const char* name,
                           const char* expected) {
  std::vector<Array> entries;
  if (IsSequence(object)) {
    const py::sequence sequence = py::reinterpret_borrow<py::sequence>(object);
    entries.reserve(sequence.size());
    for (size_t i = 0; i < sequence.size(); ++i) {
      entries.push_back(AsArray(sequence[i], std::string(name) + "[" +
                                                 std::to_string(i) + "]"));
    }
    return entries;
  }
  const Array array = AsArray(object, name);
  const bool stacked_vectors = array.ndim() == 2 && array.shape(1) == 3;
  if (array.ndim() != 3 && !stacked_vectors) {
    throw Error(std::string(name) + ": expected " + expected + ", got shape " +
                ShapeText(array));
  }
  entries.reserve(array.shape(0));
  for (py::ssize_t i = 0; i < array.shape(0); ++i) {
    entries.push_back(Array::ensure(array[py::int_(i)]));
  }
  return entries;
}

bool IsVector3(const Array& a) {
  if (a.size() != 3) return false;
  return a.ndim() == 1 || (a.ndim() == 2 && (a.shape(0) == 3 || a.shape(1) == 3));
}

void CheckFinite(const double* data, py::ssize_t n, const std::string& what) {
  for (py::ssize_t i = 0; i < n; ++i) {
    if (!std::isfinite(data[i])) {
      throw Error(what + ": not a finite number (" + Number(data[i]) + ")");
    }
  }
}

// The rotation `m` is, or the nearest one when it is off by more than
// rounding (an SVD, skipped for the exact rotations most callers pass).
Eigen::Matrix3d CheckedRotation(const Eigen::Matrix3d& m,
                                const std::string& what) {
  const double deviation =
      (m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const bool reflection = m.determinant() < 0.0;
  if (reflection) {
    throw Error(what + ": a reflection (determinant " +
                Number(m.determinant()) + "), not a rotation");
  }
  if (!(deviation <= kMaxRotationDeviation)) {
    throw Error(what + ": not a rotation matrix (|R^T R - I| = " +
                Number(deviation) + " > " + Number(kMaxRotationDeviation) +
                ")");
  }
  return deviation > 1e-12 ? Orthonormalize(m) : m;
}

}  // namespace

std::vector<Eigen::Matrix3d> ToRotations(const py::handle& object,
                                         const char* name) {
  const std::vector<Array> entries = Entries(
      object, name,
      "a list of 3x3 rotation matrices (or 3x1 rotation vectors), or an "
      "N x 3 x 3 array");
  std::vector<Eigen::Matrix3d> out;
  out.reserve(entries.size());
  for (size_t i = 0; i < entries.size(); ++i) {
    const Array& a = entries[i];
    const std::string what = std::string(name) + "[" + std::to_string(i) + "]";
    if (a.ndim() == 2 && a.shape(0) == 3 && a.shape(1) == 3) {
      CheckFinite(a.data(), 9, what);
      const Eigen::Matrix3d m =
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
              a.data());
      out.push_back(CheckedRotation(m, what));
    } else if (IsVector3(a)) {
      CheckFinite(a.data(), 3, what);
      out.push_back(ExpSO3(Eigen::Vector3d(a.data()[0], a.data()[1],
                                           a.data()[2])));
    } else {
      throw Error(what + ": expected a 3x3 rotation matrix or a 3x1 rotation "
                         "vector, got shape " + ShapeText(a));
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> ToTranslations(const py::handle& object,
                                            const char* name) {
  const std::vector<Array> entries = Entries(
      object, name, "a list of 3x1 translations, or an N x 3 array");
  std::vector<Eigen::Vector3d> out;
  out.reserve(entries.size());
  for (size_t i = 0; i < entries.size(); ++i) {
    const Array& a = entries[i];
    const std::string what = std::string(name) + "[" + std::to_string(i) + "]";
    if (!IsVector3(a)) {
      throw Error(what + ": expected a 3x1 translation, got shape " +
                  ShapeText(a));
    }
    CheckFinite(a.data(), 3, what);
    out.emplace_back(a.data()[0], a.data()[1], a.data()[2]);
  }
  return out;
}

Rigid3d ToPose(const py::handle& object, const std::string& name) {
  const Array a = AsArray(object, name);
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
    throw Error(name + ": expected a 4x4 rigid transform, got shape " +
                ShapeText(a));
  }
  CheckFinite(a.data(), 16, name);
  const Eigen::Matrix4d m =
      Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(a.data());
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() >
      1e-9) {
    throw Error(name + ": the last row of a rigid transform must be "
                       "[0, 0, 0, 1]");
  }
  const Eigen::Matrix3d r = CheckedRotation(m.block<3, 3>(0, 0), name);
  return Rigid3d(QuaternionFromMatrix(r), m.block<3, 1>(0, 3));
}

py::array_t<double> ToArray(const Eigen::MatrixXd& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()),
                           static_cast<py::ssize_t>(m.cols())});
  auto view = out.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) view(r, c) = m(r, c);
  }
  return out;
}

py::array_t<double> ToArray3x3(const Eigen::Matrix3d& m) { return ToArray(m); }

py::array_t<double> ToArray3x1(const Eigen::Vector3d& v) { return ToArray(v); }

py::array_t<double> ToArray4x4(const Rigid3d& pose) {
  return ToArray(pose.Matrix());
}

}  // namespace python
}  // namespace handeye
