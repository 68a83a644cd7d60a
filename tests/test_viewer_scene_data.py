"""What the viewer draws is what the study found (issue 13): the seam colours of an
exported page, read back from the scene data the page carries (viser's recording), equal
the verdicts in study.json for the same run, posture by posture; the recorded robot
reaches the torch path where the study says the posture is reachable; the heat map layer
draws a study's placement section (as `weldcpp study --placement` writes it, and the
"grid" form) and is skipped without one."""

from __future__ import annotations

import json

import numpy as np
import pytest
import viewer_runs as vr
import weldcpp
from viser_recording import decode, node_messages
from weldcpp.viewer.colours import VERDICT_COLOURS


@pytest.fixture(scope="module")
def study_json(tmp_path_factory):
    return vr.study(tmp_path_factory.mktemp("study"), "--no-plots")


def seam_samples(page: str) -> tuple[np.ndarray, list[str]]:
    """(N, 3) sample points and their verdicts, from the colours the page's point cloud has."""
    _, messages = decode(page)
    (_, msg), = node_messages(messages, "/seam/samples", "PointCloudMessage")
    pts = np.asarray(msg["props"]["points"], float).reshape(-1, 3)
    rgb = np.asarray(msg["props"]["colors"]).reshape(-1, 3)
    by_colour = {tuple(c): v for v, c in VERDICT_COLOURS.items()}
    return pts, [by_colour[tuple(int(x) for x in c)] for c in rgb]


def longest_feasible(verdicts: list[str]) -> tuple[int, int] | None:
    best, start = None, None
    for i, v in enumerate(verdicts + ["end"]):
        if v == "feasible" and start is None:
            start = i
        elif v != "feasible" and start is not None:
            if best is None or i - 1 - start > best[1] - best[0]:
                best = (start, i - 1)
            start = None
    return best


def postures_to_check(study_json) -> list[str]:
    recs = vr.records(study_json)
    best = next(p for p, r in recs.items() if r["best"])
    worst = min(recs, key=lambda p: (recs[p]["feasible_fraction"], p))
    return sorted({best, worst})


@pytest.fixture(scope="module")
def pages(study_json, tmp_path_factory):
    out = tmp_path_factory.mktemp("pages")
    return {p: vr.export(out / f"{p}.html", "--posture", p) for p in postures_to_check(study_json)}


def test_seam_colours_equal_the_study_verdicts(study_json, pages):
    recs = vr.records(study_json)
    for label, page in pages.items():
        rec = recs[label]
        pts, verdicts = seam_samples(page)
        # Arc length along the drawn samples (chords of the arc: within 0.1 mm of the seam's s).
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
        feasible = np.mean([v == "feasible" for v in verdicts])
        assert feasible == pytest.approx(rec["feasible_fraction"], abs=1e-6), label
        run = longest_feasible(verdicts)
        if rec["interval_s_m"] is None:
            assert run is None, label
        else:
            assert [s[run[0]], s[run[1]]] == pytest.approx(rec["interval_s_m"], abs=1e-3), label
        f = rec["first_failure"]
        if f is None:
            assert set(verdicts) == {"feasible"}, label
        else:
            i = int(np.argmin(np.abs(s - f["s_m"])))
            assert verdicts[i] == f["rule"], (label, i, f)


def test_the_recorded_robot_follows_the_torch_path(study_json, pages):
    """At every recorded frame where the posture reaches the pose, the nozzle's recorded
    pose carries the contact tip onto the torch path's contact tip (FK(IK(X)) = X)."""
    case = weldcpp.load_case(weldcpp.cases.bundled()[3])
    path = case.path(vr.SEAM, camera=vr.CAMERA)
    robot = weldcpp.robots.load(vr.ROBOT)
    at_zero = robot.link_poses(np.zeros(6))
    nozzle_to_tip = np.linalg.inv(at_zero["nozzle"]) @ at_zero["contact_tip"]
    from scipy.spatial.transform import Rotation

    for label, page in pages.items():
        _, messages = decode(page)
        _, samples = seam_samples(page)
        pos = [m["position"] for _, m in node_messages(messages, "/robot/nozzle", "SetPositionMessage")]
        rot = [m["wxyz"] for _, m in node_messages(messages, "/robot/nozzle", "SetOrientationMessage")]
        assert len(pos) == len(rot) == len(path.s), "one recorded pose per sample (182 < 200 frames)"
        reached = 0
        for i, (p, q) in enumerate(zip(pos, rot)):
            if samples[i] == "reach":
                continue  # unreachable or a branch change: the robot holds its last posture
            T = np.eye(4)
            T[:3, :3] = Rotation.from_quat(np.roll(np.asarray(q, float), -1)).as_matrix()  # wxyz -> xyzw
            T[:3, 3] = p
            assert T @ nozzle_to_tip == pytest.approx(path.contact_tips[i], abs=1e-4), (label, i)
            reached += 1
        assert reached > 0


def test_placement_heat_map_from_a_study(tmp_path):
    """A study.json with a placement section: one cell per placement, coloured red (0) to
    green (best), lying on the base's mount plane; without one the layer is skipped."""
    case = weldcpp.load_case(weldcpp.cases.bundled()[3])
    base = case.bases["B"]  # on the plate: a plane mount
    grid = {"u_m": [-0.05, 0.0, 0.05], "v_m": [-0.05, 0.0, 0.05], "values": [[0, 1, 2], [1, 2, 3], [2, 3, 4]]}
    (tmp_path / "study.json").write_text(json.dumps({"runs": [], "placement": [
        {"case": "case4", "robot": "ur_like", "base": "B", "grid": grid}]}))
    from weldcpp import cli

    assert cli.main(["view", "case4", "--robot", "ur_like", "--base", "B", "--seam", "1.2", "--study", str(tmp_path),
                     "--export", str(tmp_path / "p.html")]) == 0
    _, messages = decode((tmp_path / "p.html").read_text())
    (_, msg), = node_messages(messages, "/placement/cells", "PointCloudMessage")
    pts = np.asarray(msg["props"]["points"], float).reshape(-1, 3)
    rgb = np.asarray(msg["props"]["colors"]).reshape(-1, 3).astype(int)
    assert len(pts) == 9
    # On the plate's face at the base, 2 mm off it along the base's z (the surface normal).
    n = base.pose[:3, 2]
    assert (pts - base.pose[:3, 3]) @ n == pytest.approx(np.full(9, 0.002), abs=1e-5)
    red, green = rgb[0], rgb[-1]  # value 0 and the best, 4
    assert red[0] > red[1] and green[1] > green[0]
    # Without a placement section: the layer is skipped, said on stderr, the page still written.
    (tmp_path / "study.json").write_text(json.dumps({"runs": []}))
    assert cli.main(["view", "case4", "--robot", "ur_like", "--base", "B", "--seam", "1.2", "--study", str(tmp_path),
                     "--export", str(tmp_path / "q.html")]) == 0
    _, messages = decode((tmp_path / "q.html").read_text())
    assert not node_messages(messages, "/placement/cells")


def test_placement_heat_map_from_weldcpp_study_placement(tmp_path):
    """The heat map of a study.json written by `weldcpp study --placement` itself (its
    placement.sweeps[].robots[R].cells): one cell per placement of the robot's grid, at
    the world position the study gives it, on the tube the base is mounted on, coloured by
    the robot's own values (red 0, green the best)."""
    from placement_cases import TUBE_RADIUS_M, tube_seam
    from weldcpp import cli
    from weldcpp.viewer import placement_layer

    case = tube_seam(tmp_path)
    out = tmp_path / "study"
    assert cli.main(["study", case, "--placement", "--no-relaxed", "--no-plots", "--quiet", "--jobs", "1",
                     "--out", str(out)]) == 0
    sweep, = json.loads((out / "study.json").read_text())["placement"]["sweeps"]
    assert (sweep["base"], sweep["mount_kind"]) == ("A", "tube")
    mine = sweep["robots"]["ur_like"]["cells"]
    values = np.array([c["value"] for c in mine])
    assert values.min() == 0 < values.max(), "the test case should give placements that weld and some that do not"
    assert cli.main(["view", case, "--robot", "ur_like", "--base", "A", "--seam", "1", "--study", str(out),
                     "--export", str(tmp_path / "p.html")]) == 0
    _, messages = decode((tmp_path / "p.html").read_text())
    (_, msg), = node_messages(messages, "/placement/cells", "PointCloudMessage")
    pts = np.asarray(msg["props"]["points"], float).reshape(-1, 3)
    rgb = np.asarray(msg["props"]["colors"]).reshape(-1, 3).astype(int)
    assert len(pts) == len(mine) == len(sweep["u"]) * len(sweep["v"]) == 81
    # At the study's positions, lifted 2 mm along the base's z (the base on top of the tube: +z).
    study_xyz = np.array([c["xyz_m"] for c in mine])
    assert pts - [0.0, 0.0, 0.002] == pytest.approx(study_xyz, abs=1e-6)
    # On the mount surface (the case file's tube, not the study's numbers): at the tube's
    # radius from its axis, the 2 mm lift aside; along it within the tube, +-0.2 m of the
    # base; around it within +-30 deg of the top.
    radial = np.hypot(study_xyz[:, 0], study_xyz[:, 2])
    assert radial == pytest.approx(np.full(81, TUBE_RADIUS_M), abs=1e-5)
    assert np.all(np.abs(study_xyz[:, 1] + 0.5) <= 0.2 + 1e-6) and np.all(study_xyz[:, 1] < 0)
    around = np.degrees(np.arctan2(study_xyz[:, 0], study_xyz[:, 2]))
    assert around.min() == pytest.approx(-30.0, abs=1e-3) and around.max() == pytest.approx(30.0, abs=1e-3)
    # Coloured by the UR-like's values, not the PUMA-like's: red where 0, green at the best.
    assert (rgb == placement_layer.colours(values).astype(int)).all()
    red, green = rgb[values == 0], rgb[values == values.max()]
    assert (red[:, 0] > red[:, 1]).all() and (green[:, 1] > green[:, 0]).all()


def test_the_bodies_of_the_first_failure_are_highlighted(study_json, pages):
    """Replaying the page's colour updates up to the first failure's sample: the two bodies
    highlighted are the pair study.json names (a collision), and none where there is none."""
    from weldcpp.viewer.colours import HIGHLIGHT

    recs = vr.records(study_json)
    for label, page in pages.items():
        f = recs[label]["first_failure"]
        _, messages = decode(page)
        pts, verdicts = seam_samples(page)
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
        frame_t = [t for t, _ in node_messages(messages, "/robot/nozzle", "SetPositionMessage")]
        i = int(np.argmin(np.abs(s - f["s_m"]))) if f else 0
        colour = {}
        for t, m in messages:
            if m["type"] == "SceneNodeUpdateMessage" and "color" in m["updates"] and t <= frame_t[i] + 1e-9:
                colour[m["name"]] = tuple(m["updates"]["color"])
        lit = {n.split("/")[2] for n, c in colour.items() if c == HIGHLIGHT}
        if f and f["rule"] == "collision":
            assert lit == set(f["pair"]), (label, i, lit, f)
        elif verdicts[i] != "collision":
            assert lit == set(), (label, i, lit)
