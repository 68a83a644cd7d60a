"""Sampled paths (spec/welding.md): corner transitions within 0.20 m with a continuous
orientation (on seams built here), none on case 3's contour arc, +15 % speed exactly on a
contour, the sampling limits on every path of the
five cases, and the path's own bookkeeping (s, times, segments)."""

import math

import numpy as np
import pytest
import weldcpp
from weldcpp.path import WeldParams, sample_path
from weldcpp.seams import Line, Seam, SeamError

V = 0.90 / 60  # spec/welding.md: 90 cm/min in m/s


def rule_frame(t, n1, e1, tilt_deg=45.0, drag_deg=7.0):
    """The torch frame of spec/welding.md for a hand-given e1 (camera in front)."""
    t, n1, e1 = (np.asarray(v, dtype=float) for v in (t, n1, e1))
    a, b = math.radians(tilt_deg), math.radians(drag_deg)
    w = math.cos(a) * e1 + math.sin(a) * n1
    z = -(math.cos(b) * w - math.sin(b) * t)
    x = t - (t @ z) * z
    x /= np.linalg.norm(x)
    return np.stack([x, np.cross(z, x), z], axis=1)


def angle(Ra, Rb):
    """Rotation angle from Ra to Rb: |Ra - Rb|_F = 2 sqrt(2) sin(angle / 2), which unlike
    acos((trace - 1) / 2) stays exact for tiny angles."""
    return 2 * math.asin(min(1.0, np.linalg.norm(Ra - Rb) / (2 * math.sqrt(2))))


def step_angles(poses):
    R = poses[:, :3, :3]
    return 2 * np.arcsin(np.minimum(1.0, np.linalg.norm(R[1:] - R[:-1], axis=(1, 2)) / (2 * math.sqrt(2))))


# A rib end squared off (the old reconstruction of case 3, built here): side 1 (travel -y
# on the rib's +x face x = 0.005), across the 0.01 m end face (travel -x, normal -y), side
# 2 (travel +y on the -x face): two 90 deg corners 0.01 m apart, which one slerp window
# covers (a cluster of corners). Floor n1 = +z; e1 (in the floor, away from the joint) is
# the rib face's normal on each part.
SQUARE_END_PARTS = [  # (s range, t, n1, e1)
    ((0.0, 0.25), (0, -1, 0), (0, 0, 1), (1, 0, 0)),
    ((0.25, 0.26), (-1, 0, 0), (0, 0, 1), (0, -1, 0)),
    ((0.26, 0.51), (0, 1, 0), (0, 0, 1), (-1, 0, 0)),
]
SQUARE_END = Seam("square end", (
    Line((0.005, -0.25, 0), (0.005, -0.5, 0), (0, 0, 1), (1, 0, 0)),
    Line((0.005, -0.5, 0), (-0.005, -0.5, 0), (0, 0, 1), (0, -1, 0), contour=True),
    Line((-0.005, -0.5, 0), (-0.005, -0.25, 0), (0, 0, 1), (-1, 0, 0))))


@pytest.fixture(scope="module")
def case3():
    path = next(p for p in weldcpp.cases.bundled() if p.name.startswith("case3_"))
    return weldcpp.load_case(path)


def off_rule(path, parts):
    """Arc lengths of the samples whose orientation leaves the rule frame of their part."""
    out = []
    for s, R in zip(path.s, path.poses[:, :3, :3]):
        _, t, n1, e1 = next(p for p in parts if p[0][0] <= s <= p[0][1])
        if angle(R, rule_frame(t, n1, e1)) > 1e-9:
            out.append(s)
    return np.array(out)


def test_cluster_of_corners_transition_within_020():
    path = sample_path(SQUARE_END)
    off = off_rule(path, SQUARE_END_PARTS)
    # spec/welding.md: the change is spread over at most 0.20 m around the corners.
    assert off.min() >= 0.255 - 0.10 - 1e-12 and off.max() <= 0.255 + 0.10 + 1e-12
    assert off.max() - off.min() <= 0.20
    (w0, w1), = path.transitions
    assert w1 - w0 <= 0.20 + 1e-12 and w0 <= 0.25 and w1 >= 0.26
    # Outside the transition the rules hold exactly (checked by off_rule); inside, the torch
    # turns through 180 deg in all, continuously, and round the end of the rib: mid-end
    # the torch stands beyond the end face (the wire points towards +y, into the rib).
    R = path.poses[:, :3, :3]
    i0, i1 = np.searchsorted(path.s, w0), np.searchsorted(path.s, w1)
    assert abs(angle(R[i0], R[i1]) - math.pi) < 1e-9
    assert step_angles(path.poses).max() <= math.radians(0.5) * (1 + 1e-9)
    mid = np.argmin(np.abs(path.s - 0.255))
    assert R[mid][1, 2] > 0.5
    total = sum(step_angles(path.poses[i0:i1 + 1]))
    assert total < math.pi * 1.05  # no detour: it turns the short way round


def test_case3_contour_has_no_transition(case3):
    # spec/welding.md "contour", on the arc (end_transition_m = 0; the default 0.20 spreads
    # the turn, tests/test_end_transition.py): around the rounded end the rules hold
    # everywhere (radial n2 on the arc), so seam 1 has no corner and no slerp. Parts by
    # hand: side 1.1 0.24 m (travel -y, e1 = +x), the arc of length pi * 0.01 about
    # (0, -0.49), side 1.2 (travel +y, e1 = -x).
    L, r, c = 0.24, 0.01, np.array([0.0, -0.49, 0.0])
    for camera in ("front", "behind"):
        path = case3.path("1", camera=camera, end_transition_m=0)
        assert path.transitions == () and path.end_transitions == ()
        flip = np.diag([-1.0, -1.0, 1.0]) if camera == "behind" else np.eye(3)  # spin 180 about tool z
        for s, T in zip(path.s, path.poses):
            p = T[:3, 3]
            if s <= L:
                t, e1 = (0, -1, 0), (1, 0, 0)
            elif s >= L + math.pi * r:
                t, e1 = (0, 1, 0), (-1, 0, 0)
            else:
                e1 = (p - c) / r
                t = np.cross(e1, (0, 0, 1))  # clockwise seen from above: +x -> -y -> -x
                assert abs(np.linalg.norm(p - c) - r) < 1e-12 and p[2] == 0
            assert angle(T[:3, :3], rule_frame(t, (0, 0, 1), e1) @ flip) < 1e-9, s


def test_contour_speed_is_115_percent_exactly(case3):
    path = case3.path("1")
    ds, dt = np.diff(path.s), np.diff(path.times)
    mid = (path.s[:-1] + path.s[1:]) / 2
    arc = math.pi * 0.01
    on = (mid > 0.24) & (mid < 0.24 + arc)
    assert on.sum() >= 5
    assert np.abs(ds[on] / dt[on] - 1.15 * V).max() < 1e-12
    assert np.abs(ds[~on] / dt[~on] - V).max() < 1e-12
    # Hand total: 0.48 m at 15 mm/s and the half circle of radius 0.01 at 17.25 mm/s.
    assert abs(path.times[-1] - (0.48 / V + arc / (1.15 * V))) < 1e-9
    # The sides alone are plain seams: no contour speed-up.
    side = case3.path("1.1")
    assert abs(side.times[-1] - 0.24 / V) < 1e-9


def test_corner_transitions_of_a_u():
    # The three welded edges of a stiffener without snipes as one U (built here; the
    # case 5 seams stop at the snipes): 1 (travel -x under a flange, n1 = -z), 2 (travel -z
    # on the web, n1 = +x), 3 (travel +x on the bottom flange, n1 = +z); surface 2 the
    # stiffener (+y) throughout; e1 in the beam surface away from the joint is +y = n2.
    L1, L2 = 0.14575, 0.262
    a, b, c, d = (0.15, 0.005, 0.276), (0.00425, 0.005, 0.276), (0.00425, 0.005, 0.014), (0.15, 0.005, 0.014)
    seam = Seam("U", (Line(a, b, (0, 0, -1), (0, 1, 0)), Line(b, c, (1, 0, 0), (0, 1, 0)),
                      Line(c, d, (0, 0, 1), (0, 1, 0))))
    path = sample_path(seam)
    parts = [((0, L1), (-1, 0, 0), (0, 0, -1), (0, 1, 0)), ((L1, L1 + L2), (0, 0, -1), (1, 0, 0), (0, 1, 0)),
             ((L1 + L2, 2 * L1 + L2), (1, 0, 0), (0, 0, 1), (0, 1, 0))]
    off = off_rule(path, parts)
    for corner in (L1, L1 + L2):
        near = off[np.abs(off - corner) < 0.13]
        assert near.size and near.min() >= corner - 0.10 - 1e-12 and near.max() <= corner + 0.10 + 1e-12
    assert np.all((np.abs(off - L1) <= 0.10 + 1e-12) | (np.abs(off - L1 - L2) <= 0.10 + 1e-12))
    assert len(path.transitions) == 2 and all(b - a <= 0.20 + 1e-12 for a, b in path.transitions)
    assert step_angles(path.poses).max() <= math.radians(0.5) * (1 + 1e-9)


def test_short_transition_override():
    path = sample_path(SQUARE_END, WeldParams(corner_transition_m=0.05))
    off = off_rule(path, SQUARE_END_PARTS)
    assert off.min() >= 0.255 - 0.025 - 1e-12 and off.max() <= 0.255 + 0.025 + 1e-12
    assert step_angles(path.poses).max() <= math.radians(0.5) * (1 + 1e-9)


def test_short_transition_override_within_the_case_range(case3):
    # The case's range of the transition is [0.02, 0.20] m (spec/welding.md).
    assert case3.params(corner_transition_m=0.02).corner_transition_m == 0.02
    with pytest.raises(ValueError, match=r"corner_transition_m = 0.01 is outside its range \[0.02, 0.2\]"):
        case3.path("1", corner_transition_m=0.01)


def all_paths():
    for file in weldcpp.cases.bundled():
        case = weldcpp.load_case(file)
        for seam in case.seams:
            for camera in ("front", "behind"):
                yield pytest.param(case, seam, camera, id=f"{case.id}-{seam}-{camera}")


@pytest.mark.parametrize("case,seam,camera", list(all_paths()))
def test_sampling_limits_on_every_path(case, seam, camera):
    path = case.path(seam, camera=camera)
    steps = np.linalg.norm(np.diff(path.poses[:, :3, 3], axis=0), axis=1)
    assert steps.max() <= 0.002 * (1 + 1e-9)  # spec/welding.md: no sample more than 2 mm apart
    assert step_angles(path.poses).max() <= math.radians(0.5) * (1 + 1e-9)  # 0.5 deg of torch rotation
    assert np.all(np.diff(path.s) > 0) and np.all(np.diff(path.times) > 0)
    assert path.s[0] == 0 and abs(path.s[-1] - case.seam(seam).length) < 1e-12
    # Arc length is distance along the seam: on lines the chord; overall never less.
    assert np.all(steps <= np.diff(path.s) + 1e-12)
    assert path.poses.shape == (len(path), 4, 4) and path.times.shape == path.s.shape == path.segment.shape
    assert np.all(np.diff(path.segment) >= 0)


def test_path_bookkeeping():
    seam = Seam("s", (Line((0, 0, 0), (0.1, 0, 0), (0, 0, 1), (0, -1, 0)),
                      Line((0.1, 0, 0), (0.1, 0.05, 0), (0, 0, 1), (1, 0, 0))))
    path = sample_path(seam, WeldParams(speed_cm_min=30))
    assert np.allclose(path.poses[0, :3, 3], 0) and np.allclose(path.poses[-1, :3, 3], [0.1, 0.05, 0])
    assert abs(path.times[-1] - 0.15 / (0.30 / 60)) < 1e-9
    assert set(path.segment[path.s < 0.1 - 1e-12]) == {0} and set(path.segment[path.s >= 0.1]) == {1}
    assert np.all(path.poses[:, 3] == [0, 0, 0, 1])


def test_broken_chain():
    with pytest.raises(SeamError, match="segment 1 does not start where segment 0 ends"):
        Seam("s", (Line((0, 0, 0), (0.1, 0, 0), (0, 0, 1), (0, -1, 0)),
                   Line((0.2, 0, 0), (0.2, 0.05, 0), (0, 0, 1), (1, 0, 0))))
