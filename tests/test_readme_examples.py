"""The README's examples as a reader copies them (issue 28): the Python API tour runs as
written, and no `weldcpp study` example but the full study replaces results/ unasked."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def blocks(language: str, after: str = "") -> list[str]:
    text = README[README.index(after):] if after else README
    return re.findall(rf"```{language}\n(.*?)```", text, re.DOTALL)


def test_the_api_tour_runs_as_written(tmp_path):
    # Was: T_world_base, T, qd and qdd were used and never defined (NameError). The tour
    # names a user's my_arm.urdf: a copy of ur_like under that name stands in for it.
    urdf = (ROOT / "urdf" / "ur_like.urdf").read_text()
    assert urdf.count('<robot name="ur_like"') == 1
    (tmp_path / "my_arm.urdf").write_text(urdf.replace('<robot name="ur_like"', '<robot name="my_arm"'))
    (tmp_path / "tour.py").write_text(blocks("python", "## Python API")[0])
    r = subprocess.run([sys.executable, "tour.py"], cwd=tmp_path, capture_output=True, text=True, timeout=120,
                       check=False)
    assert r.returncode == 0, r.stderr


def test_study_examples_write_where_they_say():
    # Was: `weldcpp study case3 --bases C D ...` silently replaced the full study's results/.
    lines = [line.split("#")[0].strip() for b in blocks("sh") for line in b.splitlines()]
    studies = [line for line in lines if line.startswith("weldcpp study")]
    assert len(studies) >= 5
    for line in studies:
        assert line == "weldcpp study" or "--out " in line, line
    full = next(line for b in blocks("sh") for line in b.splitlines() if line.split("#")[0].strip() == "weldcpp study")
    assert "replaces results/" in full
