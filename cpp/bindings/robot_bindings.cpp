// Python bindings of Robot: kinematics (fk, link_poses, jacobian), statics and dynamics.
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "arrays.hpp"
#include "abandonable.hpp"
#include "released.hpp"
#include "robot_handle.hpp"
#include "weldcpp/model/dynamics.hpp"

namespace weldcpp::bindings {

namespace {

py::array_t<double> vector_out(const Vector6d& v) {
  py::array_t<double> out(kDof);
  Eigen::Map<Vector6d> m(out.mutable_data());
  m = v;
  return out;
}

// Runs f(data, i, q_i) for every row of q (n rows, possibly 0), with the GIL released
// and, for long batches, Ctrl-C polled (released.hpp). Rows are split over the cores;
// each thread has its own workspace.
template <class F>
void for_each_row(const Robot& robot, const Array& q, py::ssize_t n, F&& f) {
  run_released(
      [&](StopFlag stop) {
        parallel_for(n, [&](py::ssize_t begin, py::ssize_t end) {
          RobotData data(robot);
          for (py::ssize_t i = begin; i < end; ++i) {
            if ((i & 255) == 0) poll_stop(stop);
            f(data, i, row(q, i));
          }
        });
      },
      n >= kLongCallRows);
}

// The joints argument `name` of a call: (6,) or (N, 6) finite values; sets n (-1 or N).
Array joints_of(const py::object& obj, const char* name, py::ssize_t& n) {
  Array q = as_array(obj, name);
  n = check_joints(q, name);
  check_rows(q, n, name);
  return q;
}

}  // namespace

void bind_robot(py::module_& m) {
  py::class_<RobotHandle>(m, "Robot", R"doc(
A 6R welding robot loaded from a URDF file: forward kinematics, Jacobian and static
torques computed with KDL. Joint angles in radians, lengths in metres.
)doc")
      .def_static(
          "from_urdf",
          [](const py::object& path, const std::string& tool) {
            const auto file = py::module_::import("os").attr("fspath")(path).cast<std::string>();
            // GIL released, Ctrl-C working (abandonable.hpp): a URDF may be up to 1 GiB.
            return RobotHandle(run_abandonable<Robot>([file, tool] { return Robot::from_urdf_file(file, tool); }));
          },
          py::arg("path"), py::arg("tool") = "weld_tip", R"doc(
Load a robot from a URDF file.

Parameters
----------
path : str or os.PathLike
    The URDF file. The chain from its root link to ``tool`` must have six revolute
    (or continuous) joints with ``<limit velocity= effort=>``.
tool : str
    The link whose frame is the tool frame (default ``weld_tip``, the wire tip).

Raises
------
ValueError
    If the file is missing or malformed, the tool is unknown, or the chain is not 6R.
)doc")
      .def_static(
          "from_urdf_string",
          [](const std::string& xml, const std::string& tool) {
            return RobotHandle(run_abandonable<Robot>([xml, tool] { return Robot::from_urdf_string(xml, tool); }));
          },
          py::arg("xml"), py::arg("tool") = "weld_tip", "Load a robot from URDF text (see from_urdf).")
      .def_property_readonly("name", [](const RobotHandle& r) { return r.model->name(); })
      .def_property_readonly("base_link", [](const RobotHandle& r) { return r.model->base_link(); })
      .def_property_readonly("tool", [](const RobotHandle& r) { return r.model->tool_link(); })
      .def_property_readonly("joint_names", [](const RobotHandle& r) { return r.model->joint_names(); })
      .def_property_readonly(
          "link_names",
          [](const RobotHandle& r) {
            std::vector<std::string> names;
            for (const auto& l : r.model->links()) names.push_back(l.name);
            return names;
          },
          "Names of every link, in the order of link_poses.")
      .def_property_readonly(
          "collision_geometry",
          [](const RobotHandle& r) {
            py::dict out;
            for (const auto& link : r.model->links()) {
              py::list shapes;
              for (const auto& c : link.collisions) {
                static const char* const kTypes[] = {"box", "cylinder", "sphere", "mesh"};
                py::dict s;
                s["type"] = kTypes[static_cast<int>(c.type)];
                s["size"] = py::make_tuple(c.size.x(), c.size.y(), c.size.z());
                s["mesh_path"] = c.mesh_path;
                s["scale"] = py::make_tuple(c.scale.x(), c.scale.y(), c.scale.z());
                py::array_t<double> origin({4, 4});
                write_pose(c.origin, origin.mutable_data());
                s["origin"] = origin;
                shapes.append(s);
              }
              out[py::str(link.name)] = shapes;
            }
            return out;
          },
          R"doc(
The URDF's <collision> elements of every link, as urdfdom read them (the shapes the
collision rule checks): link name -> list of dicts with ``type`` ("box", "cylinder",
"sphere" or "mesh"), ``size`` (box: edge lengths; cylinder: radius, length along the
local z; sphere: radius), ``mesh_path`` and ``scale`` (meshes) and ``origin`` (4, 4), the
shape's pose in the link frame. Links without collision geometry map to [].
)doc")
      .def_property_readonly(
          "speed_limits", [](const RobotHandle& r) { return vector_out(r.model->speed_limits()); },
          "Joint speed limits in rad/s, (6,).")
      .def_property_readonly(
          "torque_limits", [](const RobotHandle& r) { return vector_out(r.model->torque_limits()); },
          "Joint torque limits in N·m, (6,).")
      .def_property_readonly(
          "position_lower", [](const RobotHandle& r) { return vector_out(r.model->position_lower()); },
          R"doc(
Joint position lower limits in rad, (6,): a revolute joint's <limit lower=>, -inf for a
continuous joint (docs/feasibility.md: rule 0 of feasibility).
)doc")
      .def_property_readonly(
          "position_upper", [](const RobotHandle& r) { return vector_out(r.model->position_upper()); },
          R"doc(
Joint position upper limits in rad, (6,): a revolute joint's <limit upper=>, +inf for a
continuous joint.
)doc")
      .def_property(
          "l_arm", [](const RobotHandle& r) { return r.model->l_arm(); },
          [](RobotHandle& r, double v) { r.model->set_l_arm(v); },
          "The arm length L_arm in metres that normalises the criteria (docs/robots.md). A general arm's "
          "singularity measure scales the Jacobian by the L_arm it had when the IK was first used.")
      .def(
          "fk",
          [](RobotHandle& r, const ArrayLike& q_in, const ArrayLike& base_pose) -> py::array_t<double> {
            py::ssize_t n = 0;
            const Array q = joints_of(q_in, "q", n);
            const Pose base = pose_or_identity(base_pose, "base_pose");
            if (n < 0) {
              py::array_t<double> out({4, 4});
              write_pose(base * fk(*r.model, *r.data, row(q, -1)), out.mutable_data());
              return out;
            }
            py::array_t<double> out({n, py::ssize_t(4), py::ssize_t(4)});
            double* o = out.mutable_data();
            for_each_row(*r.model, q, n, [&](RobotData& d, py::ssize_t i, const Vector6d& qi) {
              write_pose(base * fk(*r.model, d, qi), o + 16 * i);
            });
            return out;
          },
          py::arg("q"), py::arg("base_pose") = py::none(), R"doc(
Pose of the tool frame.

Parameters
----------
q : array_like, shape (6,) or (N, 6)
base_pose : array_like, shape (4, 4), optional
    The base placement in the world; without it the pose is in the base frame.

Returns
-------
ndarray, shape (4, 4) or (N, 4, 4)
)doc")
      .def(
          "link_poses",
          [](RobotHandle& r, const ArrayLike& q_in, const ArrayLike& base_pose) {
            py::ssize_t n = 0;
            const Array q = joints_of(q_in, "q", n);
            const Pose base = pose_or_identity(base_pose, "base_pose");
            const auto& links = r.model->links();
            const py::ssize_t L = static_cast<py::ssize_t>(links.size());
            const py::ssize_t rows = rows_of(n);  // 0 for an empty batch
            std::vector<Pose> poses(static_cast<size_t>(rows * L));
            for_each_row(*r.model, q, rows, [&](RobotData& d, py::ssize_t i, const Vector6d& qi) {
              link_poses(*r.model, d, qi, base, poses.data() + i * L);
            });
            py::dict out;
            for (py::ssize_t k = 0; k < L; ++k) {
              py::array_t<double> a = n < 0 ? py::array_t<double>({4, 4})
                                            : py::array_t<double>({n, py::ssize_t(4), py::ssize_t(4)});
              for (py::ssize_t i = 0; i < rows; ++i) write_pose(poses[i * L + k], a.mutable_data() + 16 * i);
              out[py::str(links[k].name)] = a;
            }
            return out;
          },
          py::arg("q"), py::arg("base_pose") = py::none(), R"doc(
Pose of every link (including the fixed torch, nozzle, camera and tool frames).

Returns
-------
dict[str, ndarray]
    Link name -> (4, 4) pose, or (N, 4, 4) for q of shape (N, 6), in the base frame or,
    with ``base_pose``, in the world.
)doc")
      .def(
          "jacobian",
          [](RobotHandle& r, const ArrayLike& q_in) -> py::array_t<double> {
            py::ssize_t n = 0;
            const Array q = joints_of(q_in, "q", n);
            const py::ssize_t rows = rows_of(n);  // 0 for an empty batch
            py::array_t<double> out = n < 0 ? py::array_t<double>({6, 6})
                                            : py::array_t<double>({n, py::ssize_t(6), py::ssize_t(6)});
            double* o = out.mutable_data();
            for_each_row(*r.model, q, rows, [&](RobotData& d, py::ssize_t i, const Vector6d& qi) {
              Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> J(o + 36 * i);
              J = jacobian(*r.model, d, qi);
            });
            return out;
          },
          py::arg("q"), R"doc(
Geometric Jacobian at the tool frame's origin, in the base frame.

Returns
-------
ndarray, shape (6, 6) or (N, 6, 6)
    Rows 0-2: linear velocity; rows 3-5: angular velocity.
)doc")
      .def(
          "gravity_torques",
          [](RobotHandle& r, const ArrayLike& q_in, const ArrayLike& base_pose) -> py::array_t<double> {
            py::ssize_t n = 0;
            const Array q = joints_of(q_in, "q", n);
            const Pose base = pose_or_identity(base_pose, "base_pose");
            if (n < 0) return vector_out(gravity_torques(*r.model, *r.data, row(q, -1), base));
            py::array_t<double> out({n, py::ssize_t(kDof)});
            double* o = out.mutable_data();
            for_each_row(*r.model, q, n, [&](RobotData& d, py::ssize_t i, const Vector6d& qi) {
              Eigen::Map<Vector6d> tau(o + kDof * i);
              tau = gravity_torques(*r.model, d, qi, base);
            });
            return out;
          },
          py::arg("q"), py::arg("base_pose") = py::none(), R"doc(
Static holding torques in N·m: the torque each motor applies to hold the arm still under
gravity (0, 0, -9.81) m/s^2 in the world (docs/robots.md).

Parameters
----------
q : array_like, shape (6,) or (N, 6)
base_pose : array_like, shape (4, 4), optional
    The base placement in the world (floor, wall or ceiling); default: the identity.

Returns
-------
ndarray, shape (6,) or (N, 6)
)doc")
      .def(
          "inverse_dynamics",
          [](RobotHandle& r, const ArrayLike& q_in, const ArrayLike& qd_in, const ArrayLike& qdd_in,
             const ArrayLike& base_pose) -> py::array_t<double> {
            py::ssize_t n = 0;
            const Array q = joints_of(q_in, "q", n);
            auto same_shape = [&](const py::object& obj, const char* name) {
              py::ssize_t m = 0;
              const Array a = joints_of(obj, name, m);
              if (m != n)
                throw py::value_error(std::string(name) + ": expected the shape of q, " + shape_of(q) + ", got " +
                                      shape_of(a));
              for (py::ssize_t i = 0; i < a.size(); ++i)  // validate.hpp: kMaxJointRate
                require_range(a.data()[i], name, -kMaxJointRate, kMaxJointRate, "a joint rate (rad/s, rad/s^2)");
              return a;
            };
            const Array qd = same_shape(qd_in, "qd");
            const Array qdd = same_shape(qdd_in, "qdd");
            const Pose base = pose_or_identity(base_pose, "base_pose");
            if (n < 0) return vector_out(inverse_dynamics(*r.model, *r.data, row(q, -1), row(qd, -1), row(qdd, -1), base));
            py::array_t<double> out({n, py::ssize_t(kDof)});
            double* o = out.mutable_data();
            for_each_row(*r.model, q, n, [&](RobotData& d, py::ssize_t i, const Vector6d& qi) {
              Eigen::Map<Vector6d> tau(o + kDof * i);
              tau = inverse_dynamics(*r.model, d, qi, row(qd, i), row(qdd, i), base);
            });
            return out;
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"), py::arg("base_pose") = py::none(), R"doc(
Dynamic joint torques in N·m (inverse dynamics, KDL's recursive Newton-Euler solver): the
torque each motor applies for the arm at q to move with speeds qd and accelerations qdd
under gravity (0, 0, -9.81) m/s^2 in the world. The bodies are those of gravity_torques
(the spec's masses and centres of mass, the hose point mass) with the URDF's inertia
tensors; with qd = qdd = 0 it equals gravity_torques.

Parameters
----------
q : array_like, shape (6,) or (N, 6)
    Joint angles in rad.
qd, qdd : array_like, the shape of q
    Joint speeds in rad/s and accelerations in rad/s^2.
base_pose : array_like, shape (4, 4), optional
    The base placement in the world (floor, wall or ceiling); default: the identity.

Returns
-------
ndarray, shape (6,) or (N, 6)
)doc")
      .def("__repr__", [](const RobotHandle& r) {
        return "<weldcpp.Robot '" + r.model->name() + "' tool='" + r.model->tool_link() + "'>";
      });
}

}  // namespace weldcpp::bindings
