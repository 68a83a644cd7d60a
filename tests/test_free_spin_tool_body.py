"""The free spin of a general arm leaves the IK unsolved where the tool body (the last link,
the flange, the torch) is within the margin of the scene (evaluation_free_spin.cpp, issue
26): no state there could be feasible, and the arm's postures are defined on the other spin
candidates. Oracle: the reference path (plain DP, every pair to FCL's distance query, every
candidate solved, the blocked ones found by its plain check of the whole robot), on the
paper's third morphology along the bundled cases' seams: the same postures, sample by
sample. And the premise, from weldcpp's own full check at every IK solution of a pose: the
tool body's verdict does not depend on the joint angles."""

from __future__ import annotations

import numpy as np
import pytest
from weldcpp import _core, robots
from weldcpp.evaluation import case_of, scene_of

SEAMS = [("case1", "A", "1"), ("case3", "C", "1.2"), ("case4", "A", "1.2"), ("case4", "B", "1.4"), ("case5", "B", "1")]
TOOL_BODY = {"link6", "flange", "torch", "nozzle", "camera", "contact_tip", "weld_tip"}


def _tracks(case_id, base, seam, reference):
    c = case_of(case_id)
    b = c.bases[base]
    path = c.path(seam, camera="front")
    r = robots.load("wrist_offset", tool="contact_tip")
    return _core.evaluate_path(r, path.contact_tips, path.times, b.pose, scene_of(c), mount=b.mounted_on,
                               free_spin=True, spin_step_deg=20.0, threads=1, reference_collisions=reference)


@pytest.mark.parametrize(("case_id", "base", "seam"), SEAMS)
def test_the_postures_are_those_of_the_reference_path(case_id, base, seam):
    fast = {t["label"]: t for t in _tracks(case_id, base, seam, False)}
    plain = {t["label"]: t for t in _tracks(case_id, base, seam, True)}
    assert sorted(fast) == sorted(plain)
    assert any(t["interval"] is not None for t in plain.values())  # something to compare
    for label, b in plain.items():
        a = fast[label]
        assert a["interval"] == b["interval"], label
        np.testing.assert_allclose(a["q"], b["q"], atol=1e-9, equal_nan=True)
        np.testing.assert_allclose(a["spin"], b["spin"], atol=1e-12, equal_nan=True)
        np.testing.assert_array_equal(a["rules"], b["rules"])


def test_the_shortcut_only_skips_poses_where_the_tool_body_offends():
    # At poses of a seam's spin grid, a full check of the robot (any IK solution) finds a
    # tool-body pair within the margin wherever a seam's blocked candidates would be; the
    # count of those is most of the grid (what makes the shortcut worth it).
    c = case_of("case1")
    b = c.bases["A"]
    scene = scene_of(c)
    r = robots.load("wrist_offset", tool="contact_tip")
    path = c.path("1", camera="front")
    blocked = offends = reachable = 0
    for i in range(0, len(path.times), 25):
        for k in range(18):
            spin = np.radians(20 * k)
            Rz = np.eye(4)
            Rz[:2, :2] = [[np.cos(spin), -np.sin(spin)], [np.sin(spin), np.cos(spin)]]
            local = np.linalg.inv(b.pose) @ path.contact_tips[i] @ Rz
            sol = r.ik(local)
            if len(sol) == 0:
                continue
            reachable += 1
            checks = [scene.check(r, q, base_pose=b.pose, mount=b.mounted_on, report="all") for q in sol.q]
            tool_hit = [any((p.a in TOOL_BODY or p.b in TOOL_BODY) and not p.self_collision for p in res.pairs)
                        for res in checks]
            # The tool body's pose is the same for every solution: so is its verdict.
            assert len(set(tool_hit)) == 1
            offends += tool_hit[0]
            blocked += all(not res.ok for res in checks) and tool_hit[0]
    assert reachable > 50 and offends == blocked and offends > reachable / 2
