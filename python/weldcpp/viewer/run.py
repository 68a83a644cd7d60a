"""One run as the viewer shows it: a (case, robot, base, seam, camera) evaluated by
weldcpp.evaluate, the posture chosen, its tracked joint path turned into link poses, and
each seam sample's verdict read from the engine's rule bits. Nothing here recomputes a
rule (design.md: the viewer reads results; the seam colours come from the same records
as study.json)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .. import robots, study
from ..evaluation import EvaluationResult, PostureResult, evaluate, failure_what, first_rule
from ..messages import one_line


class ViewerError(ValueError):
    """A bad viewer argument (unknown case, robot, base, seam, camera or posture); one line."""


def load_case(name: str):
    """A bundled case id or a case file; ViewerError otherwise."""
    try:
        return study.load_case_cached(str(study.resolve_case(name)))
    except ValueError as e:  # StudyError, or a case file that does not validate: every line of it
        raise ViewerError(one_line(e)) from None


def check_names(case, robot: str, base: str, seam: str, camera: str) -> None:
    """Each name must exist; the message names the argument and the choices."""
    try:
        robots.info(robot)  # a bundled name or a URDF path
    except robots.RobotError as e:
        raise ViewerError(str(e)) from None
    for what, name, known in (("base", base, case.bases), ("seam", seam, case.seams),
                              ("camera", camera, study.CAMERAS)):
        if name not in known:
            raise ViewerError(f"case {case.id}: unknown {what} {name!r}; {what}s: {', '.join(known)}")


def sample_verdicts(p: PostureResult) -> list[str]:
    """Per sample: "feasible" where the engine flags no rule, else the first failing rule in
    the order of weldcpp.evaluation.RULES (the order a first failure is reported in)."""
    return [first_rule(int(bits)) or "feasible" for bits in np.asarray(p.rules, dtype=np.uint8)]


def _filled(q: np.ndarray) -> np.ndarray:
    """q with unreachable samples (NaN rows) holding the last reachable posture (the first
    reachable one before it): the robot stays where it last was."""
    q = np.array(q, dtype=float)
    ok = np.isfinite(q).all(axis=1)
    if not ok.any():
        return np.zeros_like(q)
    last = q[np.flatnonzero(ok)[0]]
    for i in range(len(q)):
        if ok[i]:
            last = q[i]
        else:
            q[i] = last
    return q


@dataclass
class ViewRun:
    case: object
    robot: str
    base: str
    seam: str
    camera: str
    result: EvaluationResult
    posture: PostureResult

    @property
    def samples(self) -> int:
        return len(self.result.path.s)

    @cached_property
    def model(self):
        return robots.load(self.robot)

    @cached_property
    def base_pose(self) -> np.ndarray:
        return self.case.bases[self.base].pose

    @cached_property
    def verdicts(self) -> list[str]:
        return sample_verdicts(self.posture)

    @cached_property
    def link_poses(self) -> dict[str, np.ndarray]:
        """Link name -> (N, 4, 4) world poses along the posture's tracked joint path."""
        return self.model.link_poses(_filled(self.posture.q), self.base_pose)

    @property
    def seam_points(self) -> np.ndarray:
        """(N, 3) weld points of the samples (the torch path's weld tip)."""
        return np.asarray(self.result.path.poses)[:, :3, 3]

    def sample_failure(self, i: int) -> str | None:
        """The first failing rule at sample ``i`` with what it concerns, worded as
        weldcpp.evaluation words a first failure ("collision (link4 - tube)")."""
        v = self.verdicts[i]
        if v == "feasible":
            return None
        return f"{v} ({failure_what(v, self.posture.per_sample, self.posture.q, i)})"

    def colliding(self, i: int) -> tuple[str, ...]:
        """The two bodies of a collision at sample ``i`` (robot links or scene objects)."""
        if self.verdicts[i] != "collision":
            return ()
        d = self.posture.per_sample
        return tuple(n for n in (d["pair_a"][i], d["pair_b"][i]) if n)

    def readout(self, i: int) -> str:
        """The current sample as Markdown: s, t, joint angles, speeds and torques in % of
        the limits, and the failing rule."""
        r, p, path = self.model, self.posture, self.result.path
        q = p.q[i]
        qd = 100 * np.abs(p.qd[i]) / r.speed_limits
        tau = 100 * np.abs(p.tau[i]) / r.torque_limits

        def row(values, fmt):
            return " ".join(("–" if not np.isfinite(v) else format(v, fmt)) for v in values)

        failure = self.sample_failure(i)
        return "\n".join([
            f"**sample {i + 1} / {self.samples}**: s = {path.s[i]:.3f} m, t = {path.times[i]:.2f} s",
            "",
            f"q [deg]: {row(np.degrees(q), '.1f')}",
            "",
            f"speed [% of limit]: {row(qd, '.0f')}",
            "",
            f"torque [% of limit]: {row(tau, '.0f')}",
            "",
            f"verdict: **{failure or 'feasible'}**",
        ])


def posture_choices(result: EvaluationResult) -> dict[str, str]:
    """Dropdown text -> posture label, each with its feasible share, the best one first."""
    ordered = sorted(result.postures, key=lambda p: (p is not result.best, p.label))
    return {f"{p.label} ({100 * p.feasible_fraction:.0f} % feasible{', best' if p is result.best else ''})": p.label
            for p in ordered}


def build_run(case, robot: str, base: str, seam: str, camera: str = "front", posture: str | None = None, *,
              torque_model: str = "static") -> ViewRun:
    """Evaluate the run (weldcpp.evaluate) and pick ``posture`` (default: the best)."""
    if isinstance(case, str):
        case = load_case(case)
    check_names(case, robot, base, seam, camera)
    res = evaluate(case, robot, base, seam, camera, torque_model=torque_model)
    if not res.postures:
        raise ViewerError(f"case {case.id} {robot} base {base} seam {seam} camera {camera}: "
                          "no IK solution at the first pose, nothing to show")
    if posture is None:
        chosen = res.best
    else:
        chosen = next((p for p in res.postures if p.label == posture), None)
        if chosen is None:
            raise ViewerError(f"unknown posture {posture!r}; postures: {', '.join(p.label for p in res.postures)}")
    return ViewRun(case, robot, base, seam, camera, res, chosen)


__all__ = ["ViewRun", "ViewerError", "build_run", "check_names", "load_case", "posture_choices", "sample_verdicts"]
