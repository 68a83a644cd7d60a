"""The committed URDF files are what urdf/make_urdf.py writes from the spec's tables."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_urdf_files_are_current():
    r = subprocess.run([sys.executable, ROOT / "urdf" / "make_urdf.py", "--check"], capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr


def test_urdf_cites_spec():
    for name in ("puma_like", "ur_like"):
        assert "spec/robots.md" in (ROOT / "urdf" / f"{name}.urdf").read_text()
