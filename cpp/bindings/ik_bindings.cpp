// Python bindings of the closed-form IK and the singularity distances, as Robot methods.
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "released.hpp"
#include "robot_handle.hpp"

namespace weldcpp::bindings {

namespace {

struct IkResult {
  py::array_t<double> q;
  std::vector<std::string> labels;
  py::array_t<bool> singular;
};

IkResult to_result(const IkSolutions& s, const IkSolver& ik) {
  IkResult r{py::array_t<double>({py::ssize_t(s.count), py::ssize_t(kDof)}), {},
             py::array_t<bool>(py::ssize_t(s.count))};
  for (int k = 0; k < s.count; ++k) {
    for (int i = 0; i < kDof; ++i) r.q.mutable_at(k, i) = s[k].q[i];
    r.labels.push_back(ik.posture_name(s[k].label));
    r.singular.mutable_at(k) = s[k].singular;
  }
  return r;
}

py::dict singularity_dict(const SingularityDistances& s) {
  py::dict d;
  d["shoulder"] = s.shoulder_deg;
  d["elbow"] = s.elbow_deg;
  d["wrist"] = s.wrist_deg;
  d["jacobian"] = s.jacobian_deg;
  return d;
}

}  // namespace

void bind_ik(py::module_& m) {
  m.def(
      "posture_name",
      [](int label) {
        if (label < 0 || label > 7)
          throw py::value_error("label: expected a closed-form posture label in 0..7, got " + std::to_string(label));
        return posture_name(PostureLabel(label));
      },
      py::arg("label"),
        "Name of a posture label 0..7 (bit 0 shoulder, bit 1 elbow, bit 2 wrist): e.g. 'S+E-W+'.");

  py::class_<IkResult>(m, "IkResult", "All IK solutions of one pose.")
      .def_readonly("q", &IkResult::q, "(k, 6) joint angles in (-pi, pi]")
      .def_readonly("labels", &IkResult::labels, "(k,) posture names: 'S+E-W+' (closed forms) or 'P3' (general arms: index in the canonical order)")
      .def_readonly("singular", &IkResult::singular, "(k,) True where branches coincide (closed forms) or within about 1e-3 rad of a singularity (general)")
      .def("__len__", [](const IkResult& r) { return r.labels.size(); })
      .def("__repr__", [](const IkResult& r) { return "<IkResult " + std::to_string(r.labels.size()) + " solutions>"; });

  auto robot = py::reinterpret_borrow<py::class_<RobotHandle>>(m.attr("Robot"));
  robot
      .def_property_readonly(
          "ik_family",
          [](RobotHandle& r) {
            switch (r.ik().family()) {
              case IkFamily::SphericalWrist:
                return "spherical_wrist";
              case IkFamily::ParallelAxes:
                return "parallel_axes";
              default:
                return "general";
            }
          },
          "The IK family detected from the URDF's joint axes: 'spherical_wrist', 'parallel_axes' (closed forms) or "
          "'general'.")
      .def_property_readonly(
          "ik_method", [](RobotHandle& r) { return r.ik().method(); },
          "The method the IK uses: 'closed_form_spherical_wrist', 'closed_form_parallel_axes', 'search_1d_joint4', "
          "'search_1d_joint6', 'polynomial_raghavan_roth' or 'search_2d_joints56'.")
      .def_property_readonly(
          "ik_method_reason", [](RobotHandle& r) { return r.ik().method_reason(); },
          "Why that method: the axis pattern found in the URDF.")
      .def_property_readonly(
          "ik_max_solutions", [](RobotHandle& r) { return r.ik().max_solutions(); },
          "How many IK solutions a pose can have here: 8 (closed forms) or 16 (general arms); ik_batch's slots.")
      .def(
          "dh",
          [](RobotHandle& r) {
            const DhModel dh = published_dh(*r.model);
            py::array_t<double> out({6, 4});
            for (int i = 0; i < kDof; ++i) {
              out.mutable_at(i, 0) = dh.rows[i].d;
              out.mutable_at(i, 1) = dh.rows[i].a;
              out.mutable_at(i, 2) = dh.rows[i].alpha;
              out.mutable_at(i, 3) = dh.rows[i].offset;
            }
            return out;
          },
          R"doc(
Standard-DH parameters read from the URDF's joint axes, in the convention robot makers
publish: DH frame 0 is joint 1's parent link when its z lies along axis 1 (UR's
base_link_inertia), and each x_i is chosen so that |offset| <= pi/2 (so a_i may be negative,
as in UR's tables). Frame 6 is the link "flange" when it lies on axis 6.

Returns
-------
ndarray, shape (6, 4)
    Rows i = 1..6 of (d, a, alpha, offset), with theta_i = q_i + offset. The tool pose is
    dh_frame0() @ prod_i Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i) @ dh_frame6_to_tool().
)doc")
      .def(
          "dh_frame0",
          [](RobotHandle& r) {
            py::array_t<double> out({4, 4});
            write_pose(published_dh(*r.model).base_to_frame0, out.mutable_data());
            return out;
          },
          "DH frame 0 of dh()'s rows in the URDF base frame, shape (4, 4).")
      .def(
          "dh_frame6_to_tool",
          [](RobotHandle& r) {
            py::array_t<double> out({4, 4});
            write_pose(published_dh(*r.model).frame6_to_tool, out.mutable_data());
            return out;
          },
          "The tool frame in DH frame 6 of dh()'s rows, shape (4, 4).")
      .def(
          "ik",
          [](RobotHandle& r, const ArrayLike& pose) {
            const Pose X = to_pose(pose, "pose");
            IkSolutions s;
            r.ik().solve(X, s);
            return to_result(s, r.ik());
          },
          py::arg("pose"), R"doc(
Every IK solution of a tool pose (closed form, or the general solver for other arms).

Parameters
----------
pose : array_like, shape (4, 4)
    The pose of the tool frame in the base frame.

Returns
-------
IkResult
    ``.q`` (k, 6), ``.labels`` (k,), ``.singular`` (k,); k = 0 when unreachable.
)doc")
      .def(
          "ik_general",
          [](RobotHandle& r, const ArrayLike& pose) {
            const Pose X = to_pose(pose, "pose");
            IkSolutions s;
            {
              py::gil_scoped_release release;
              r.ik().solve_general(X, s);
            }
            return to_result(s, r.ik());
          },
          py::arg("pose"), R"doc(
Every IK solution of a tool pose by the general solver, whatever the arm (for a closed-form
arm, a second answer to compare with ``ik``). Labels are canonical indices ('P0', ...).

Parameters
----------
pose : array_like, shape (4, 4)
    The pose of the tool frame in the base frame.

Returns
-------
IkResult
)doc")
      .def(
          "ik_batch",
          [](RobotHandle& r, const ArrayLike& poses_in) {
            // Every pose checked (a rigid motion) before the GIL is released: the closed
            // forms assume a rotation, and return "valid" nonsense for anything else.
            const std::vector<Pose> poses = to_poses(as_array(poses_in, "poses"), "poses");
            const py::ssize_t n = py::ssize_t(poses.size());
            const IkSolver& solver = r.ik();
            const py::ssize_t slots = solver.max_solutions();
            py::array_t<double> q({n, slots, py::ssize_t(kDof)});
            py::array_t<bool> valid({n, slots});
            double* qo = q.mutable_data();
            bool* vo = valid.mutable_data();
            run_released(
                [&](StopFlag stop) {
              parallel_for(n, [&](py::ssize_t begin, py::ssize_t end) {
                IkSolutions s;
                for (py::ssize_t i = begin; i < end; ++i) {
                  if ((i & 255) == 0) poll_stop(stop);
                  solver.solve(poses[size_t(i)], s);
                  const py::ssize_t row = slots * kDof;
                  std::fill(qo + i * row, qo + (i + 1) * row, std::nan(""));
                  std::fill(vo + i * slots, vo + (i + 1) * slots, false);
                  for (int k = 0; k < s.count; ++k) {
                    const int slot = s[k].label;
                    Eigen::Map<Vector6d> qk(qo + i * row + slot * kDof);
                    qk = s[k].q;
                    vo[i * slots + slot] = true;
                  }
                }
              });
                },
                n >= kLongCallRows);
            return py::make_tuple(q, valid);
          },
          py::arg("poses"), R"doc(
IK of many tool poses, with the GIL released.

Parameters
----------
poses : array_like, shape (N, 4, 4)

Returns
-------
q : ndarray, shape (N, S, 6)
    S = ik_max_solutions (8 for the closed forms, 16 for general arms). Slot k holds the
    solution with posture label k (closed forms: see posture_name; general arms: the k-th in
    the pose's canonical order), NaN where absent.
valid : ndarray of bool, shape (N, S)
)doc")
      .def(
          "singularity",
          [](RobotHandle& r, const ArrayLike& q_in) -> py::object {
            const Array q = as_array(q_in, "q");
            const py::ssize_t n = check_joints(q, "q");
            check_rows(q, n, "q");  // a NaN joint has no distance to a singularity
            const IkSolver& solver = r.ik();
            if (n < 0) return singularity_dict(solver.singularity(row(q, -1)));
            py::array_t<double> sh(n), el(n), wr(n), jac(n);
            for (py::ssize_t i = 0; i < n; ++i) {
              const auto s = solver.singularity(row(q, i));
              sh.mutable_at(i) = s.shoulder_deg;
              el.mutable_at(i) = s.elbow_deg;
              wr.mutable_at(i) = s.wrist_deg;
              jac.mutable_at(i) = s.jacobian_deg;
            }
            py::dict d;
            d["shoulder"] = sh;
            d["elbow"] = el;
            d["wrist"] = wr;
            d["jacobian"] = jac;
            return d;
          },
          py::arg("q"), R"doc(
Distance to each singular family in degrees: {'shoulder', 'elbow', 'wrist', 'jacobian'}
(floats for q of shape (6,), arrays for (N, 6)). The shoulder family's equivalent angle is
the angle between axis 1 and the wrist point seen from the shoulder, in the arm's plane.
'jacobian' is a general arm's one family: acos(1 - sigma^2) for the smallest singular value
sigma of the Jacobian with its linear rows divided by L_arm (90 for the closed forms, whose
three families are 90 for a general arm). cpp/include/weldcpp/ik/ik.hpp documents each family.
)doc")
      .def(
          "is_singular",
          [](RobotHandle& r, const ArrayLike& q_in, double margin_deg) -> py::object {
            const Array q = as_array(q_in, "q");
            const py::ssize_t n = check_joints(q, "q");
            check_rows(q, n, "q");
            require_range(margin_deg, "margin_deg", 0.0, 90.0, "an angle in degrees");
            const IkSolver& solver = r.ik();
            if (n < 0) return py::bool_(solver.is_singular(row(q, -1), margin_deg));
            py::array_t<bool> out(n);
            for (py::ssize_t i = 0; i < n; ++i) out.mutable_at(i) = solver.is_singular(row(q, i), margin_deg);
            return out;
          },
          py::arg("q"), py::arg("margin_deg") = 6.0,
          "True where a configuration is within margin_deg of a singular family (spec: 6 degrees).");
}

}  // namespace weldcpp::bindings
