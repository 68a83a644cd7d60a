"""Base-placement sweep (weldcpp.placement): the moves, a symmetry the physics imposes,
and the sweep's bookkeeping recomputed from its grid."""

import math

import numpy as np
import pytest
import weldcpp
from weldcpp import placement


def test_moved_slides_along_the_mounting_surface():
    wall = weldcpp.load_case(weldcpp.cases.bundled()[1]).bases["A"].pose  # case 2: base z = world +x
    T = placement.moved(wall, 0.1, -0.2, math.radians(30))
    # Base x is world -z and base y world +y on this wall (pitch pi/2): the base rises 0.1 m
    # and slides -0.2 m along y, staying on the wall plane x = 0, its normal unchanged.
    np.testing.assert_allclose(T[:3, 3], wall[:3, 3] + [0, -0.2, -0.1], atol=1e-12)
    np.testing.assert_allclose(T[:3, 2], wall[:3, 2], atol=1e-12)
    assert T[:3, 0] @ wall[:3, 0] == pytest.approx(math.cos(math.radians(30)))


def test_sliding_along_a_long_straight_seam_changes_nothing():
    # Case 2's seam runs 3 m along y, far beyond the arm's reach either way: moving the base
    # along y moves the weldable part with it, so d is the same within one sample (2 mm).
    s = placement.sweep("case2", "puma_like", "A", "1", dx=[0.0, -0.1], dy=[-0.1, 0.0, 0.1])
    one_sample = 0.002 / (2 * weldcpp.robots.load("puma_like").l_arm)
    for row in s.values[:, :, 0]:
        assert np.ptp(row) <= one_sample + 1e-12
    assert s.values.max() > 0


def test_sweep_bookkeeping():
    s = placement.sweep("case1", "ur_like", "A", "1", dx=[-0.1, 0.0, 0.1], dy=[-0.1, 0.0, 0.1],
                        dyaw_deg=[-15.0, 0.0])
    assert s.values.shape == (3, 3, 2)
    nominal = weldcpp.evaluate("case1", "ur_like", "A", "1").criterion.value
    assert s.nominal_value == nominal and s.values[1, 1, 1] == pytest.approx(nominal, abs=1e-12)
    assert s.best_value == s.values.max()
    i, j, k = (list(s.dx).index(s.best_offset[0]), list(s.dy).index(s.best_offset[1]),
               list(s.dyaw_deg).index(s.best_offset[2]))
    assert s.values[i, j, k] == s.best_value
    neighbours = [s.values[a, b, c] for a, b, c in
                  ((i - 1, j, k), (i + 1, j, k), (i, j - 1, k), (i, j + 1, k), (i, j, k - 1), (i, j, k + 1))
                  if 0 <= a < 3 and 0 <= b < 3 and 0 <= c < 2]
    assert s.sensitivity == pytest.approx(s.best_value - min(neighbours), abs=1e-12)
    again = weldcpp.evaluate("case1", "ur_like", "A", "1", base_pose=s.best_pose)
    assert again.criterion.value == pytest.approx(s.best_value, abs=1e-12)
    assert "| dx" in s.table()


def test_bad_arguments():
    with pytest.raises(ValueError, match="no base 'Q'"):
        placement.sweep("case1", base="Q")
    with pytest.raises(ValueError, match="non-empty 1-D"):
        placement.sweep("case1", dx=[])


def test_cli_place(capsys):
    from weldcpp import cli

    assert cli.main(["place", "case2", "--robot", "puma_like", "--base", "A", "--seam", "1",
                     "--span-m", "0.05", "--step-m", "0.05"]) == 0
    out = capsys.readouterr().out
    assert "best over 9 placements" in out and "| dx / dy [m] |" in out
    assert cli.main(["place", "case2", "--robot", "puma_like", "--base", "Q", "--seam", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no base 'Q'" in err[0]
