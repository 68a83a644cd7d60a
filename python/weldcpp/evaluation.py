"""Evaluate a seam of a case: every posture tracked along the torch path by the C++ engine
(weldcpp._core.evaluate_path), then the case's criterion (spec/welding.md) and the best
posture. The closest welding parameters that work: weldcpp.closest."""

from __future__ import annotations

import math
import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from functools import cache, cmp_to_key

import numpy as np

from . import _core, robots
from .cases import Case, bundled, load_case
from .path import Path as TorchPath

# spec/robots.md's rule 0 (joint position limits) and spec/welding.md's rules 1-5, in the
# order a first failure is reported.
RULES = ("joint limit", "reach", "collision", "singularity", "speed", "torque")
RULE_BITS = {name: _core.RULES[name] for name in RULES}
# "jacobian": a general arm's one family (the scaled Jacobian's smallest singular value, spec/robots.md).
FAMILIES = ("shoulder", "elbow", "wrist", "jacobian")
# Two postures reach "a similar result" when their criterion values are within 5 % of
# each other (the paper counts postures with similar results without a number).
SIMILAR_REL = 0.05
# spec/welding.md criterion 3: a 20 % margin on the joint speed limits.
SPEED_MARGIN = 0.8


@dataclass(frozen=True)
class Failure:
    """Where and why a posture fails: the rule, what it concerns (a joint, a singular family
    or a pair of bodies), the sample and its arc length (m). See _first_failure."""

    rule: str
    what: str
    sample: int
    s: float

    def __str__(self) -> str:
        return f"{self.rule} ({self.what}) at s = {self.s:.3f} m"


@dataclass
class PostureResult:
    """One posture followed along the seam (see weldcpp._core.evaluate_path)."""

    label: str
    q: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    spin: np.ndarray | None
    rules: np.ndarray
    feasible_fraction: float
    interval: tuple[int, int] | None
    qd_mean_pct: float
    tau_mean_pct: float
    qd_max_pct: float
    qd_max_joint: int
    tau_max_pct: float
    tau_max_joint: int
    first_failure: Failure | None
    criterion_value: float = 0.0
    extra: dict = field(default_factory=dict)
    # issue 15: the joint accelerations (central second differences of q over the path's
    # times), the dynamic torques (robot.inverse_dynamics at q, qd, qdd), their figures over
    # the same interval as the static ones, and the largest |tau_dyn - tau| over joints and
    # samples, in N·m and in % of the joint's limit (tau_diff_max_joint: the % one's joint).
    qdd: np.ndarray | None = None
    tau_dyn: np.ndarray | None = None
    tau_dyn_mean_pct: float = 0.0
    tau_dyn_max_pct: float = 0.0
    tau_dyn_max_joint: int = -1
    tau_diff_max_nm: float = 0.0
    tau_diff_max_pct: float = 0.0
    tau_diff_max_joint: int = -1
    # The engine's per-sample details (weldcpp._core.evaluate_path): speed_joint,
    # torque_joint, family, limit_joint, cuspidal (N,) and pair_a, pair_b (lists, None where
    # no collision); the viewer reads them to name a sample's failure without recomputing it.
    per_sample: dict = field(default_factory=dict)

    @property
    def feasible(self) -> bool:
        """Every sample of the seam is feasible."""
        return self.feasible_fraction == 1.0

    @property
    def feasible_mask(self) -> np.ndarray:
        return self.rules == 0

    def failing(self, rule: str) -> np.ndarray:
        """(N,) True where ``rule`` fails."""
        return (self.rules & RULE_BITS[rule]) != 0


@dataclass
class Criterion:
    """A case's criterion for one (robot, base, seam, camera): the best posture's value and
    how many postures come within SIMILAR_REL of it."""

    name: str
    value: float
    unit: str
    similar: int
    details: dict = field(default_factory=dict)


@dataclass
class EvaluationResult:
    case: str
    robot: str
    base: str
    seam: str
    camera: str
    path: TorchPath
    postures: list[PostureResult]
    criterion: Criterion
    best: PostureResult | None

    def _repr_html_(self) -> str:
        # A notebook shows the postures' verdicts and first failures (weldcpp.notebook).
        from .notebook import result_html

        return result_html(self)


def _longest_run(ok: np.ndarray) -> tuple[int, int] | None:
    """The first longest run of True in ``ok``, as (first, last) sample indices. Vectorised
    (issue 11: a Python loop over the samples of every posture of every screen of the
    closest-parameter search); tests/test_evaluation_api.py checks it against a loop."""
    edges = np.diff(np.concatenate(([0], np.asarray(ok, dtype=np.int8), [0])))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    if not starts.size:
        return None
    k = int(np.argmax(ends - starts))  # the first of the longest
    return int(starts[k]), int(ends[k])


def _first_failure(d: dict, s: np.ndarray, ignore: int = 0) -> Failure | None:
    """The failure that limits the posture: the one that ends its longest feasible
    interval (or, when the interval reaches the end of the seam, the one just before it
    starts); without any feasible sample, the first sample's. Rules in ``ignore`` (bits)
    are no failure: criterion 3 rescales the speed (spec/welding.md), so there the
    interval and the failure are those of the other rules."""
    rules = d["rules"] & ~np.uint8(ignore)
    bad = np.flatnonzero(rules)
    if len(bad) == 0:
        return None
    interval = d["interval"] if not ignore else _longest_run(rules == 0)
    if interval is None:
        i = int(bad[0])
    else:
        i0, i1 = interval
        i = i1 + 1 if i1 + 1 < len(s) else i0 - 1
    rule = first_rule(int(rules[i]))
    return Failure(rule, failure_what(rule, d, d["q"], i), i, float(s[i]))


def first_rule(bits: int) -> str | None:
    """The first rule of RULES whose bit is set in ``bits`` (None: feasible)."""
    return next((r for r in RULES if bits & RULE_BITS[r]), None)


def failure_what(rule: str, d: dict, q: np.ndarray, i: int) -> str:
    """What a failure of ``rule`` at sample ``i`` concerns, from the engine's per-sample
    details ``d`` (PostureResult.per_sample or a track dict) and the tracked angles ``q``:
    the joint ("joint 2", 1-based) for the joint limit, speed and torque rules, the pair of
    bodies for a collision, the singular family, and for reach "cuspidal" (the tracked
    solution of an arm of the general solver jumped with the previous sample clear of every
    singular family: a cuspidal change, spec/robots.md), "unreachable" (no IK solution
    there) or "branch change" (any other jump; every jump of the two closed-form families,
    which are not cuspidal)."""
    if rule == "collision":
        return f"{d['pair_a'][i]} - {d['pair_b'][i]}"
    if rule == "singularity":
        return FAMILIES[int(d["family"][i])]
    if rule in _JOINT_OF:
        return f"joint {int(d[_JOINT_OF[rule]][i]) + 1}"
    if d["cuspidal"][i]:
        return "cuspidal"
    return "unreachable" if not np.isfinite(q[i]).all() else "branch change"


_JOINT_OF = {"joint limit": "limit_joint", "speed": "speed_joint", "torque": "torque_joint"}


def _posture(d: dict, s: np.ndarray, ignore: int = 0) -> PostureResult:
    return PostureResult(
        label=d["label"], q=d["q"], qd=d["qd"], tau=d["tau"], spin=d["spin"], rules=d["rules"],
        feasible_fraction=d["feasible_fraction"], interval=d["interval"], qd_mean_pct=d["qd_mean_pct"],
        tau_mean_pct=d["tau_mean_pct"], qd_max_pct=d["qd_max_pct"], qd_max_joint=d["qd_max_joint"],
        tau_max_pct=d["tau_max_pct"], tau_max_joint=d["tau_max_joint"],
        first_failure=_first_failure(d, s, ignore), qdd=d["qdd"], tau_dyn=d["tau_dyn"],
        per_sample={k: d[k] for k in _PER_SAMPLE}, **{k: d[k] for k in _DYNAMIC_FIGURES})


_DYNAMIC_FIGURES = ("tau_dyn_mean_pct", "tau_dyn_max_pct", "tau_dyn_max_joint", "tau_diff_max_nm", "tau_diff_max_pct",
                    "tau_diff_max_joint")
TORQUE_MODELS = ("static", "dynamic")
_PER_SAMPLE = ("speed_joint", "torque_joint", "family", "limit_joint", "cuspidal", "pair_a", "pair_b")


# --- criteria (spec/welding.md "Criteria of the application cases") -------------------

def _rise(p: PostureResult, path: TorchPath, axis: int, lengths: float) -> float:
    """[coordinate(t)] over the longest feasible interval, in units of `lengths` (the weld
    tip's world coordinate at both ends goes into p.extra)."""
    if p.interval is None:
        return 0.0
    x = path.poses[:, axis, 3]
    i0, i1 = p.interval
    name = "xyz"[axis]
    p.extra.update({f"{name}_start_m": float(x[i0]), f"{name}_end_m": float(x[i1])})
    return float((x[i1] - x[i0]) / lengths)


def _height(p: PostureResult, path: TorchPath, robot) -> float:
    return _rise(p, path, 2, robot.l_arm)  # criterion 1: h = [z(t)] / L_arm


def _length(p: PostureResult, path: TorchPath, robot) -> float:
    return _rise(p, path, 1, 2 * robot.l_arm)  # criterion 2: d = [y(t)] / (2 L_arm)


def _speed(p: PostureResult, path: TorchPath, robot) -> float:
    """v_max = v * 0.8 / max_i(qd_i / qd_i_max) over the whole seam, for a posture that
    keeps every other rule on every sample (joint speeds scale with travel speed)."""
    others = p.rules & ~np.uint8(RULE_BITS["speed"])
    if others.any():
        return 0.0
    ratio = float(np.max(np.abs(p.qd) / robot.speed_limits))
    v = path.params.speed_cm_min
    p.extra.update(max_speed_ratio=ratio)
    return v * SPEED_MARGIN / ratio if ratio > 0 else math.inf


def _whole_seam(p: PostureResult, path: TorchPath, robot) -> float:
    return 1.0 if p.feasible else 0.0


_CRITERIA = {  # case file criterion name -> (per-posture value, unit)
    "max_weldable_height": (_height, "h (L_arm)"),
    "max_weldable_length": (_length, "d (2 L_arm)"),
    "max_cartesian_speed": (_speed, "cm/min"),
    "feasible_quarters": (_whole_seam, "feasible"),
    "postures_per_seam": (_whole_seam, "feasible"),
}


def criterion_unit(name: str) -> str:
    """The unit a criterion's value is in (the study's and the placement sweeps' tables)."""
    return _CRITERIA[name][1]


def _interval_length(p: PostureResult) -> int:
    return 0 if p.interval is None else p.interval[1] - p.interval[0] + 1


# The ranking's numbers are equal within a relative 1e-9: two postures that a mirror
# symmetry of the arm makes equal (S+E-W+ and S-E+W+ on a seam in the arm's plane) differ
# by float noise of 1e-12, and a tie broken by that noise flips with any change that moves
# a float (a mesh in single precision, another IK). Equal within that, the label decides.
# (Not a rounding of the numbers: one on either side of a rounding boundary would still
# part them.)
RANK_REL_TOL = 1e-9


def _rank_fields(p: PostureResult) -> tuple:
    # spec/welding.md "Posture ranking": maximise the criterion; where it ties (a seam that
    # no posture completes scores 0 for criteria 3-5), the highest feasible fraction, then
    # the longest feasible interval; then minimise torques and speeds.
    return (-p.criterion_value, -p.feasible_fraction, -_interval_length(p), p.tau_mean_pct, p.qd_mean_pct)


def _rank_compare(a: PostureResult, b: PostureResult) -> int:
    for x, y in zip(_rank_fields(a), _rank_fields(b)):
        if abs(x - y) > RANK_REL_TOL * max(1.0, abs(x), abs(y)):
            return -1 if x < y else 1
    return (a.label > b.label) - (a.label < b.label)


# The key of min() and sorted() that ranks postures best first.
rank_key = cmp_to_key(_rank_compare)


def _score(name: str, postures: list[PostureResult], path: TorchPath, robot) -> None:
    """Each posture's criterion value (p.criterion_value)."""
    if name not in _CRITERIA:
        raise ValueError(f"unknown criterion {name!r}; known: {', '.join(_CRITERIA)}")
    value_of, _ = _CRITERIA[name]
    for p in postures:
        p.criterion_value = value_of(p, path, robot)


def _criterion(name: str, postures: list[PostureResult]) -> tuple[Criterion, PostureResult | None]:
    """The run's criterion from scored postures: the best posture and the similar count."""
    _, unit = _CRITERIA[name]
    best = min(postures, key=rank_key) if postures else None
    top = best.criterion_value if best else 0.0
    similar = sum(1 for p in postures if top > 0 and abs(p.criterion_value - top) <= SIMILAR_REL * abs(top))
    details = {}
    if name in ("feasible_quarters", "postures_per_seam"):
        # Per seam: the number of feasible postures (criterion 5); criterion 4 counts the
        # seam as done when one posture is (weldcpp.study aggregates the quarters).
        details["feasible_postures"] = sum(p.feasible for p in postures)
        top = float(details["feasible_postures"]) if name == "postures_per_seam" else float(top)
    if best is not None:
        details.update(best.extra)
    return Criterion(name, float(top), unit, similar, details), best


# --- evaluation ------------------------------------------------------------------------

@cache
def bundled_robot(name: str, tool: str):
    # One model per (robot, tool) and process: a bundled name or a URDF path (weldcpp.robots).
    return robots.load(name, tool=tool)


def case_of(case) -> Case:
    if isinstance(case, Case):
        return case
    ids = {p.stem.split("_")[0]: p for p in bundled()}
    return load_case(ids.get(case, case))


def scene_of(case: Case):
    # One collision scene per case object: meshes are loaded and their BVHs built once.
    if getattr(case, "_collision_scene", None) is None:
        case._collision_scene = case.scene()
    return case._collision_scene


def evaluate(case, robot: str = "ur_like", base: str = "A", seam: str = "1", camera: str = "front",
             *, collisions: bool = True, spin_step_deg: float = 10.0, threads: int = 0,
             base_pose: np.ndarray | None = None, spin_objective: str | None = None, whole_seam: bool = False,
             torque_model: str = "static", verdicts_only: bool = False, **overrides) -> EvaluationResult:
    """Evaluate one seam of a case from one base, every posture.

    Parameters
    ----------
    case : Case, or a case id ("case1") or case file path
    robot : a bundled robot's name (weldcpp.robots.names()) or a URDF file's path
    base, seam : names from the case file
    camera : {"front", "behind", "free"}
        Camera kept in front of or behind the weld pool, or free torch spin (chosen per
        sample every ``spin_step_deg`` by the engine's dynamic programming).
    collisions : bool
        Check collisions against the case's scene (and self-collisions).
    threads : int
        Threads for the postures (0: one per core; 1 inside parallel worker processes).
    base_pose : (4, 4) array, optional
        Place the base here instead of at the named base (which still names its mounting
        surface); weldcpp.placement moves bases this way.
    spin_objective : {"longest_run", "lowest_speed_ratio"}, optional
        What the free spin optimises (weldcpp._core.evaluate_path); by default the case's
        criterion decides (criteria 3-5: the lowest peak speed ratio; 1 and 2: the longest run).
    whole_seam : bool
        Screening for a search (weldcpp.closest): only whether a posture welds the whole
        seam is exact; each posture is checked up to its first failure.
    torque_model : {"static", "dynamic"}
        The torques the torque rule checks against the limits: the static holding torques
        (the paper's rule, the default) or the dynamic ones along the path (inverse
        dynamics with the tracked speeds and accelerations). Both are reported either way
        (PostureResult.tau, tau_dyn and their figures), unless ``verdicts_only``.
    verdicts_only : bool
        For sweeps (weldcpp.placement): the verdicts, criterion, ranking and first failures
        as usual, but a collision's reported pair may carry an upper bound of its distance
        instead of FCL's exact one (and may be another colliding pair), the static torques
        are computed only where rules 1-3 hold (``tau`` NaN and rule 5 unflagged elsewhere,
        unless nothing is feasible), and the dynamic torques not at all (tau_dyn NaN) unless
        ``torque_model`` is "dynamic" (weldcpp._core.evaluate_path).
    **overrides : welding parameters by name (tilt_deg, drag_deg, stick_out_m, speed_cm_min,
        corner_transition_m, end_transition_m)
    """
    c = case_of(case)
    if torque_model not in TORQUE_MODELS:
        raise ValueError(f"torque_model: expected one of {', '.join(TORQUE_MODELS)}, got {torque_model!r}")
    b = _base_of(c, base)
    path = c.path(seam, camera=camera, **overrides)
    r = _tracked_robot(robot)
    name = c.criterion.name
    engine = _Engine.of(c, r, b, base_pose, collisions, spin_step_deg, threads, spin_objective, whole_seam,
                        torque_model, verdicts_only)

    def run(cam: str) -> tuple[TorchPath, list[PostureResult]]:
        def compute():
            p = path if cam == camera else c.path(seam, camera=cam, **overrides)
            return p, engine(p, cam)

        # A fixed spin's result is kept for the free spin's superset of the same seam (the
        # study evaluates front, behind and free one after the other).
        key = (robot, base, seam, cam, tuple(sorted(overrides.items())), engine.base_pose.tobytes(), collisions,
               whole_seam, torque_model, verdicts_only)
        p, raw = compute() if cam == "free" else _recent(c, key, compute)
        postures = [_posture(d, p.s, RULE_BITS["speed"] if name == "max_cartesian_speed" else 0) for d in raw]
        _score(name, postures, p, r)
        return p, postures

    postures = run(camera)[1]
    if camera == "free":
        postures = _superset(postures, run)
    criterion, best = _criterion(name, postures)
    return EvaluationResult(c.id, robot, base, seam, camera, path, postures, criterion, best)


def _base_of(c: Case, base: str):
    if base not in c.bases:
        raise ValueError(f"case {c.id}: no base {base!r}; bases: {', '.join(c.bases)}")
    return c.bases[base]


def _tracked_robot(robot: str):
    """A robot (a bundled name or a URDF path, weldcpp.robots) with the contact tip as its
    tool frame: the stick-out is a welding parameter, so the path's contact-tip poses are
    tracked (spec/robots.md "Torch"). An unknown robot raises robots.RobotError."""
    return bundled_robot(robot, "contact_tip")


@dataclass(frozen=True)
class _Engine:
    """weldcpp._core.evaluate_path with one evaluation's robot, base, scene and options."""

    robot: object
    base_pose: np.ndarray
    scene: object
    mount: str | None
    spin_step_deg: float
    threads: int
    spin_objective: str
    whole_seam: bool
    torque_model: str
    verdicts_only: bool

    @classmethod
    def of(cls, c: Case, robot, base, base_pose, collisions: bool, spin_step_deg: float, threads: int,
           spin_objective: str | None, whole_seam: bool, torque_model: str, verdicts_only: bool) -> _Engine:
        """For a case's base (moved to ``base_pose`` when given) and scene (none without
        ``collisions``); the spin objective by the case's criterion unless given."""
        scene = scene_of(c) if collisions else None
        return cls(robot, base.pose if base_pose is None else np.asarray(base_pose, float), scene,
                   base.mounted_on if scene else None, spin_step_deg, threads,
                   spin_objective or SPIN_OBJECTIVE.get(c.criterion.name, "longest_run"), whole_seam, torque_model,
                   verdicts_only)

    def __call__(self, path: TorchPath, camera: str, samples: int | None = None) -> list[dict]:
        """The path's first ``samples`` samples (all by default), with ``camera``."""
        end = len(path.times) if samples is None else samples
        return _core.evaluate_path(
            self.robot, path.contact_tips[:end], path.times[:end], self.base_pose, self.scene, mount=self.mount,
            free_spin=camera == "free", spin_step_deg=self.spin_step_deg, threads=self.threads,
            spin_objective=self.spin_objective, whole_seam=self.whole_seam, torque_model=self.torque_model,
            verdicts_only=self.verdicts_only)


def starts_feasible(case, robot: str = "ur_like", base: str = "A", seam: str = "1", camera: str = "front",
                    *, collisions: bool = True, spin_step_deg: float = 10.0, threads: int = 0,
                    base_pose: np.ndarray | None = None, spin_objective: str | None = None, **overrides) -> bool:
    """Whether some posture keeps rules 0, 1, 2, 3 and 5 (all but speed) at the seam's first
    sample: for ``camera`` "free", at some spin of the free spin or at the kept front or
    behind spin of its superset. A necessary condition for a posture of
    ``evaluate(..., whole_seam=True)`` (the same arguments) to keep them on the whole seam:
    a screen's postures all start at the first sample, which is checked there as in a
    one-sample path (no neighbour: the speed rule alone may differ, and it is left out).
    weldcpp.closest asks it first: most of a search's candidates fail at the first sample
    (982 of 1,523 screens of the default study), and the engine's call on one sample took
    0.1 ms (median) where such a screen's took 0.5 ms, its result's assembly aside."""
    c = case_of(case)
    engine = _Engine.of(c, _tracked_robot(robot), _base_of(c, base), base_pose, collisions, spin_step_deg, threads,
                        spin_objective, True, "static", True)
    others = ~np.uint8(RULE_BITS["speed"])
    for cam in (camera, "front", "behind") if camera == "free" else (camera,):
        if any(not (d["rules"][0] & others) for d in engine(c.path(seam, camera=cam, **overrides), cam, 1)):
            return True
    return False


# spec/welding.md criterion 3: v_max rescales the travel speed, so the free spin keeps the
# other rules and minimises the largest joint speed ratio instead of failing on speed.
# Criteria 4 and 5 ask whether the whole seam is welded: the same objective answers it at
# least as often (a whole-seam run whose step speeds stay under the limits exists iff the
# lowest peak ratio is under 1; and a peak at 1 or above can still report central speeds
# under the limits), where the longest-run objective prunes every step at the limit.
SPIN_OBJECTIVE = {"max_cartesian_speed": "lowest_speed_ratio", "feasible_quarters": "lowest_speed_ratio",
                  "postures_per_seam": "lowest_speed_ratio"}


def _superset(free: list[PostureResult], run) -> list[PostureResult]:
    """spec/welding.md: free spin is a superset of the kept-camera options. The DP's
    candidates include the exact front and behind spins, but its step-wise speed rule
    (forward differences) is a little stricter than the reported central differences, so
    the constant front and behind sequences are also evaluated as such and, per posture
    label, the best of the three by the ranking is kept (``spin`` 0 or pi for those)."""
    best = {p.label: p for p in free}  # dicts keep the DP's order, then new labels
    for camera, spin in (("front", 0.0), ("behind", math.pi)):
        kept_path, kept = run(camera)
        for p in kept:
            p.spin = np.full(len(kept_path), spin)
            if p.label not in best or rank_key(p) < rank_key(best[p.label]):
                best[p.label] = p
    return list(best.values())


_RECENT: OrderedDict = OrderedDict()  # (id(case), key) -> (case, value), most recent last
_RECENT_SIZE = 16
_RECENT_LOCK = threading.Lock()


def _recent(case: Case, key: tuple, compute):
    """compute(), remembered for the last _RECENT_SIZE keys of a case (the entry holds the
    case, so its id cannot be reused while it is remembered). Thread-safe (issue 16: Python
    threads evaluate at once); compute() runs outside the lock."""
    k = (id(case), key)
    with _RECENT_LOCK:
        hit = _RECENT.get(k)
        if hit is not None and hit[0] is case:
            _RECENT.move_to_end(k)
            return hit[1]
    value = compute()
    with _RECENT_LOCK:
        _RECENT[k] = (case, value)
        while len(_RECENT) > _RECENT_SIZE:
            _RECENT.popitem(last=False)
    return value


__all__ = [
    "RULES",
    "TORQUE_MODELS",
    "Criterion",
    "EvaluationResult",
    "Failure",
    "PostureResult",
    "evaluate",
    "failure_what",
    "first_rule",
    "starts_feasible",
]
