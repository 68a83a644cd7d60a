"""The placement grid against a feasible region known in closed form, and the optimiser
against the grid (spec/placement.md).

The oracle is the PUMA-like arm's reach, from spec/robots.md's DH table and torch alone:
the shoulder is at d1 = 0.11 m on the base's axis, with no lateral offsets (d2 = d3 = 0), so
a wrist centre W is reachable exactly when a2 - d4 <= |W - S| <= a2 + d4 (upper arm
a2 = 0.42, forearm d4 = 0.38); W is the contact tip moved back by the torch (contact tip
at (0.03, 0, 0.37) in the flange frame, wire along Ry(+45 deg) of the flange's z). An
obstacle-free seam on the floor is welded from a placement exactly when every one of its
wrist centres is in that shell; cells whose farthest wrist centre is within BAND of the
outer limit (where the 6 deg elbow singularity, at 0.7989 m, and the sampling decide) are
not compared. The grid lies 0.4 m or more from the seam's wrist centres: closer in, the
folded arm's self-collisions (link 2 - link 4, the torch against link 4) end the region
before the inner limit 0.04 m does, and their shape has no closed form."""

import math

import numpy as np
import pytest
from placement_cases import floor_seam
from weldcpp.cases import load_case
from weldcpp.placement.mount import mount_of
from weldcpp.placement.sweep import sweep

D1, A2, D4 = 0.11, 0.42, 0.38  # spec/robots.md, PUMA-like
BAND = 0.01


def _flange_to_tip() -> np.ndarray:
    c, s = math.cos(math.pi / 4), math.sin(math.pi / 4)
    T = np.eye(4)
    T[:3, :3] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]  # Ry(+45 deg)
    T[:3, 3] = (0.03, 0.0, 0.37)
    return T


@pytest.fixture(scope="module")
def grid(tmp_path_factory):
    path = floor_seam(tmp_path_factory.mktemp("region"))
    return path, sweep(path, "A", ("puma_like",), span_m=0.3, step_m=0.05, jobs=0, optimise=("puma_like",),
                       budget=32)


def test_grid_matches_the_closed_form_reach_region(grid):
    path, s = grid
    case = load_case(path)
    wrist = (case.path("1", camera="front").contact_tips @ np.linalg.inv(_flange_to_tip()))[:, :3, 3]
    mount = mount_of(case, "A", "puma_like")
    compared = inside = 0
    for i, u in enumerate(s.u):
        for j, v in enumerate(s.v):
            shoulder = mount.pose(u, v) @ np.array([0, 0, D1, 1.0])
            d = np.linalg.norm(wrist - shoulder[:3], axis=1)
            assert d.min() > 0.4  # the grid stays clear of the folded arm (module docstring)
            if abs(d.max() - (A2 + D4)) < BAND:
                continue
            expected = float(d.max() < A2 + D4 and d.min() > abs(A2 - D4))
            assert s.robots["puma_like"].values[i, j] == expected, (u, v, d.max())
            compared += 1
            inside += expected == 1.0
    # The region's boundary crosses the grid: both sides are compared, most cells are.
    assert compared >= 0.85 * s.robots["puma_like"].values.size
    assert 0.2 * compared < inside < 0.8 * compared


def test_optimum_is_at_least_the_best_grid_point_and_on_the_face(grid):
    _, s = grid
    rp = s.robots["puma_like"]
    o = rp.optimum
    assert o.value >= rp.values.max()
    assert rp.optimum_rechecked == o.value
    assert s.mount.on_face(o.u, o.v)
    assert s.mount.u_bounds[0] <= o.u <= s.mount.u_bounds[1] and s.mount.v_bounds[0] <= o.v <= s.mount.v_bounds[1]
    assert 0 < o.evaluations <= 32
