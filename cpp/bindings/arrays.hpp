#pragma once
// Checked conversions between numpy arrays and the core's fixed-size types: the Python
// side of the validation layer (weldcpp/io/validate.hpp, issue 16). Every array argument is
// taken as a Python object and converted here, so that each error is a ValueError naming
// the argument and what was expected, never a TypeError that reprs the whole input, and
// a complex array is refused instead of losing its imaginary part.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <utility>
#include <vector>

#include "weldcpp/types.hpp"
#include "weldcpp/io/validate.hpp"

namespace weldcpp::bindings {

namespace py = pybind11;
// forcecast + c_style: a non-contiguous or integer array is copied into a dense double one.
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// An array argument as the caller passed it: any Python object, converted by as_array
// inside the call so that every error names the argument. Signatures and the .pyi stub
// show it as numpy.typing.ArrayLike.
struct ArrayLike : py::object {
  ArrayLike() = default;
  explicit ArrayLike(py::object o) : py::object(std::move(o)) {}
};

inline std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// Any array_like of real numbers (bool, integer or float dtypes) as a dense float64 array.
inline Array as_array(const py::handle& obj, const char* name) {
  py::array a;
  if (py::isinstance<py::array>(obj)) {
    a = py::reinterpret_borrow<py::array>(obj);
  } else {
    try {
      a = py::module_::import("numpy").attr("asarray")(obj);
    } catch (const py::error_already_set&) {
      throw py::value_error(std::string(name) + ": expected an array of numbers, got a " +
                            std::string(py::str(py::type::of(obj).attr("__name__"))) +
                            " that numpy cannot turn into one (ragged or mixed)");
    }
  }
  const char kind = a.dtype().kind();
  if (kind != 'b' && kind != 'i' && kind != 'u' && kind != 'f')
    throw py::value_error(std::string(name) + ": expected real numbers (a float or integer array), got dtype " +
                          std::string(py::str(a.dtype())));
  return Array::ensure(a);
}

// (6,) or (N, 6), N >= 0: returns N, or -1 for a single vector. Throws ValueError otherwise.
inline py::ssize_t check_joints(const Array& q, const char* name) {
  if (q.ndim() == 1 && q.shape(0) == kDof) return -1;
  if (q.ndim() == 2 && q.shape(1) == kDof) return q.shape(0);
  throw py::value_error(std::string(name) + ": expected shape (6,) or (N, 6), got " + shape_of(q));
}

// Rows of a (6,) or (N, 6) array: 1 for a single vector, else N (possibly 0).
inline py::ssize_t rows_of(py::ssize_t n) { return n < 0 ? 1 : n; }

inline Vector6d row(const Array& q, py::ssize_t i) {
  return Eigen::Map<const Vector6d>(q.data() + (i < 0 ? 0 : i * kDof));
}

// Batch calls check every row before releasing the GIL, so a bad row raises cleanly.
inline void check_rows(const Array& q, py::ssize_t n, const char* name) {
  for (py::ssize_t i = 0; i < rows_of(n); ++i)
    if (!row(q, i).allFinite())
      throw py::value_error(std::string(name) + ": expected finite joint angles, got NaN or inf in row " +
                            std::to_string(i));
}

// A (4, 4) pose: a rigid motion (weldcpp::checked_pose: finite, last row exact, rotation
// within 1e-9).
inline Pose to_pose(const Array& m, const char* name) {
  if (m.ndim() != 2 || m.shape(0) != 4 || m.shape(1) != 4)
    throw py::value_error(std::string(name) + ": expected a (4, 4) pose, got shape " + shape_of(m));
  return checked_pose(m.data(), name);
}
inline Pose to_pose(const py::handle& obj, const char* name) { return to_pose(as_array(obj, name), name); }
inline Pose pose_or_identity(const py::object& obj, const char* name) {
  return obj.is_none() ? Pose::Identity() : to_pose(obj, name);
}

// (N, 4, 4) poses, N >= 0, each a checked pose ("poses[7]: expected a rotation matrix ...").
inline std::vector<Pose> to_poses(const Array& a, const char* name) {
  if (a.ndim() != 3 || a.shape(1) != 4 || a.shape(2) != 4)
    throw py::value_error(std::string(name) + ": expected shape (N, 4, 4), got " + shape_of(a));
  std::vector<Pose> out(size_t(a.shape(0)));
  const std::string n = name;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out[size_t(i)] = checked_pose(a.data() + 16 * i, n, long(i));
  return out;
}

inline void write_pose(const Pose& p, double* out) {
  Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> m(out);
  m = p.matrix();
}

}  // namespace weldcpp::bindings

namespace pybind11::detail {
template <>
struct type_caster<weldcpp::bindings::ArrayLike> {
  PYBIND11_TYPE_CASTER(weldcpp::bindings::ArrayLike, const_name("numpy.typing.ArrayLike"));
  bool load(handle src, bool) {
    value = weldcpp::bindings::ArrayLike(reinterpret_borrow<object>(src));
    return true;
  }
  static handle cast(const weldcpp::bindings::ArrayLike& v, return_value_policy, handle) {
    return v.inc_ref();
  }
};
}  // namespace pybind11::detail
