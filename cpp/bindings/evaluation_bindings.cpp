// Python binding of the feasibility engine: one call per (robot, scene, base, path).
#include <pybind11/stl.h>

#include <algorithm>
#include <limits>
#include <optional>
#include <unordered_map>

#include "arrays.hpp"
#include "released.hpp"
#include "robot_handle.hpp"
#include "scene_handle.hpp"
#include "weldcpp/evaluation/evaluation.hpp"

namespace weldcpp::bindings {

namespace {

// (n, 6) rows, copied in one go: a std::vector<Vector6d> is n * 6 contiguous doubles.
static_assert(sizeof(Vector6d) == kDof * sizeof(double), "Vector6d is six packed doubles");
py::array_t<double> rows_of(const std::vector<Vector6d>& v) {
  return py::array_t<double>({py::ssize_t(v.size()), py::ssize_t(kDof)}, v.empty() ? nullptr : v.data()->data());
}

// (n, 6) rows of NaN: what the engine did not compute (PostureTrack::tau_dyn left empty).
py::array_t<double> nan_rows(py::ssize_t n) {
  py::array_t<double> a({n, py::ssize_t(kDof)});
  std::fill_n(a.mutable_data(), n * kDof, std::numeric_limits<double>::quiet_NaN());
  return a;
}

// The names of a pair's two sides as Python strings, each made once per evaluation (a
// placement sweep converts thousands of colliding samples: issue 12).
class PairNames {
 public:
  PairNames(const Scene* scene, const Robot& robot) : scene_(scene), robot_(robot) {}
  std::pair<py::object, py::object> of(const CollisionPair& pair) {
    if (pair.link < 0 || !scene_) return {py::none(), py::none()};
    const int other = pair.other_link >= 0 ? pair.other_link : kObjects + pair.object;
    auto a = cache_.find(pair.link), b = cache_.find(other);
    if (a == cache_.end() || b == cache_.end()) {  // pair_names makes std::strings: only on a miss
      auto [name_a, name_b] = pair_names(*scene_, robot_, pair);
      cache_.emplace(pair.link, py::str(name_a));
      b = cache_.emplace(other, py::str(name_b)).first;
      a = cache_.find(pair.link);  // (an emplace may rehash: earlier iterators are stale)
    }
    return {a->second, b->second};
  }

 private:
  static constexpr int kObjects = 1 << 20;  // keys of scene objects, after the links'

  const Scene* scene_;
  const Robot& robot_;
  std::unordered_map<int, py::object> cache_;
};

py::dict to_dict(const PostureTrack& t, PairNames& names, const IkSolver& ik) {
  const py::ssize_t n = py::ssize_t(t.verdicts.size());
  py::array_t<std::uint8_t> rules(n);
  py::array_t<std::int8_t> speed_joint(n), torque_joint(n), family(n), limit_joint(n);
  py::array_t<double> pair_distance(n);
  py::array_t<bool> cuspidal(n);
  bool* cusp = cuspidal.mutable_data();
  py::list pair_a(n), pair_b(n);
  std::uint8_t* rule_bits = rules.mutable_data();
  std::int8_t *speed = speed_joint.mutable_data(), *torque = torque_joint.mutable_data(), *fam = family.mutable_data(),
              *limit = limit_joint.mutable_data();
  double* distance = pair_distance.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i) {
    const SampleVerdict& v = t.verdicts[size_t(i)];
    rule_bits[i] = v.rules;
    speed[i] = v.speed_joint;
    torque[i] = v.torque_joint;
    fam[i] = v.family;
    limit[i] = v.limit_joint;
    cusp[i] = v.cuspidal;
    distance[i] = v.pair.link >= 0 ? v.pair.distance : std::nan("");
    auto [a, b] = names.of(v.pair);
    pair_a[size_t(i)] = a;
    pair_b[size_t(i)] = b;
  }
  py::dict d;
  d["label"] = ik.posture_name(t.start_label);
  d["q"] = rows_of(t.q);
  d["qd"] = rows_of(t.qd);
  d["tau"] = rows_of(t.tau);
  d["qdd"] = rows_of(t.qdd);
  d["tau_dyn"] = t.tau_dyn.empty() ? nan_rows(n) : rows_of(t.tau_dyn);  // empty: not computed
  d["spin"] = t.spin.empty() ? py::object(py::none()) : py::object(py::array_t<double>(py::ssize_t(t.spin.size()), t.spin.data()));
  d["rules"] = rules;
  d["speed_joint"] = speed_joint;
  d["torque_joint"] = torque_joint;
  d["family"] = family;
  d["limit_joint"] = limit_joint;
  d["cuspidal"] = cuspidal;
  d["pair_a"] = pair_a;
  d["pair_b"] = pair_b;
  d["pair_distance"] = pair_distance;
  d["feasible_fraction"] = t.feasible_fraction;
  d["interval"] = t.interval_begin < 0 ? py::object(py::none()) : py::object(py::make_tuple(t.interval_begin, t.interval_end));
  d["qd_mean_pct"] = t.qd_mean_pct;
  d["tau_mean_pct"] = t.tau_mean_pct;
  d["qd_max_pct"] = t.qd_max_pct;
  d["qd_max_joint"] = t.qd_max_joint;
  d["tau_max_pct"] = t.tau_max_pct;
  d["tau_max_joint"] = t.tau_max_joint;
  d["tau_dyn_mean_pct"] = t.tau_dyn_mean_pct;
  d["tau_dyn_max_pct"] = t.tau_dyn_max_pct;
  d["tau_dyn_max_joint"] = t.tau_dyn_max_joint;
  d["tau_diff_max_nm"] = t.tau_diff_max_nm;
  d["tau_diff_max_pct"] = t.tau_diff_max_pct;
  d["tau_diff_max_joint"] = t.tau_diff_max_joint;
  return d;
}

}  // namespace

// Paths shorter than this run on the calling thread (run_released): at most a few
// milliseconds even with the free spin, before a Ctrl-C could matter.
constexpr size_t kShortPathSamples = 8;

void bind_evaluation(py::module_& m) {
  py::dict rules;  // in the order failures are named: rule 0 (joint limits), then rules 1-5
  rules["joint limit"] = int(kRuleLimit);
  rules["reach"] = int(kRuleReach);
  rules["collision"] = int(kRuleCollision);
  rules["singularity"] = int(kRuleSingular);
  rules["speed"] = int(kRuleSpeed);
  rules["torque"] = int(kRuleTorque);
  m.attr("RULES") = rules;

  m.def(
      "evaluate_path",
      [](RobotHandle& robot, const ArrayLike& poses, const ArrayLike& times_in, const ArrayLike& base_pose,
         SceneHandle* scene,
         const std::optional<std::string>& mount, double margin, double singularity_margin_deg, bool free_spin,
         double spin_step_deg, const std::string& spin_objective, bool all_rules, bool whole_seam, double jump_tol_deg,
         long long threads, const std::string& torque_model, bool reference_collisions, bool verdicts_only) {
        // The validation layer (weldcpp/io/validate.hpp): every argument is checked here or at
        // the start of evaluate_path, before the GIL is released and any thread starts.
        const std::vector<Pose> path = to_poses(as_array(poses, "poses"), "poses");
        const Array times = as_array(times_in, "times");
        if (times.ndim() != 1) throw py::value_error("times: expected shape (N,), got " + shape_of(times));
        const std::vector<double> t(times.data(), times.data() + times.shape(0));
        const Pose base = to_pose(base_pose, "base_pose");
        EvaluationRequest request;
        request.collision.margin = margin;
        request.collision.mount = mount.value_or("");
        request.collision.reference = reference_collisions;
        request.singularity_margin_deg = singularity_margin_deg;
        request.spin_step_deg = spin_step_deg;
        if (spin_objective == "longest_run")
          request.spin_objective = SpinObjective::kLongestRun;
        else if (spin_objective == "lowest_speed_ratio")
          request.spin_objective = SpinObjective::kLowestSpeedRatio;
        else
          throw py::value_error("spin_objective: expected 'longest_run' or 'lowest_speed_ratio', got '" +
                                spin_objective + "'");
        if (torque_model == "static")
          request.torque_model = TorqueModel::kStatic;
        else if (torque_model == "dynamic")
          request.torque_model = TorqueModel::kDynamic;
        else
          throw py::value_error("torque_model: expected 'static' or 'dynamic', got '" + torque_model + "'");
        request.all_rules = all_rules;
        request.whole_seam = whole_seam;
        request.verdicts_only = verdicts_only;
        request.jump_tol_rad = jump_tol_deg * M_PI / 180.0;
        request.check_collisions = scene != nullptr;
        // issue 30: a mount names an object of the scene; without a scene there is none to name,
        // and a mount given then was ignored without a word.
        if (scene == nullptr && mount && !mount->empty())
          throw py::value_error("mount: '" + *mount + "' names a scene object, but no scene was given");
        // A signed count, so that -1 is this ValueError rather than pybind11's TypeError
        // quoting the whole signature (issue 16, audit gap 8).
        if (threads < 0 || threads > static_cast<long long>(kMaxThreads))
          throw py::value_error("threads: expected a count in [0, " + std::to_string(kMaxThreads) +
                                "] (0: one per core), got " + std::to_string(threads));
        request.threads = static_cast<unsigned>(threads);
        require_request(request);
        require_path(path, t);
        if (free_spin) require_free_spin_size(path.size(), spin_step_deg);
        if (scene && !request.collision.mount.empty() && scene->scene.object_index(request.collision.mount) < 0)
          throw py::value_error("mount: no scene object named '" + request.collision.mount + "'");
        const IkSolver& ik = robot.ik();
        const RobotCollisionModel* model = scene ? &scene->model_for(robot.model) : nullptr;
        const EvaluationContext ctx{*robot.model, ik, scene ? &scene->scene : nullptr, model};
        std::vector<PostureTrack> tracks;
        const SceneInUse in_use(scene);
        run_released(
            [&](StopFlag stop) {
              request.stop = stop;
              tracks = free_spin ? evaluate_path_free_spin(ctx, path, t, base, request)
                                 : evaluate_path(ctx, path, t, base, request);
            },
            // A path of a few samples (weldcpp.evaluation.starts_feasible asks one) is over in
            // well under a millisecond, less than a thread start costs on a loaded machine.
            /*long_call=*/path.size() >= kShortPathSamples);
        py::list out;
        PairNames names(ctx.scene, *robot.model);
        for (const auto& tr : tracks) out.append(to_dict(tr, names, ctx.ik));
        return out;
      },
      py::arg("robot"), py::arg("poses"), py::arg("times"), py::arg("base_pose"), py::arg("scene") = py::none(),
      py::kw_only(), py::arg("mount") = py::none(), py::arg("margin") = 0.01, py::arg("singularity_margin_deg") = 6.0,
      py::arg("free_spin") = false, py::arg("spin_step_deg") = 10.0,
      py::arg("spin_objective") = "longest_run", py::arg("all_rules") = true, py::arg("whole_seam") = false,
      py::arg("jump_tol_deg") = 10.0, py::arg("threads") = 0, py::arg("torque_model") = "static",
      py::arg("reference_collisions") = false, py::arg("verdicts_only") = false, R"doc(
Track every IK posture of the first pose along a sampled path and check each sample
(docs/feasibility.md: rule 0, joint position limits; then reach, collision,
singularity, joint speed, torque).

Parameters
----------
robot : Robot
poses : array_like, shape (N, 4, 4)
    World poses of the robot's tool frame along the path.
times : array_like, shape (N,)
    Strictly increasing times in seconds.
base_pose : array_like, shape (4, 4)
    The base placement in the world.
scene : Scene, optional
    The collision scene; without it collisions are not checked.
mount : str, optional
    The scene object the base is mounted on (allowed to touch the base).
margin, singularity_margin_deg : float
    docs/feasibility.md: 0.01 m and 6 degrees.
free_spin : bool
    Choose the spin about the wire per sample (camera not kept): candidates every
    spin_step_deg plus the exact front and behind spins.
spin_objective : {"longest_run", "lowest_speed_ratio"}
    What the free spin optimises after the longest run: the least joint motion with
    every rule kept (speed included), or, for criterion 3, the lowest peak joint speed
    ratio with rules 0, 1, 2, 3 and 5 kept (speed is not a failure there).
all_rules : bool
    Check every rule at every sample (else skip collision where a cheaper rule failed).
whole_seam : bool
    Screening for a search: postures (and free-spin runs) start at the first sample and
    each is checked up to its first failure of rules 0, 1, 2, 3 or 5; later samples are left
    unchecked (flagged reach, q NaN). Only "does a posture weld the whole seam" is exact.
jump_tol_deg : float
    A tracked joint moving more than this between two samples is a branch change.
threads : int
    Threads for the postures (0: one per core; 1 inside parallel processes).
torque_model : {"static", "dynamic"}
    The torques rule 5 checks: the static holding torques (the paper's rule, the
    default) or the dynamic ones along the path (inverse dynamics with the tracked
    speeds and accelerations). Both are computed and reported either way.
reference_collisions : bool
    Tests only: the plain margin check, every pair queried by FCL's distance with no
    shortcut (the fast path's bounds are checked against it), and the free spin's plain
    search, every state's holding torques by KDL's RNE. Slow.
verdicts_only : bool
    Verdicts and the ranking's figures only (placement sweeps): a collision's pair may be
    reported with an upper bound of its distance, tau is computed only where rules 0-3
    hold (NaN, rule 5 unflagged elsewhere, unless nothing is feasible), and tau_dyn is
    NaN (its figures 0) unless torque_model is "dynamic". Feasibility, intervals, qd,
    the figures and the first failing rule of each sample that is judged are unchanged.

Returns
-------
list of dict
    One per starting posture: label, q, qd, qdd (accelerations, central second
    differences), tau (static), tau_dyn (dynamic) (N, 6), spin (N,) or None, rules (N,)
    bit flags (RULES), speed_joint, torque_joint, family, limit_joint (N,; -1 where that
    rule holds; limit_joint: the joint furthest outside its position limits), cuspidal (N,)
    bool (a branch change, rule reach, of a general-solver arm away from every singular
    family; never for the closed-form families), pair_a, pair_b,
    pair_distance, feasible_fraction, interval (first, last) or None, and the figures
    qd_mean_pct, tau_mean_pct, qd_max_pct, qd_max_joint, tau_max_pct, tau_max_joint,
    tau_dyn_mean_pct, tau_dyn_max_pct, tau_dyn_max_joint, and the largest
    |tau_dyn - tau|: tau_diff_max_nm (N·m), tau_diff_max_pct (% of the joint's limit)
    and tau_diff_max_joint (the joint of the % maximum), over the same samples.
)doc");
}

}  // namespace weldcpp::bindings
