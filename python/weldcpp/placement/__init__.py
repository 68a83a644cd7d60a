"""Where to clamp the robot (spec/placement.md): the base moved along its mount, the
criterion over the neighbourhood of the paper's base, the optimum on the whole face
(CMA-ES), and how fragile each verdict is; run on Dask, resumable from an SQLite store.

- weldcpp.placement.mount: mount surfaces (box face, mesh face, tube) and "base" infeasibility
- weldcpp.placement.tasks: one task per (case, robot, placement, seam, camera), its key
- weldcpp.placement.neighbourhood: the grid, the figures, win/tie/loss, fragile cells
- weldcpp.placement.optimise: CMA-ES seeded at the best grid point
- weldcpp.placement.sweep: one (case, base) for any robots, each against a reference
- weldcpp.placement.report: table, JSON and heat map
"""

from .mount import Mount, base_overlaps, mount_of
from .sweep import PlacementSweep, RobotPlacement, sweep
from .tasks import PlacementTask, run_task, task_key

__all__ = ["Mount", "PlacementSweep", "PlacementTask", "RobotPlacement", "base_overlaps", "mount_of", "run_task",
           "sweep", "task_key"]
