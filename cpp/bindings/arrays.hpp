#pragma once
// Shape-checked conversions between numpy arrays and the core's fixed-size types.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "weldcpp/types.hpp"

namespace weldcpp::bindings {

namespace py = pybind11;
// forcecast + c_style: a non-contiguous or integer array is copied into a dense double one.
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

inline std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// (6,) or (N, 6): returns N, or -1 for a single vector. Throws ValueError otherwise.
inline py::ssize_t check_joints(const Array& q, const char* name) {
  if (q.ndim() == 1 && q.shape(0) == kDof) return -1;
  if (q.ndim() == 2 && q.shape(1) == kDof) return q.shape(0);
  throw py::value_error(std::string(name) + ": expected shape (6,) or (N, 6), got " + shape_of(q));
}

inline Vector6d row(const Array& q, py::ssize_t i) {
  return Eigen::Map<const Vector6d>(q.data() + (i < 0 ? 0 : i * kDof));
}

inline Pose to_pose(const Array& m, const char* name) {
  if (m.ndim() != 2 || m.shape(0) != 4 || m.shape(1) != 4)
    throw py::value_error(std::string(name) + ": expected a (4, 4) pose, got " + shape_of(m));
  Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> M(m.data());
  if (!M.allFinite()) throw py::value_error(std::string(name) + ": expected finite values, got NaN or inf");
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw py::value_error(std::string(name) + ": the last row must be (0, 0, 0, 1)");
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
    throw py::value_error(std::string(name) + ": the rotation part is not a rotation matrix");
  Pose p = Pose::Identity();
  p.linear() = R;
  p.translation() = M.topRightCorner<3, 1>();
  return p;
}

inline void write_pose(const Pose& p, double* out) {
  Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> m(out);
  m = p.matrix();
}

}  // namespace weldcpp::bindings
