"""Issue 30: a small, well-formed set of controller files for check_seam (the bundled
ur_like URDF, a scene of a few objects, a 20-row path), written by hand so that the
hostile tests and the property tests need neither `weldcpp export` nor the Python core
(scripts/asan.sh runs them against the sanitized check_seam), and the check_seam to run.

The verdicts do not matter here (exit 0 or 1): what the files' readers do with bad
input does."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import weldcpp

HEADER = "t,x,y,z,qx,qy,qz,qw"
MESH = weldcpp.cases.bundled()[3].parent / "meshes" / "case4_tube.stl"


def scene() -> dict:
    return {
        "format": "weldcpp-scene/1",
        "robot": {"base": {"xyz_m": [0.0, 0.0, 0.0], "quat_xyzw": [0.0, 0.0, 0.0, 1.0]}, "mount": "floor",
                  "tool": "weld_tip"},
        "objects": [
            {"name": "floor", "kind": "box", "size_m": [2.0, 2.0, 0.02], "pose": {"xyz_m": [0.0, 0.0, -0.01]}},
            {"name": "plate", "kind": "box", "size_m": [0.3, 0.3, 0.01], "workpiece": True,
             "pose": {"xyz_m": [0.5, 0.0, 0.1], "quat_xyzw": [0.0, 0.0, 0.0, 1.0]}},
            {"name": "post", "kind": "cylinder", "radius_m": 0.05, "length_m": 0.5, "workpiece": False,
             "pose": {"xyz_m": [-0.5, 0.5, 0.25]}},
            {"name": "ball", "kind": "sphere", "radius_m": 0.05, "pose": {"xyz_m": [0.0, -0.6, 0.3]}},
            {"name": "tube", "kind": "mesh", "path": str(MESH), "scale": 1.0, "workpiece": True,
             "pose": {"xyz_m": [3.0, 3.0, 0.0]}},
        ],
        "check": {"margin_m": 0.01, "singularity_margin_deg": 6.0, "jump_tol_deg": 10.0, "free_spin": False,
                  "spin_step_deg": 10.0, "spin_objective": "longest_run", "threads": 1},
    }


def path_lines(rows: int = 20) -> list[str]:
    """The header, then `rows` samples 1 mm apart along x, the tool pointing down."""
    return [HEADER] + [f"{0.1 * i!r},{0.45 + 0.001 * i!r},0.05,0.2,1.0,0.0,0.0,0.0" for i in range(rows)]


def check_seam_binary(request) -> Path:
    """WELDCPP_CHECK_SEAM (scripts/asan.sh: the sanitized build), else the one beside the
    `example` fixture's fk_example (tests/conftest.py builds it against the installed core)."""
    given = os.environ.get("WELDCPP_CHECK_SEAM")
    return Path(given) if given else request.getfixturevalue("example").parent / "check_seam"


def run(check_seam, scene_file, path_file, out, *options, timeout=60):
    urdf = weldcpp.robots.urdf_path("ur_like")
    return subprocess.run([check_seam, *options, urdf, scene_file, path_file, out], capture_output=True,
                          check=False, timeout=timeout)
