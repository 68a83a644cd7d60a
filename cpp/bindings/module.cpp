// weldcpp._core: the C++ core for Python. One bind_* function per area (design.md).
#include <pybind11/pybind11.h>

#include "abandonable.hpp"

namespace py = pybind11;

namespace weldcpp::bindings {
void bind_robot(py::module_& m);
void bind_ik(py::module_& m);
void bind_numeric_ik(py::module_& m);
void bind_collision(py::module_& m);
void bind_evaluation(py::module_& m);
}

PYBIND11_MODULE(_core, m) {
  m.doc() = "weldcpp C++ core: robot kinematics and statics on KDL, collisions on FCL (see the weldcpp package).";
  weldcpp::bindings::bind_robot(m);
  weldcpp::bindings::bind_ik(m);
  weldcpp::bindings::bind_numeric_ik(m);
  weldcpp::bindings::bind_collision(m);
  weldcpp::bindings::bind_evaluation(m);
  // Loads given up on by Ctrl-C may still run: wait for them before the libraries' statics
  // are destroyed (abandonable.hpp).
  py::module_::import("atexit").attr("register")(py::cpp_function(&weldcpp::bindings::wait_for_abandoned_workers));
}
