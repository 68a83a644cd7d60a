"""The study's profile plots (weldcpp.profiles): every plot is drawn on one figure per
process (issue 11), which must draw what a fresh figure draws, whatever was drawn on it
before: the same pixels, for profiles that differ in length, range, NaN runs, shading and
the 80 % line."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.image import imread
from weldcpp import profiles


def _profile(rng, n: int, infeasible: bool, failure: str | None) -> dict:
    speeds = np.abs(np.cumsum(rng.normal(size=(n, 6)), axis=0)) * rng.uniform(1, 8)
    torques = np.abs(np.cumsum(rng.normal(size=(n, 6)), axis=0)) * rng.uniform(1, 8)
    speeds[: n // 7] = torques[: n // 7] = np.nan  # untracked samples at the start
    rules = (np.arange(n) % 97 < 20).astype(np.uint8) if infeasible else np.zeros(n, np.uint8)
    s0 = rng.uniform(0, 0.5)
    return {"s": np.linspace(s0, s0 + n * 0.0012, n), "qd_pct": speeds, "tau_pct": torques, "rules": rules,
            "failure": failure}


def test_the_shared_figure_draws_what_a_fresh_one_draws(tmp_path):
    rng = np.random.default_rng(7)
    plots = [(_profile(rng, 800, True, "collision at 0.31 m"), None), (_profile(rng, 122, False, None), 80.0),
             (_profile(rng, 1500, True, None), 80.0), (_profile(rng, 57, False, "torque"), None)]
    for k, (p, margin) in enumerate(plots):  # one after the other on the shared figure
        profiles.draw_profiles(p, f"plot {k}", tmp_path / f"shared{k}.png", speed_margin_pct=margin)
    for k, (p, margin) in enumerate(plots):
        profiles._FIGURE = None  # a fresh figure for this plot alone
        profiles.draw_profiles(p, f"plot {k}", tmp_path / f"fresh{k}.png", speed_margin_pct=margin)
    profiles._FIGURE = None
    for k in range(len(plots)):
        shared, fresh = imread(tmp_path / f"shared{k}.png"), imread(tmp_path / f"fresh{k}.png")
        assert shared.shape == fresh.shape == (600, 900, 4)
        assert np.array_equal(shared, fresh), f"plot {k}: {int((shared != fresh).any(axis=2).sum())} pixels differ"
    # The plots differ from each other (a figure that kept its first plot would not).
    assert not np.array_equal(imread(tmp_path / "shared0.png"), imread(tmp_path / "shared1.png"))


def test_a_profile_of_the_wrong_shape_is_refused_and_leaves_the_figure_clean(tmp_path):
    rng = np.random.default_rng(8)
    good = _profile(rng, 200, True, None)
    bad = dict(good, tau_pct=good["tau_pct"][:, :5])
    with pytest.raises(ValueError, match=r"tau_pct: expected shape \(200, 6\), got \(200, 5\)"):
        profiles.draw_profiles(bad, "bad", tmp_path / "bad.png", speed_margin_pct=80.0)
    assert not (tmp_path / "bad.png").exists()
    profiles.draw_profiles(good, "good", tmp_path / "after.png")
    profiles._FIGURE = None
    profiles.draw_profiles(good, "good", tmp_path / "fresh.png")
    profiles._FIGURE = None
    assert np.array_equal(imread(tmp_path / "after.png"), imread(tmp_path / "fresh.png"))
