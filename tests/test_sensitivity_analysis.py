"""The sensitivity analysis's designs and indices (issue 27, spec/uncertainty.md "The
analysis") on closed-form functions whose answers are known by hand: what SALib is fed and
what weldcpp reads back from it. The end-to-end tests on a synthetic case file are in
test_sensitivity.py."""

import numpy as np
import pytest
from weldcpp.sensitivity.analyse import analyse, margin, winners
from weldcpp.sensitivity.box import Factor, SensitivityError
from weldcpp.sensitivity.design import OAT_LEVELS, nominal_point, points

A = Factor("a", "case", 0.02, 0.0, 0.05, "seam start")
B = Factor("b", "case", 0.25, 0.2, 0.3, "seam end")
L_ARM = 0.8


def height(p):  # criterion 1 of a fully weldable seam from z = a to z = b
    return (p["b"] - p["a"]) / L_ARM


def test_oat_design_is_nominal_then_five_values_across_each_range():
    pts = points("oat", [A, B])
    assert pts[0] == {"a": 0.02, "b": 0.25}
    assert len(pts) == 1 + 2 * OAT_LEVELS
    assert [p["a"] for p in pts[1:6]] == pytest.approx([0.0, 0.0125, 0.025, 0.0375, 0.05])
    assert all(p["b"] == 0.25 for p in pts[1:6]) and all(p["a"] == 0.02 for p in pts[6:])


def test_sobol_first_order_indices_of_an_additive_linear_function():
    """f = (b - a) / L with a, b uniform: S_i = w_i^2 / (w_a^2 + w_b^2) (variance of a
    uniform is w^2 / 12), so S_a = 0.05^2 / (0.05^2 + 0.1^2) = 0.2 and S_b = 0.8, and the
    total orders equal them (no interaction)."""
    pts = points("sobol", [A, B], samples=64)
    assert len(pts) == 64 * (2 + 2)
    values = [{"r": height(p)} for p in pts]
    out = analyse("c", "max_weldable_height", "L_arm", "sobol", [A, B], pts, values,
                  {"r": height(nominal_point([A, B]))}, ["r"], "r")
    idx = out["sobol"]["criterion:r"]
    assert idx["a"]["S1"] == pytest.approx(0.2, abs=0.05) and idx["b"]["S1"] == pytest.approx(0.8, abs=0.05)
    assert idx["a"]["ST"] == pytest.approx(0.2, abs=0.05) and idx["b"]["ST"] == pytest.approx(0.8, abs=0.05)


def test_morris_mu_star_of_a_linear_function_is_its_slope_times_the_range():
    """Morris's elementary effect of a linear f over a factor scaled to [0, 1] is the
    slope times the range: |da| 0.05 / L and |db| 0.1 / L, at every point (sigma 0)."""
    pts = points("morris", [A, B], samples=10)
    out = analyse("c", "max_weldable_height", "L_arm", "morris", [A, B], pts, [{"r": height(p)} for p in pts],
                  {"r": height(nominal_point([A, B]))}, ["r"], "r")
    idx = out["morris"]["criterion:r"]
    assert idx["a"]["mu_star"] == pytest.approx(0.05 / L_ARM, rel=1e-6)
    assert idx["b"]["mu_star"] == pytest.approx(0.1 / L_ARM, rel=1e-6)
    assert idx["a"]["sigma"] == pytest.approx(0.0, abs=1e-9)


def test_oat_winners_share_and_the_smallest_flip():
    """Two robots: 'x' welds h(a, b), 'y' a constant 0.28; x wins where b - a > 0.224,
    i.e. at nominal (0.23 / 0.8 = 0.2875 > 0.28) and loses first where a rises to 0.0375
    (0.2125 / 0.8 < 0.28) or b falls to 0.225: the smallest change of range is a's (0.0175
    of 0.05 = 35 %) against b's (0.025 of 0.1 = 25 %): b's flips first."""
    pts = points("oat", [A, B])
    values = [{"x": height(p), "y": 0.28} for p in pts]
    nominal = {"x": height(pts[0]), "y": 0.28}
    out = analyse("c", "max_weldable_height", "L_arm", "oat", [A, B], pts, values, nominal, ["x", "y"], "y")
    assert out["nominal"]["winners"] == ["x"]
    assert out["flip"] == {"parameter": "b", "value": 0.225, "nominal": 0.25, "change_of_range": 0.25,
                           "winners": ["y"]}
    wins = sum(height(p) > 0.28 for p in pts)
    assert out["share"]["x"] == pytest.approx(wins / len(pts), abs=1e-6)
    row = next(r for r in out["oat"] if r["parameter"] == "a")
    np.testing.assert_allclose(row["criterion"]["x"], [(0.25 - a) / L_ARM for a in row["values"]], atol=1e-6)


def test_margin_and_winners_by_hand():
    assert margin(2.0, 0.0) == 1.0 and margin(0.0, 0.0) == 0.0 and margin(1.0, 2.0) == -0.5
    assert winners({"a": 0.0, "b": 0.0}) == [] and winners({"a": 1.0, "b": 1.0}) == ["a", "b"]


@pytest.mark.parametrize(("method", "samples", "message"), [
    ("sobol", 24, "power of 2"), ("morris", 1, "at least 2"), ("halton", None, "unknown method")])
def test_bad_designs_are_refused_in_one_line(method, samples, message):
    with pytest.raises(SensitivityError, match=message):
        points(method, [A, B], samples=samples)
