// Python bindings of the collision scene: Scene, its check and check_batch, load_mesh.
#include <pybind11/stl.h>

#include <optional>

#include "arrays.hpp"
#include "abandonable.hpp"
#include "released.hpp"
#include "robot_handle.hpp"
#include "scene_handle.hpp"
#include "weldcpp/collision/collision.hpp"

namespace weldcpp::bindings {

namespace {

// A pair as Python sees it: names, not indices.
struct NamedPair {
  std::string a, b;
  double distance;
  bool self_collision;
};

struct PyCheckResult {
  bool ok = true;
  std::vector<NamedPair> pairs;
  double min_distance = std::numeric_limits<double>::infinity();
  std::optional<NamedPair> nearest;
};

std::string fspath(const py::object& path) {
  return py::module_::import("os").attr("fspath")(path).cast<std::string>();
}

Eigen::Vector3d scale_of(const py::object& scale) {
  Array a = as_array(scale, "scale");
  if (a.ndim() == 0 || (a.ndim() == 1 && a.shape(0) == 1)) return Eigen::Vector3d::Constant(a.data()[0]);
  if (a.ndim() == 1 && a.shape(0) == 3) return Eigen::Vector3d(a.data()[0], a.data()[1], a.data()[2]);
  throw py::value_error("scale: expected a number or 3 numbers (per axis), got shape " + shape_of(a));
}

Eigen::Vector3d vector3(const py::object& obj, const char* name) {
  const Array a = as_array(obj, name);
  if (a.ndim() != 1 || a.shape(0) != 3) throw py::value_error(std::string(name) + ": expected shape (3,), got " + shape_of(a));
  return Eigen::Vector3d(a.data()[0], a.data()[1], a.data()[2]);
}

Report report_of(const std::string& report) {
  if (report == "first") return Report::First;
  if (report == "all") return Report::All;
  throw py::value_error("report: expected 'first' or 'all', got '" + report + "'");
}

CheckRequest request_of(double margin, const std::optional<std::string>& mount, const std::string& report,
                        bool exact) {
  CheckRequest r;
  r.margin = margin;
  r.mount = mount.value_or("");
  r.report = report_of(report);
  r.exact_min_distance = exact;
  return r;
}

NamedPair named(const Scene& scene, const Robot& robot, const CollisionPair& p) {
  auto [a, b] = pair_names(scene, robot, p);
  return NamedPair{a, b, p.distance, p.other_link >= 0};
}

}  // namespace

void bind_collision(py::module_& m) {
  py::class_<NamedPair>(m, "CollisionPair", "Two bodies closer than the margin: names and signed distance (m).")
      .def_readonly("a", &NamedPair::a, "The robot link.")
      .def_readonly("b", &NamedPair::b, "The other robot link (self collision) or the scene object.")
      .def_readonly("distance", &NamedPair::distance,
                    "Signed distance in metres: <= 0 touching or penetrating (0 for a crossed mesh surface).")
      .def_readonly("self_collision", &NamedPair::self_collision)
      .def("__iter__", [](const NamedPair& p) { return py::iter(py::make_tuple(p.a, p.b, p.distance)); })
      .def("__repr__", [](const NamedPair& p) {
        return "CollisionPair('" + p.a + "', '" + p.b + "', distance=" + std::to_string(p.distance) + ")";
      });

  py::class_<PyCheckResult>(m, "CheckResult", "Result of Scene.check.")
      .def_readonly("ok", &PyCheckResult::ok, "True when nothing is within the margin.")
      .def_readonly("pairs", &PyCheckResult::pairs, "Offending pairs (the first one, or all with report='all').")
      .def_readonly("min_distance", &PyCheckResult::min_distance,
                    "Smallest distance found: exact with exact=True, else the smallest offending distance or inf.")
      .def_readonly("nearest", &PyCheckResult::nearest, "The pair of min_distance, or None.")
      .def("__bool__", [](const PyCheckResult& r) { return r.ok; })
      .def("__repr__", [](const PyCheckResult& r) {
        return std::string("<CheckResult ok=") + (r.ok ? "True" : "False") + " pairs=" +
               std::to_string(r.pairs.size()) + " min_distance=" + std::to_string(r.min_distance) + ">";
      });

  m.def(
      "load_mesh",
      [](const py::object& path, const py::object& scale) {
        // GIL released, Ctrl-C working (abandonable.hpp): a large file takes many seconds.
        const TriangleMesh mesh = run_abandonable<TriangleMesh>(
            [file = fspath(path), sc = scale_of(scale)] { return load_mesh(file, sc); });
        py::array_t<double> V({py::ssize_t(mesh.vertices.size()), py::ssize_t(3)});
        py::array_t<int> F({py::ssize_t(mesh.triangles.size()), py::ssize_t(3)});
        for (size_t i = 0; i < mesh.vertices.size(); ++i)
          for (int k = 0; k < 3; ++k) V.mutable_at(i, k) = mesh.vertices[i][k];
        for (size_t i = 0; i < mesh.triangles.size(); ++i)
          for (int k = 0; k < 3; ++k) F.mutable_at(i, k) = mesh.triangles[i][k];
        return py::make_tuple(V, F, mesh.closed);
      },
      py::arg("path"), py::arg("scale") = 1.0, R"doc(
Load a CAD mesh file the way Scene.add_mesh does (assimp).

Returns
-------
vertices : ndarray, shape (V, 3), metres
triangles : ndarray of int, shape (T, 3)
closed : bool
    Every edge is shared by two triangles (the mesh bounds a volume).

Raises
------
ValueError
    Missing, unreadable, unsupported or corrupt file, or no triangles.
)doc");

  py::class_<SceneHandle>(m, "Scene", R"doc(
The robot's environment: named CAD meshes and primitives, each placed in the world
(metres, z up). Build it once; check any number of joint configurations and base
placements against it (meshes are loaded and their hierarchies built once).

Collisions are checked with a margin (default 0.01 m, docs/feasibility.md) between every body
of the robot (links, torch, camera) and the scene, and between the robot's own bodies,
except the allowed pairs: adjacent links (links joined by fixed joints are one body), the
base against the object named by ``mount``, and the nozzle against ``workpiece`` objects.
)doc")
      .def(py::init<>())
      .def(
          "add_mesh",
          [](SceneHandle& s, const std::string& name, const py::object& path, const ArrayLike& pose,
             const ArrayLike& scale, bool workpiece) {
            s.require_idle("Scene.add_mesh");
            s.add_mesh(name, fspath(path), pose_or_identity(pose, "pose"), scale_of(scale), workpiece);
          },
          py::arg("name"), py::arg("path"), py::arg("pose") = py::none(), py::arg("scale") = 1.0,
          py::kw_only(), py::arg("workpiece") = true, R"doc(
Add a mesh file (STL ASCII/binary, OBJ, PLY, glTF/GLB, Collada, ...) loaded with assimp.

Parameters
----------
name : str
    Unique name of the object (reported in collision pairs).
path : str or os.PathLike
pose : array_like, shape (4, 4), optional
    Placement of the file's frame in the world; default the identity.
scale : float or array_like, shape (3,)
    Multiplies the coordinates (e.g. 0.001 for an STL in millimetres). Collada files
    already carry their unit (``<unit meter=>``) and up axis, which are applied first.
workpiece : bool
    A part being welded, which the nozzle may touch (default True). Set False for
    fixtures and obstacles.

Raises
------
ValueError
    Missing, unreadable, unsupported or corrupt file, no triangles, duplicate name.
)doc")
      .def(
          "add_box",
          [](SceneHandle& s, const std::string& name, const ArrayLike& size, const ArrayLike& pose,
             bool workpiece) {
            s.require_idle("Scene.add_box");
            s.scene.add_box(name, vector3(size, "size"), to_pose(pose, "pose"), workpiece);
          },
          py::arg("name"), py::arg("size"), py::arg("pose"), py::kw_only(), py::arg("workpiece") = true,
          "Add a box of edge lengths ``size`` (3,), centred at ``pose`` (4, 4) (a slab makes a floor or plate).")
      .def(
          "add_cylinder",
          [](SceneHandle& s, const std::string& name, double radius, double length, const ArrayLike& pose,
             bool workpiece) {
            s.require_idle("Scene.add_cylinder");
            s.scene.add_cylinder(name, radius, length, to_pose(pose, "pose"), workpiece);
          },
          py::arg("name"), py::arg("radius"), py::arg("length"), py::arg("pose"), py::kw_only(),
          py::arg("workpiece") = true, "Add a solid cylinder along the local z axis of ``pose``, centred on it.")
      .def(
          "add_sphere",
          [](SceneHandle& s, const std::string& name, double radius, const ArrayLike& pose, bool workpiece) {
            s.require_idle("Scene.add_sphere");
            s.scene.add_sphere(name, radius, to_pose(pose, "pose"), workpiece);
          },
          py::arg("name"), py::arg("radius"), py::arg("pose"), py::kw_only(), py::arg("workpiece") = true,
          "Add a sphere centred at ``pose``.")
      .def_property_readonly(
          "object_names",
          [](const SceneHandle& s) {
            std::vector<std::string> names;
            for (const auto& o : s.scene.objects()) names.push_back(o.name);
            return names;
          },
          "Names of the objects, in the order they were added.")
      .def("__len__", [](const SceneHandle& s) { return s.scene.objects().size(); })
      .def("__contains__", [](const SceneHandle& s, const std::string& n) { return s.scene.object_index(n) >= 0; })
      .def(
          "check",
          [](SceneHandle& s, RobotHandle& robot, const ArrayLike& q_in, const ArrayLike& base_pose, double margin,
             const std::optional<std::string>& mount, const std::string& report, bool exact) {
            const Array q = as_array(q_in, "q");
            if (check_joints(q, "q") != -1)
              throw py::value_error("q: expected shape (6,), got " + shape_of(q) + " (use check_batch for (N, 6))");
            const CheckRequest request = request_of(margin, mount, report, exact);
            const Pose base = pose_or_identity(base_pose, "base_pose");
            const RobotCollisionModel& model = s.model_for(robot.model);
            CollisionData data(*robot.model, model);
            CheckResult r;
            check(s.scene, *robot.model, model, data, row(q, -1), base, request, r);
            PyCheckResult out;
            out.ok = r.ok;
            out.min_distance = r.min_distance;
            for (const auto& p : r.pairs) out.pairs.push_back(named(s.scene, *robot.model, p));
            if (r.nearest.link >= 0) out.nearest = named(s.scene, *robot.model, r.nearest);
            return out;
          },
          py::arg("robot"), py::arg("q"), py::arg("base_pose") = py::none(), py::arg("margin") = 0.01,
          py::kw_only(), py::arg("mount") = py::none(), py::arg("report") = "first", py::arg("exact") = false,
          R"doc(
Is any body of the robot within ``margin`` of the scene or of another of its bodies?

Parameters
----------
robot : Robot
q : array_like, shape (6,)
    Joint angles in radians.
base_pose : array_like, shape (4, 4), optional
    The base placement in the world; default the identity.
margin : float
    Metres (docs/feasibility.md: 0.01). A pair closer than this is a collision.
mount : str, optional
    The scene object the base is mounted on: the base may touch it.
report : {'first', 'all'}
    Stop at the first offending pair, or list all of them.
exact : bool
    Also compute the exact minimum distance over every checked pair (``min_distance``
    and ``nearest``), at a higher cost.

Returns
-------
CheckResult
    ``ok``, ``pairs`` (CollisionPair: ``a``, ``b``, ``distance``), ``min_distance``,
    ``nearest``.
)doc")
      .def(
          "check_batch",
          [](SceneHandle& s, RobotHandle& robot, const ArrayLike& q_in, const ArrayLike& base_pose, double margin,
             const std::optional<std::string>& mount) {
            const Array q = as_array(q_in, "q");
            const py::ssize_t n = check_joints(q, "q");
            if (n < 0) throw py::value_error("q: expected shape (N, 6), got " + shape_of(q));
            check_rows(q, n, "q");
            // One base for all rows, or one per row.
            std::vector<Pose> bases;
            if (base_pose.is_none()) {
              bases.push_back(Pose::Identity());
            } else {
              const Array b = as_array(base_pose, "base_pose");
              if (b.ndim() == 3) {
                if (b.shape(0) != n)
                  throw py::value_error("base_pose: expected shape (4, 4) or (N, 4, 4) with N = " + std::to_string(n) +
                                        ", got " + shape_of(b));
                bases = to_poses(b, "base_pose");
              } else {
                bases.push_back(to_pose(b, "base_pose"));
              }
            }
            const CheckRequest request = request_of(margin, mount, "first", false);
            require_request(request);
            if (!request.mount.empty() && s.scene.object_index(request.mount) < 0)
              throw py::value_error("mount: the scene has no object named '" + request.mount + "'");
            const RobotCollisionModel& model = s.model_for(robot.model);
            py::array_t<bool> out(n);
            bool* o = out.mutable_data();
            const SceneInUse in_use(&s);
            run_released(
                [&](StopFlag stop) {
                  CollisionData data(*robot.model, model);
                  CheckResult r;
                  for (py::ssize_t i = 0; i < n; ++i) {
                    if ((i & 63) == 0) poll_stop(stop);
                    check(s.scene, *robot.model, model, data, row(q, i), bases[bases.size() == 1 ? 0 : i], request,
                          r);
                    o[i] = r.ok;
                  }
                },
                n >= kLongCallRows / 16);  // a collision query costs ~16 FK calls
            return out;
          },
          py::arg("robot"), py::arg("q"), py::arg("base_pose") = py::none(), py::arg("margin") = 0.01,
          py::kw_only(), py::arg("mount") = py::none(), R"doc(
Scene.check for many configurations, with the GIL released.

Parameters
----------
robot : Robot
q : array_like, shape (N, 6)
base_pose : array_like, shape (4, 4) or (N, 4, 4), optional
    One base placement for every row, or one per row.
margin : float
mount : str, optional

Returns
-------
ndarray of bool, shape (N,)
    True where nothing is within the margin.
)doc")
      .def("__repr__", [](const SceneHandle& s) {
        return "<weldcpp.Scene with " + std::to_string(s.scene.objects().size()) + " objects>";
      });
}

}  // namespace weldcpp::bindings
