"""The paper's two robots, bundled as URDF files (spec/robots.md)."""

from __future__ import annotations

from pathlib import Path

from ._core import Robot

_URDF_DIR = Path(__file__).resolve().parent / "urdf"

# spec/robots.md: the paper's normalisation lengths L_arm for the criteria. They are not
# derivable from the DH table for the PUMA-like arm (0.793 < 0.42 + 0.38), so they are
# kept here rather than computed.
L_ARM = {"puma_like": 0.793, "ur_like": 0.735}


def names() -> list[str]:
    """Names of the bundled robots."""
    return sorted(L_ARM)


def urdf_path(name: str) -> Path:
    """Path of a bundled robot's URDF file."""
    if name not in L_ARM:
        raise ValueError(f"unknown robot {name!r}; bundled robots: {', '.join(names())}")
    return _URDF_DIR / f"{name}.urdf"


def load(name: str, tool: str = "weld_tip") -> Robot:
    """Load a bundled robot ("puma_like" or "ur_like") with the paper's L_arm."""
    robot = Robot.from_urdf(urdf_path(name), tool=tool)
    robot.l_arm = L_ARM[name]
    return robot
