"""Draw a run into a viser scene (server.scene): the case's objects, the bases as frames,
the robot's links (their URDF collision shapes, one colour per link), the seam coloured
per sample by the posture's verdict, and the placement heat map when a study has one.
``show_sample`` moves the robot to a sample and highlights the bodies of a collision."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from . import colours
from .geometry import link_meshes, scene_object_mesh
from .run import ViewRun

SEAM_POINT_SIZE_M = 0.008
SEAM_THICKNESS_M = 0.004
BASE_AXES_M = 0.12


def wxyz(T: np.ndarray) -> np.ndarray:
    """viser's (w, x, y, z) quaternion of a pose (4, 4), or of each of (N, 4, 4) poses."""
    xyzw = Rotation.from_matrix(np.asarray(T)[..., :3, :3]).as_quat()
    return np.roll(xyzw, 1, axis=-1)


def seam_colours(run: ViewRun) -> np.ndarray:
    """(N, 3) uint8: each sample's verdict colour (weldcpp.viewer.colours)."""
    return np.array([colours.VERDICT_COLOURS[v] for v in run.verdicts], dtype=np.uint8)


@dataclass
class RunScene:
    """The scene nodes of one viewer: objects and bases (per case), robot and seam (per run)."""

    scene: object  # viser SceneApi
    objects: dict = field(default_factory=dict)  # scene object name -> mesh handle
    links: dict = field(default_factory=dict)  # link name -> frame handle
    shapes: dict = field(default_factory=dict)  # link name -> mesh handle
    run: ViewRun | None = None
    _highlighted: tuple = ()
    _wxyz: dict = field(default_factory=dict)  # link name -> (N, 4) orientations along the run

    def draw_case(self, case) -> None:
        self.scene.set_up_direction("+z")
        for name, o in case.scene_objects.items():
            m = scene_object_mesh(o)
            colour = colours.WORKPIECE_COLOUR if o.workpiece else colours.SCENE_COLOUR
            self.objects[name] = self.scene.add_mesh_simple(f"/scene/{name}", m.vertices.astype(np.float32),
                                                            m.faces.astype(np.uint32), color=colour,
                                                            flat_shading=True, side="double")
        for name, b in case.bases.items():
            self.scene.add_frame(f"/bases/{name}", axes_length=BASE_AXES_M, axes_radius=0.006,
                                 wxyz=wxyz(b.pose), position=b.pose[:3, 3])
            self.scene.add_label(f"/bases/{name}/label", f"base {name}", position=(0.0, 0.0, 0.05))

    def draw_run(self, run: ViewRun) -> None:
        """The robot (its links' collision shapes) and the seam of ``run``, replacing any
        earlier run's."""
        for h in list(self.links.values()):
            h.remove()
        self.links, self.shapes = {}, {}
        for link, mesh in link_meshes(run.model).items():
            frame = self.scene.add_frame(f"/robot/{link}", show_axes=False)
            self.links[link] = frame
            self.shapes[link] = self.scene.add_mesh_simple(f"/robot/{link}/shape", mesh.vertices.astype(np.float32),
                                                           mesh.faces.astype(np.uint32),
                                                           color=colours.link_colour(link))
        pts = run.seam_points.astype(np.float32)
        c = seam_colours(run)
        self.scene.add_line_segments("/seam/line", np.stack([pts[:-1], pts[1:]], axis=1),
                                     np.stack([c[:-1], c[:-1]], axis=1), thickness=SEAM_THICKNESS_M)
        self.scene.add_point_cloud("/seam/samples", pts, c, point_size=SEAM_POINT_SIZE_M, point_shape="circle",
                                   precision="float32")
        self.run = run
        self._highlighted = ()
        self._wxyz = {link: wxyz(run.link_poses[link]) for link in self.links}  # one call per link, not per sample
        self.show_sample(0)

    def show_sample(self, i: int) -> None:
        """Move the robot to sample ``i`` and highlight the two bodies of a collision there."""
        run = self.run
        poses = run.link_poses
        for link, frame in self.links.items():
            T = poses[link][i]
            frame.position = T[:3, 3]
            frame.wxyz = self._wxyz[link][i]
        hit = run.colliding(i)
        if hit != self._highlighted:
            for name in self._highlighted:
                self._colour(name, None)
            for name in hit:
                self._colour(name, colours.HIGHLIGHT)
            self._highlighted = hit

    def _colour(self, name: str, rgb) -> None:
        if name in self.shapes:
            self.shapes[name].color = rgb or colours.link_colour(name)
        elif name in self.objects:
            o = self.run.case.scene_objects[name]
            self.objects[name].color = rgb or (colours.WORKPIECE_COLOUR if o.workpiece else colours.SCENE_COLOUR)


__all__ = ["RunScene", "seam_colours", "wxyz"]
