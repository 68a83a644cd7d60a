"""weldcpp: can this robot, bolted here, weld these seams, and how well?

The C++ core (weldcpp._core) does the per-sample work; this package adds the bundled
robots, welding rules, case files, studies and the command line.
"""

from . import cases, robots
from ._core import Robot
from .cases import load_case

__all__ = ["Robot", "cases", "load_case", "robots"]
__version__ = "0.1.0"
