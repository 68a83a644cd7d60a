"""The sampled torch path along a seam (spec/welding.md): weld-tip poses, times, arc
lengths, with corner transitions (slerp over at most 0.20 m), the contour's end transition
(weldcpp.end_transition), the contour speed-up, and sampling fine enough for the 2 mm and
0.5 deg limits."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from .end_transition import end_windows
from .seams import Seam
from .torch import CAMERAS, poses, torch_frames

# Two rule frames closer than this (radians) meet without a corner.
_CORNER_TOL = 1e-9
_SAFE = 1.0 + 1e-9
_SAME_S = 1e-12  # metres
# issue 16: the most samples one seam's path may have, checked before any array is made.
# issue 30: 2 million let a seam at max_step_m = 1e-6 (1.2 M samples) through, which took
# 80 s and 5.6 GB to evaluate. One evaluation (every posture, one camera) holds about
# BYTES_PER_SAMPLE per sample: measured with weldcpp check (peak RSS 237 MB at 20,000
# samples, 609 MB at 100,000: 4.65 kB each, 2026-12-22), and the 5.6 GB / 1.2 M.
# 200,000 samples are 400 m of seam at the 2 mm step (the bundled seams have at most 1502)
# and about 0.9 GB in each worker of a study.
MAX_PATH_SAMPLES = 200_000
BYTES_PER_SAMPLE = 4_700


def memory_estimate(samples: int) -> str:
    """What an evaluation of ``samples`` samples would take, for the cap's messages."""
    gb = samples * BYTES_PER_SAMPLE / 1e9
    shown = f"{gb:,.0f}" if gb >= 10 else f"{gb:.2g}"
    return f"about {shown} GB to evaluate, {BYTES_PER_SAMPLE / 1e3:g} kB a sample"


class PathTooLongError(ValueError):
    """A path that would exceed MAX_PATH_SAMPLES; names max_step_m and the seam length."""


_HUGE = 10**15  # counts above this are not computed exactly (a tiny step makes the ratio infinite)


def _ceil(x: float) -> int:
    """math.ceil, saturated at _HUGE + 1 (math.ceil of infinity raises)."""
    return math.ceil(x) if x <= _HUGE else _HUGE + 1


@dataclass(frozen=True)
class WeldParams:
    """Welding parameters, in the units of their names (spec/welding.md defaults)."""

    tilt_deg: float = 45.0
    drag_deg: float = 7.0
    stick_out_m: float = 0.015
    speed_cm_min: float = 90.0
    corner_transition_m: float = 0.20
    # spec/welding.md "contour": the turn around a plate's end spread over this much seam
    # centred on the arc's middle; 0 keeps the arc's rule frames (turning at v / r).
    end_transition_m: float = 0.20
    contour_speed_factor: float = 1.15
    max_step_m: float = 0.002
    max_rotation_deg: float = 0.5

    @property
    def speed_m_s(self) -> float:
        return self.speed_cm_min / 100.0 / 60.0


@dataclass(frozen=True)
class Path:
    """A sampled torch path, in SI units.

    ``poses`` (N, 4, 4): world poses of the weld tip (the wire tip, on the seam), the
    robots' ``weld_tip`` frame; ``contact_tips`` (N, 4, 4): the contact tip, ``stick_out_m``
    back along tool z; ``times`` (N,) s; ``s`` (N,) arc length in m; ``segment`` (N,) the
    segment index (a sample on a joint belongs to the segment that starts there);
    ``speeds`` (N,) travel speed in m/s from each sample to the next (the last repeats);
    ``transitions``: the (s_start, s_end) of each corner transition; ``end_transitions``:
    those of each contour's end transition (spec/welding.md "contour"). With ``camera``
    "free", ``spin_free`` is true and the poses carry the "front" spin as a nominal value.
    """

    seam: str
    camera: str
    params: WeldParams
    poses: np.ndarray
    contact_tips: np.ndarray
    times: np.ndarray
    s: np.ndarray
    segment: np.ndarray
    speeds: np.ndarray
    transitions: tuple
    end_transitions: tuple = ()

    @property
    def spin_free(self) -> bool:
        return self.camera == "free"

    def __len__(self) -> int:
        return len(self.s)


def _rule_frames(seam: Seam, k: int, u, p: WeldParams, camera: str) -> np.ndarray:
    _, t, n1, n2 = seam.segments[k].evaluate(u)
    return torch_frames(t, n1, n2, math.radians(p.tilt_deg), math.radians(p.drag_deg), camera)


def _angle(Ra: np.ndarray, Rb: np.ndarray) -> float:
    return float(Rotation.from_matrix(Ra.T @ Rb).magnitude())


def _transition_windows(seam: Seam, p: WeldParams, camera: str):
    """Corner transitions: [(w0, w1, key_s, key_R)], each spread over at most
    ``corner_transition_m`` of seam around one corner or a cluster of close corners (e.g. a
    squared plate end: two corners 0.01 m apart), as a slerp through key frames. A rounded
    contour (spec/welding.md) is an arc, not a corner: its rule frames turn continuously."""
    starts, lengths, total = seam.starts, seam.lengths, seam.length
    corners = [k for k in range(1, len(seam.segments))
               if _angle(_rule_frames(seam, k - 1, lengths[k - 1], p, camera)[0],
                         _rule_frames(seam, k, 0.0, p, camera)[0]) > _CORNER_TOL]
    # Group corners that one window of the allowed length can cover.
    clusters: list[list[int]] = []
    for k in corners:
        if clusters and starts[k] - starts[clusters[-1][0]] <= p.corner_transition_m:
            clusters[-1].append(k)
        else:
            clusters.append([k])
    windows = []
    left_bound = 0.0
    for i, cl in enumerate(clusters):
        a, b = starts[cl[0]], starts[cl[-1]]
        margin = (p.corner_transition_m - (b - a)) / 2
        right_bound = (b + starts[clusters[i + 1][0]]) / 2 if i + 1 < len(clusters) else total
        w0, w1 = max(a - margin, left_bound), min(b + margin, right_bound)
        left_bound = w1
        # Key frames: the rule frames where the window starts and ends, and the middle
        # of every segment inside the cluster, so that the torch turns the way the seam
        # turns (a 180 deg turn has no unique shortest rotation).
        # The window's ends take the frame of the seam outside it (left and right limits).
        k0 = max(int(np.searchsorted(starts, w0, side="left") - 1), 0)
        k1 = int(np.searchsorted(starts, w1, side="right") - 1)
        inner = range(cl[0], cl[-1])
        key_s = [w0] + [starts[k] + lengths[k] / 2 for k in inner] + [w1]
        key_R = [_rule_frames(seam, k0, w0 - starts[k0], p, camera)[0]]
        key_R += [_rule_frames(seam, k, lengths[k] / 2, p, camera)[0] for k in inner]
        key_R += [_rule_frames(seam, k1, min(w1 - starts[k1], lengths[k1]), p, camera)[0]]
        windows.append((float(w0), float(w1), np.array(key_s), np.array(key_R)))
    return windows


@dataclass(frozen=True)
class SampleCount:
    """How many samples :func:`sample_path` gives a seam, known before any array is made:
    ``turned_deg`` is the torch's rotation along the whole path, and ``by_rotation`` says
    that max_rotation_deg, not max_step_m, sets most of the count."""

    samples: int
    turned_deg: float
    by_rotation: bool


def _end_windows(seam: Seam, p: WeldParams, camera: str, corners) -> list:
    """The contour's end transitions (weldcpp.end_transition), none at end_transition_m = 0.
    A corner's slerp and an end transition may not share seam: each sets the whole frame."""
    ends = end_windows(seam, p.end_transition_m, lambda k, u: _rule_frames(seam, k, u, p, camera)[0])
    for e in ends:
        for w0, w1, _, _ in corners:
            if w0 < e.w1 and e.w0 < w1:
                raise ValueError(f"seam {seam.name}: the end transition over [{e.w0:.6g}, {e.w1:.6g}] m overlaps a "
                                 f"corner transition over [{w0:.6g}, {w1:.6g}] m; shorten end_transition_m or "
                                 f"corner_transition_m")
    return ends


def _pieces(seam: Seam, p: WeldParams, windows, ends=(), camera: str = "front") -> tuple[list, SampleCount]:
    """The pieces (u0, u1, samples) of the path, and their count."""
    starts, total = seam.starts, seam.length
    max_rot = math.radians(p.max_rotation_deg)

    # Pieces between break points (joints of segments, transition bounds and key
    # frames) turn the torch at a uniform rate, so an even split of each meets both limits;
    # inside an end transition the rate is not uniform, and its largest is used.
    breaks = set(starts.tolist()) | {total}
    for w0, w1, key_s, _ in windows:
        breaks |= {w0, w1, *key_s.tolist()}
    breaks |= {x for e in ends for x in (e.w0, e.w1)}
    breaks = np.array(sorted(breaks))
    # Break points that rounding makes a hair apart (a window edge on a joint) are one.
    breaks = breaks[np.concatenate([[True], np.diff(breaks) > _SAME_S])]
    breaks[-1] = total
    pieces = []
    turned, step_total, rot_total = 0.0, 0, 0
    for u0, u1 in zip(breaks[:-1], breaks[1:]):
        mid = (u0 + u1) / 2
        win = next((w for w in windows if w[0] <= mid <= w[1]), None)
        end = next((e for e in ends if e.w0 <= mid <= e.w1), None)
        k = int(np.searchsorted(starts, mid, side="right") - 1)
        if end is not None:
            # Pieces lie in one segment (its joints are break points): the rate is
            # measured there (the spin follows the travel, which turns only on the arc).
            angle = end.turn_bound(seam, k, float(u0), float(u1), camera)
        elif win is None:
            angle = seam.segments[k].rotation_angle(u0, u1)
        else:
            key_s, key_R = win[2], win[3]
            j = int(np.clip(np.searchsorted(key_s, mid) - 1, 0, len(key_s) - 2))
            angle = _angle(key_R[j], key_R[j + 1]) * (u1 - u0) / (key_s[j + 1] - key_s[j])
        # The factor keeps rounding from landing a step a hair above a limit.
        # Python floats: a ratio that overflows is inf (no numpy warning), which _ceil saturates.
        by_step, by_rot = _ceil(float(u1 - u0) / p.max_step_m * _SAFE), _ceil(float(angle) / max_rot * _SAFE)
        pieces.append((u0, u1, max(1, by_step, by_rot)))
        turned += float(angle)
        step_total, rot_total = step_total + by_step, rot_total + by_rot
    count = sum(n for _, _, n in pieces) + 1
    return pieces, SampleCount(count, math.degrees(turned), rot_total > step_total)


def sample_count(seam: Seam, params: WeldParams = WeldParams(), camera: str = "front") -> SampleCount:
    """The number of samples of ``sample_path(seam, params, camera)``, rotations included,
    computed without making any array of the path's size (issue 16: checked when a case
    file is loaded; an end transition's rate is measured on a grid of its own window)."""
    if camera not in CAMERAS:
        raise ValueError(f"camera: expected one of {', '.join(CAMERAS)}, got {camera!r}")
    windows = _transition_windows(seam, params, camera)
    return _pieces(seam, params, windows, _end_windows(seam, params, camera, windows), camera)[1]


def sample_path(seam: Seam, params: WeldParams = WeldParams(), camera: str = "front") -> Path:
    """Sample ``seam`` into a :class:`Path` by the welding rules (spec/welding.md)."""
    if camera not in CAMERAS:
        raise ValueError(f"camera: expected one of {', '.join(CAMERAS)}, got {camera!r}")
    p = params
    starts, lengths, total = seam.starts, seam.lengths, seam.length
    windows = _transition_windows(seam, p, camera)
    ends = _end_windows(seam, p, camera, windows)
    pieces, count = _pieces(seam, p, windows, ends, camera)
    if count.samples > MAX_PATH_SAMPLES:
        shown = str(count.samples) if count.samples <= _HUGE else f"over {_HUGE:.0e}"
        raise PathTooLongError(f"seam {seam.name}: {shown} path samples ({total:.6g} m at max_step_m = "
                               f"{p.max_step_m:g} m, {count.turned_deg:.6g} deg of torch rotation at "
                               f"max_rotation_deg = {p.max_rotation_deg:g}) exceed the cap of {MAX_PATH_SAMPLES} "
                               f"({memory_estimate(count.samples)}); "
                               f"raise {'max_rotation_deg' if count.by_rotation else 'max_step_m'} or split the seam")
    s = np.concatenate([np.linspace(u0, u1, n + 1)[:-1] for u0, u1, n in pieces] + [[total]])

    segment = np.clip(np.searchsorted(starts, s, side="right") - 1, 0, len(lengths) - 1)
    points = np.empty((len(s), 3))
    travel = np.empty((len(s), 3))
    R = np.empty((len(s), 3, 3))
    for k, seg in enumerate(seam.segments):
        m = segment == k
        u = np.clip(s[m] - starts[k], 0.0, lengths[k])
        points[m], travel[m] = seg.evaluate(u)[:2]
        R[m] = _rule_frames(seam, k, u, p, camera)
    for w0, w1, key_s, key_R in windows:
        m = (s >= w0) & (s <= w1)
        R[m] = Slerp(key_s, Rotation.from_matrix(key_R))(s[m]).as_matrix()
    for e in ends:
        m = (s >= e.w0) & (s <= e.w1)
        R[m] = e.frames(s[m], travel[m], camera)

    # spec/welding.md: the travel speed, raised by 15 % along a contour.
    seg_of_interval = np.clip(np.searchsorted(starts, (s[:-1] + s[1:]) / 2, side="right") - 1, 0, len(lengths) - 1)
    contour = np.array([seg.contour for seg in seam.segments])
    v = p.speed_m_s * np.where(contour[seg_of_interval], p.contour_speed_factor, 1.0)
    times = np.concatenate([[0.0], np.cumsum(np.diff(s) / v)])
    speeds = np.concatenate([v, v[-1:]])

    T = poses(points, R)
    tips = T.copy()
    tips[:, :3, 3] -= p.stick_out_m * R[:, :, 2]
    return Path(seam=seam.name, camera=camera, params=p, poses=T, contact_tips=tips, times=times, s=s,
                segment=segment, speeds=speeds, transitions=tuple((w[0], w[1]) for w in windows),
                end_transitions=tuple((e.w0, e.w1) for e in ends))
