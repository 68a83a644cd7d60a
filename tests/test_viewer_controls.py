"""The live viewer's controls against its scene state (no browser): the posture dropdown
lists each posture with the feasible share study.json gives it; picking another robot,
base, seam or posture redraws that run; play moves the sample slider along the path; the
readout names the sample's failure as weldcpp.evaluation words it; a choice with no
posture is said in the panel and the last run stays drawn."""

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


def test_a_choice_with_no_posture_is_said_and_the_last_run_kept(viewer):
    """Case 4, PUMA-like, base B, seam 1.1, camera behind has no IK solution at the first
    pose: the panel says so and which run is still drawn, the scene keeps that run, and
    the next choice with postures draws again. (Each assignment runs the dropdown's
    callback, as a change in the browser does.)"""
    try:
        viewer.robot.value, viewer.base.value, viewer.seam.value = "puma_like", "B", "1.1"
        kept = viewer.run
        assert (kept.robot, kept.base, kept.seam, kept.camera) == ("puma_like", "B", "1.1", "front")
        viewer.camera.value = "behind"
        summary = viewer.summary.content
        assert "puma_like base B seam 1.1 camera behind: no IK solution at the first pose, nothing to show" in summary
        assert "Still drawn: puma_like, base B, seam 1.1, camera front" in summary
        assert viewer.run is kept and viewer.scene.run is kept
        viewer.slider.value = 1  # the controls still move the run drawn
        assert f"**sample 2 / {kept.samples}**" in viewer.readout.content
        assert viewer.scene.links
        for link, frame in viewer.scene.links.items():
            assert frame.position == pytest.approx(kept.link_poses[link][1][:3, 3]), link
        viewer.camera.value = "front"
        assert viewer.run is not kept and viewer.run.camera == "front"
        assert "nothing to show" not in viewer.summary.content
    finally:
        viewer.robot.value, viewer.base.value, viewer.seam.value, viewer.camera.value = (
            vr.ROBOT, vr.BASE, vr.SEAM, vr.CAMERA)
    assert (viewer.run.robot, viewer.run.base, viewer.run.seam, viewer.run.camera) == (
        vr.ROBOT, vr.BASE, vr.SEAM, vr.CAMERA)
