"""The live viewer's controls against its scene state (no browser): the posture dropdown
lists each posture with the feasible share study.json gives it; picking another robot,
base, seam or posture redraws that run; play moves the sample slider along the path; the
readout names the sample's failure as weldcpp.evaluation words it."""

from __future__ import annotations

import time

import pytest
import viewer_runs as vr
from weldcpp.viewer.app import start
from weldcpp.viewer.run import build_run


@pytest.fixture(scope="module")
def viewer():
    v, _port = start(build_run(vr.CASE, vr.ROBOT, vr.BASE, vr.SEAM, vr.CAMERA), port=0)
    yield v
    v.close()


def shares(options) -> dict[str, float]:
    return {o.split()[0]: float(o.split("(")[1].split()[0]) for o in options}


def test_posture_dropdown_has_the_study_shares(viewer, tmp_path):
    recs = vr.records(vr.study(tmp_path, "--no-plots"))
    got = shares(viewer.posture.options)
    assert set(got) == set(recs)
    for label, share in got.items():
        assert share == pytest.approx(100 * recs[label]["feasible_fraction"], abs=0.5)
    assert viewer.posture.options[0].startswith(next(p for p, r in recs.items() if r["best"]))


def test_dropdowns_redraw_the_run(viewer):
    viewer.robot.value, viewer.seam.value = "puma_like", "1.1"
    viewer._rerun()
    assert (viewer.run.robot, viewer.run.seam) == ("puma_like", "1.1")
    assert viewer.run.posture is viewer.run.result.best
    other = viewer.posture.options[-1]
    viewer.posture.value = other
    viewer._pick_posture()
    assert viewer.run.posture.label == other.split()[0]
    assert f"posture **{viewer.run.posture.label}**" in viewer.summary.content
    viewer.robot.value, viewer.seam.value = vr.ROBOT, vr.SEAM
    viewer._rerun()


def test_play_moves_the_slider_and_the_readout_follows(viewer):
    assert int(viewer.slider.value) == 0
    viewer.playing.value = True
    try:
        end = time.monotonic() + 20
        while time.monotonic() < end and int(viewer.slider.value) < 3:
            time.sleep(0.1)
    finally:
        viewer.playing.value = False
    i = int(viewer.slider.value)
    assert i >= 3
    time.sleep(0.2)
    i = int(viewer.slider.value)
    viewer._show_sample(i)
    run = viewer.run
    assert f"**sample {i + 1} / {run.samples}**" in viewer.readout.content
    assert f"s = {run.result.path.s[i]:.3f} m" in viewer.readout.content
    f = run.posture.first_failure
    if f is not None:
        assert run.sample_failure(f.sample) == f"{f.rule} ({f.what})"
