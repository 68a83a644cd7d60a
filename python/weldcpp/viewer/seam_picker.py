"""``weldcpp view --seams WORKPIECE.step`` (issue 29): the STEP's parts and the candidate
fillet seams weldcpp.cad found on them, in viser, and a case file of the seams picked.

Drawn: every part tessellated (see-through grey), each candidate as a polyline with its id
as a label (blue where its corner faces free space, orange where it is closed), and round
it a thin tube, which is what a click hits: viser's line segments take no clicks, and a
line a few pixels wide would be hard to hit if they did. A picked seam's tube turns the
highlight colour. The panel lists the candidates (id, parts, length, kind, inside angle)
with a checkbox each; a checkbox and a click on the tube are the same state (a SeamPicks),
and "write case file" writes the picked seams with weldcpp.cad.write_case."""

from __future__ import annotations

import contextlib
import io
import math
import threading

import numpy as np
import trimesh

from . import colours
from .seam_picks import SeamPicks

ARC_STEP_RAD = math.radians(5)  # a polyline point every 5 deg of an arc: within 0.1 % of its radius
TUBE_SECTIONS = 12
LINE_THICKNESS_PX = 4.0


def seam_polyline(seam) -> np.ndarray:
    """(N, 3) points along a weldcpp.seams.Seam: a line's two ends, an arc every 5 deg."""
    points = []
    for segment in seam.segments:
        turn = segment.rotation_angle(0.0, segment.length)
        n = max(2, math.ceil(turn / ARC_STEP_RAD) + 1)
        p = segment.evaluate(np.linspace(0.0, segment.length, n))[0]
        points.append(p if not points else p[1:])  # a segment starts where the last one ended
    return np.concatenate(points)


def tube(points: np.ndarray, radius: float) -> trimesh.Trimesh:
    """A tube of ``radius`` round a polyline: one cylinder a piece, a sphere at each joint
    (so that a bend has no notch to click through)."""
    pieces = [trimesh.creation.cylinder(radius=radius, segment=points[i:i + 2], sections=TUBE_SECTIONS)
              for i in range(len(points) - 1) if np.linalg.norm(points[i + 1] - points[i]) > 1e-9]
    for p in points[1:-1]:
        ball = trimesh.creation.icosphere(subdivisions=1, radius=radius)
        ball.apply_translation(p)
        pieces.append(ball)
    return trimesh.util.concatenate(pieces)


def candidate_text(c) -> str:
    """One candidate on one line (a checkbox's hint)."""
    return (f"{c.id}: {c.base_part} / {c.edge_part}, {c.length:.3f} m, {c.kind}, {c.angle_deg:.0f} deg, "
            + ("its corner faces free space" if c.accessible else "its corner is closed: no torch reaches it"))


def candidates_table(candidates) -> str:
    """The candidates as the panel's markdown table: id, parts, length, kind, inside angle."""
    rows = ["| seam | parts (face / edge) | length m | kind | angle |", "|---|---|---|---|---|"]
    rows += [f"| {c.id}{'' if c.accessible else ' (closed)'} | {c.base_part} / {c.edge_part} | {c.length:.3f} | "
             f"{c.kind} | {c.angle_deg:.0f} deg |" for c in candidates]
    return "\n".join(rows)


class SeamPicker:
    """A viser server showing one STEP assembly's candidate seams; ``picks`` holds what is
    picked. ``tubes[id]`` is the clickable node of seam ``id``, ``boxes[id]`` its checkbox."""

    def __init__(self, server, picks: SeamPicks):
        from ..cad import triangles

        self.server, self.picks = server, picks
        self._lock = threading.RLock()
        scene = server.scene
        scene.set_up_direction("+z")
        lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
        for part in picks.parts:
            vertices, faces = triangles(part.solid)
            lo, hi = np.minimum(lo, vertices.min(axis=0)), np.maximum(hi, vertices.max(axis=0))
            scene.add_mesh_simple(f"/parts/{part.name}", vertices.astype(np.float32), faces.astype(np.uint32),
                                  color=colours.PART_COLOUR, opacity=colours.PART_OPACITY, flat_shading=True,
                                  side="double")
        size = float(np.linalg.norm(hi - lo))
        # A tube a few pixels wide at the view that shows the whole assembly: 0.4 % of its
        # diagonal, kept between 1.5 mm and 15 mm.
        self.tube_radius = min(max(0.004 * size, 0.0015), 0.015)
        self.tubes, self.boxes = {}, {}
        for c in picks.candidates:
            self._draw_seam(c)
        self._build_gui()
        eye = (lo + hi) / 2 + 1.2 * size * np.array([0.55, -0.7, 0.45])
        server.initial_camera.position = eye
        server.initial_camera.look_at = (lo + hi) / 2
        server.initial_camera.up = (0.0, 0.0, 1.0)

    def _draw_seam(self, c) -> None:
        scene = self.server.scene
        pts = seam_polyline(c.seam)
        colour = colours.SEAM_OPEN if c.accessible else colours.SEAM_CLOSED
        scene.add_line_segments(f"/seams/{c.id}/line", np.stack([pts[:-1], pts[1:]], axis=1).astype(np.float32),
                                colour, thickness=LINE_THICKNESS_PX, thickness_units="screen")
        m = tube(pts, self.tube_radius)
        handle = scene.add_mesh_simple(f"/seams/{c.id}/tube", m.vertices.astype(np.float32),
                                       m.faces.astype(np.uint32), color=colour, opacity=0.3)
        handle.on_click(lambda _event, seam_id=c.id: self.toggle(seam_id))
        self.tubes[c.id] = handle
        middle = pts[len(pts) // 2] + 3 * self.tube_radius * np.asarray(c.side, dtype=float)
        scene.add_label(f"/seams/{c.id}/label", c.id, position=middle)

    def _build_gui(self) -> None:
        gui, picks = self.server.gui, self.picks
        gui.configure_theme(control_width="large")
        gui.main_panel.dock_right()
        n = len(picks.candidates)
        gui.add_markdown(f"**{picks.step_file.name}**: {len(picks.parts)} part(s), {n} candidate seam(s). "
                         "Tick a seam, or click it in the view, to pick it.")
        gui.add_html(self._legend_html())
        gui.add_markdown(candidates_table(picks.candidates))
        # The checkboxes carry the ids only: viser's label column is narrow, and a whole
        # candidate in it wraps to four lines. The table above has the rest; the hint too.
        with gui.add_folder("picked seams"):
            for c in picks.candidates:
                box = gui.add_checkbox(c.id, False, hint=candidate_text(c))
                box.on_update(lambda _event, seam_id=c.id: self._from_box(seam_id))
                self.boxes[c.id] = box
        self.write_button = gui.add_button("write case file")
        self.write_button.on_click(lambda _event: self.write())
        self.status = gui.add_markdown(f"writes {picks.out}")

    @staticmethod
    def _legend_html() -> str:
        items = [(colours.SEAM_OPEN, "corner faces free space"), (colours.SEAM_CLOSED, "corner closed"),
                 (colours.SEAM_PICKED, "picked")]
        return '<div style="font-size:12px;line-height:1.5">' + "".join(
            f'<div><span style="display:inline-block;width:12px;height:12px;margin-right:6px;'
            f'background:{colours.hex_colour(rgb)}"></span>{text}</div>' for rgb, text in items) + "</div>"

    # --- the one state: checkbox, click and tube colour follow picks ------------------------

    def toggle(self, seam_id: str) -> bool:
        """A click on seam ``seam_id``'s tube; returns its new state."""
        with self._lock:
            return self._show(seam_id, self.picks.toggle(seam_id))

    def _from_box(self, seam_id: str) -> None:
        with self._lock:
            on = bool(self.boxes[seam_id].value)
            self.picks.set(seam_id, on)
            self._show(seam_id, on)

    def _show(self, seam_id: str, on: bool) -> bool:
        c = self.picks.candidate(seam_id)
        tube_handle = self.tubes[seam_id]
        tube_handle.color = colours.SEAM_PICKED if on else (colours.SEAM_OPEN if c.accessible else colours.SEAM_CLOSED)
        tube_handle.opacity = 1.0 if on else 0.3
        if bool(self.boxes[seam_id].value) != on:
            self.boxes[seam_id].value = on  # runs _from_box, which finds picks already so
        return on

    def write(self) -> bool:
        """The "write case file" button: the case file written, or why not, in the panel."""
        with self._lock:
            ok, text = self.picks.write_report()
            self.status.content = f"**{text}**" if ok else f"**not written**: {text}"
            return ok

    def close(self) -> None:
        self.server.stop()


def start(picks: SeamPicks, host: str = "127.0.0.1", port: int = 8080):
    """Start a viser server on ``host``:``port`` (the next free port when it is busy) showing
    ``picks``' candidates; returns (picker, the port it serves on)."""
    import viser

    with contextlib.redirect_stdout(io.StringIO()):  # viser's banner: weldcpp view prints its own line
        server = viser.ViserServer(host=host, port=port, verbose=False)
    try:
        return SeamPicker(server, picks), server.get_port()
    except BaseException:
        server.stop()
        raise


__all__ = ["SeamPicker", "candidate_text", "candidates_table", "seam_polyline", "start", "tube"]
