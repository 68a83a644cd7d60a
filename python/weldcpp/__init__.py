"""weldcpp: can this robot, bolted here, weld these seams, and how well?

The C++ core (weldcpp._core) does the per-sample work; this package adds the bundled
robots, welding rules, case files, studies and the command line.
"""

from . import cases, placement, robots, tools
from ._core import CheckResult, CollisionPair, IkResult, Robot, Scene, load_mesh, posture_name
from .cases import load_case
from .closest import closest_feasible
from .evaluation import evaluate

__all__ = ["CheckResult", "CollisionPair", "IkResult", "Robot", "Scene", "cases", "closest_feasible", "evaluate",
           "load_case", "load_mesh", "placement", "posture_name", "robots", "tools"]
__version__ = "0.1.0"
