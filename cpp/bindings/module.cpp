// weldcpp._core: the C++ core for Python. One bind_* function per area (design.md).
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace weldcpp::bindings {
void bind_robot(py::module_& m);
void bind_ik(py::module_& m);
}

PYBIND11_MODULE(_core, m) {
  m.doc() = "weldcpp C++ core: robot kinematics and statics on KDL (see the weldcpp package).";
  weldcpp::bindings::bind_robot(m);
  weldcpp::bindings::bind_ik(m);
}
