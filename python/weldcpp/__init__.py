"""weldcpp: can this robot, bolted here, weld these seams, and how well?

The C++ core (weldcpp._core) does the per-sample work; this package adds the bundled
robots, welding rules, case files, studies and the command line.
"""

from ._core import CheckResult, CollisionPair, Robot, Scene, load_mesh
from . import robots

__all__ = ["CheckResult", "CollisionPair", "Robot", "Scene", "load_mesh", "robots"]
__version__ = "0.1.0"
