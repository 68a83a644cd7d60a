"""Where weldcpp keeps the files it derives from its inputs and can always write again
(case 3's or case 5's meshes at a parameter's value, a robot's URDF at a sensitivity
point): ``$WELDCPP_CACHE``, else ``$XDG_CACHE_HOME/weldcpp``, else ``~/.cache/weldcpp``.
Each user of it has a sub-folder of its own."""

from __future__ import annotations

import os
from pathlib import Path


def cache_root() -> Path:
    if os.environ.get("WELDCPP_CACHE"):
        return Path(os.environ["WELDCPP_CACHE"])
    home = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(home) / "weldcpp"


__all__ = ["cache_root"]
