"""The posture ranking (docs/welding.md, "Posture ranking") holds its numbers equal within a
relative 1e-9: two postures a mirror symmetry of the arm makes equal
differ by float noise, and the label decides, whatever that noise's sign, also at a
rounding boundary (5.2808165 lies on one at 6 decimals). Was: a 1e-12
difference in the mean torque chose the best posture (case 5 rebuilt from its STEP export,
issue 29: the same seams to 6e-9 m flipped 26 "best" flags between mirror postures)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from weldcpp.evaluation import PostureResult, rank_key


def posture(label: str, **kw) -> PostureResult:
    base = {"label": label, "q": np.zeros((2, 6)), "qd": np.zeros((2, 6)), "tau": np.zeros((2, 6)), "spin": None,
            "rules": np.zeros(2, dtype=np.uint32), "feasible_fraction": 1.0, "interval": (0, 1), "qd_mean_pct": 3.25,
            "tau_mean_pct": 5.2808165, "qd_max_pct": 6.0, "qd_max_joint": 1, "tau_max_pct": 18.5,
            "tau_max_joint": 3, "first_failure": None, "criterion_value": 2.0}
    base.update(kw)
    return PostureResult(**base)


@pytest.mark.parametrize("noise", [-1e-12, 1e-12, -3e-10, 3e-10])
def test_float_noise_does_not_rank(noise):
    a = posture("S+E-W+")
    b = dataclasses.replace(a, label="S-E+W+", tau_mean_pct=a.tau_mean_pct + noise,
                            qd_mean_pct=a.qd_mean_pct - noise)
    assert min([b, a], key=rank_key).label == "S+E-W+"
    assert min([a, b], key=rank_key).label == "S+E-W+"


def test_differences_study_json_shows_still_rank():
    # A torque mean lower by 1e-6 % (study.json's last decimal) still ranks first.
    a = posture("S+E-W+")
    b = dataclasses.replace(a, label="S-E+W+", tau_mean_pct=a.tau_mean_pct - 1e-6)
    assert min([a, b], key=rank_key).label == "S-E+W+"
    c = dataclasses.replace(a, label="S-E+W+", criterion_value=2.0 + 1e-6)
    assert min([a, c], key=rank_key).label == "S-E+W+"
