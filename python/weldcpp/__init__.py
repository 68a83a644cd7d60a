"""weldcpp: can this robot, bolted here, weld these seams, and how well?

The C++ core (weldcpp._core) does the per-sample work; this package adds the bundled
robots, welding rules, case files, studies and the command line.
"""

from . import cases, robots
from ._core import IkResult, Robot, posture_name
from .cases import load_case

__all__ = ["IkResult", "Robot", "cases", "load_case", "posture_name", "robots"]
__version__ = "0.1.0"
