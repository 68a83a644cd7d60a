"""The run the viewer tests look at (issue 13: case 4, base A, seam 1.2), its study.json
and its exported page, made once per test module by the command line itself."""

from __future__ import annotations

import json
from pathlib import Path

from weldcpp import cli

CASE, ROBOT, BASE, SEAM, CAMERA = "case4", "ur_like", "A", "1.2", "front"
RUN = ["--robot", ROBOT, "--base", BASE, "--seam", SEAM, "--camera", CAMERA]


def study(out: Path, *extra: str) -> dict:
    """`weldcpp study` of the one run; its study.json."""
    assert cli.main(["study", CASE, "--robots", ROBOT, "--bases", BASE, "--seams", SEAM, "--cameras", CAMERA,
                     "--no-relaxed", "--quiet", "--out", str(out), *extra]) == 0
    return json.loads((out / "study.json").read_text())


def export(out: Path, *extra: str) -> str:
    """`weldcpp view ... --export`; the page's text."""
    assert cli.main(["view", CASE, *RUN, "--export", str(out), *extra]) == 0
    return out.read_text()


def records(data: dict) -> dict[str, dict]:
    """Posture label -> study.json record of the run."""
    return {r["posture"]: r for r in data["records"]
            if (r["case"], r["robot"], r["base"], r["seam"], r["camera"]) == (CASE, ROBOT, BASE, SEAM, CAMERA)}
