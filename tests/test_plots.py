"""The study's plots drawn on shared figures (issue 11), which must draw what a fresh
figure draws, whatever was drawn on it before: the same pixels.
- Profiles (weldcpp.profiles), one figure per process: for profiles that differ in
  length, range, NaN runs, shading and the 80 % line.
- Case pictures (weldcpp.plot.draw_case_pictures), one figure per case: for pictures that
  differ in the bases' colours, notes and title."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.image import imread
from weldcpp import plot, profiles, study


def _profile(rng, n: int, infeasible: bool, failure: str | None) -> dict:
    speeds = np.abs(np.cumsum(rng.normal(size=(n, 6)), axis=0)) * rng.uniform(1, 8)
    torques = np.abs(np.cumsum(rng.normal(size=(n, 6)), axis=0)) * rng.uniform(1, 8)
    speeds[: n // 7] = torques[: n // 7] = np.nan  # untracked samples at the start
    rules = (np.arange(n) % 97 < 20).astype(np.uint8) if infeasible else np.zeros(n, np.uint8)
    s0 = rng.uniform(0, 0.5)
    return {"s": np.linspace(s0, s0 + n * 0.0012, n), "qd_pct": speeds, "tau_pct": torques, "rules": rules,
            "failure": failure}


def _plain_savefig(monkeypatch):
    """Draw profiles the plain matplotlib way (the oracle): a legend drawn every time and
    Figure.savefig, instead of the kept legend pixels and the RGB writer."""
    def render(self, dpi, key):
        self.axes[0].legend(**profiles._LEGEND)

    monkeypatch.setattr(profiles._ProfileFigure, "_render", render)
    monkeypatch.setattr(profiles, "_write_png", lambda canvas, out, dpi: canvas.figure.savefig(out, dpi=dpi))


def test_the_shared_figure_draws_what_a_fresh_one_draws(tmp_path, monkeypatch):
    rng = np.random.default_rng(7)
    variants = [(True, "collision at 0.31 m", None), (False, None, 80.0), (True, None, 80.0), (False, "torque", None)]
    # Each legend (80 % line or not, shading or not) twice: the second time from its kept pixels.
    plots = [(_profile(rng, n, bad, failure), margin) for n in (800, 122, 1500, 57)
             for bad, failure, margin in variants]
    profiles._FIGURE = None
    for k, (p, margin) in enumerate(plots):  # one after the other on the shared figure
        profiles.draw_profiles(p, f"plot {k}", tmp_path / f"shared{k}.png", speed_margin_pct=margin)
    assert len(profiles._FIGURE._legends) == len(variants)
    _plain_savefig(monkeypatch)
    for k, (p, margin) in enumerate(plots):
        profiles._FIGURE = None  # a fresh figure for this plot alone
        profiles.draw_profiles(p, f"plot {k}", tmp_path / f"fresh{k}.png", speed_margin_pct=margin)
    profiles._FIGURE = None
    for k in range(len(plots)):
        shared, fresh = imread(tmp_path / f"shared{k}.png"), imread(tmp_path / f"fresh{k}.png")
        assert shared.shape == (600, 900, 3) and fresh.shape == (600, 900, 4)  # RGB: the plots are opaque
        assert (fresh[..., 3] == 1).all()
        fresh = fresh[..., :3]
        assert np.array_equal(shared, fresh), f"plot {k}: {int((shared != fresh).any(axis=2).sum())} pixels differ"
    # The plots differ from each other (a figure that kept its first plot would not).
    assert not np.array_equal(imread(tmp_path / "shared0.png"), imread(tmp_path / "shared4.png"))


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


@pytest.mark.parametrize("case_id", ["case3", "case5"])  # plates only; meshes
def test_a_case_s_pictures_on_one_figure_are_those_drawn_alone(tmp_path, case_id):
    case = study.load_case_cached(study.case_ids()[case_id])
    names = list(case.bases)
    pictures = [
        plot.CasePicture(tmp_path / "a.png", {n: (0.1 * k, 0.8, 0.2, 1.0) for k, n in enumerate(names)},
                         {n: f"{0.5 * k:.3g}" for k, n in enumerate(names)}, "first robot"),
        plot.CasePicture(tmp_path / "b.png", {names[0]: "red"}, {names[-1]: "0.123 m, the longest note"}, None),
        plot.CasePicture(tmp_path / "c.png"),
    ]
    assert plot.draw_case_pictures(case, pictures, dpi=60) == [p.out for p in pictures]
    for p in pictures:
        alone = tmp_path / f"alone_{p.out.name}"
        plot.draw_case(case, alone, dpi=60, base_colours=p.base_colours, base_notes=p.base_notes, title=p.title)
        shared, fresh = imread(p.out), imread(alone)
        # bbox_inches="tight": a longer note widens the picture; each must crop as alone.
        assert shared.shape == fresh.shape, p.out.name
        assert np.array_equal(shared, fresh), f"{p.out.name}: {int((shared != fresh).any(axis=2).sum())} pixels differ"
    # The pictures differ from each other (a figure that kept the first bases would not).
    assert not np.array_equal(imread(tmp_path / "a.png"), imread(tmp_path / "c.png"))
