"""The live viewer (``weldcpp view``): a viser server with the run's scene and the controls
the issue asks for, bound to the scene state the way viser's examples bind a GUI: robot,
base, seam, camera and posture dropdowns (postures with their feasible share), a sample
slider with play/pause along the tracked joint path, a readout of the current sample, and
the seam legend."""

from __future__ import annotations

import contextlib
import io
import threading
import time

import numpy as np

from .. import robots, study
from . import colours, placement_layer
from .camera import camera_view
from .run import ViewerError, ViewRun, build_run, posture_choices
from .scene import RunScene

FRAME_S = 0.05  # play: the slider moves in steps of the path's time, 20 per second


class Viewer:
    """A viser server showing one case; the dropdowns pick the run within it."""

    def __init__(self, server, run: ViewRun, placement: list[dict] | None = None):
        self.server, self.run, self.placement = server, run, placement
        self.scene = RunScene(server.scene)
        self.scene.draw_case(run.case)
        self._lock = threading.RLock()
        self._stop = threading.Event()
        self._build_gui()
        self._show_run(run)
        self._player = threading.Thread(target=self._play_loop, name="weldcpp-view-play", daemon=True)
        self._player.start()

    # --- GUI ---------------------------------------------------------------------------

    def _build_gui(self) -> None:
        gui, run = self.server.gui, self.run
        gui.configure_theme(control_width="large")
        # Docked, the panel takes its width from the canvas instead of floating over it:
        # the view's middle, where the default camera puts the seam and the robot, is then
        # the middle of what is seen.
        gui.main_panel.dock_right()
        gui.add_markdown(f"**{run.case.id}: {run.case.title}**")
        self.robot = gui.add_dropdown("robot", robots.names(), initial_value=run.robot)
        self.base = gui.add_dropdown("base", list(run.case.bases), initial_value=run.base)
        self.seam = gui.add_dropdown("seam", list(run.case.seams), initial_value=run.seam)
        self.camera = gui.add_dropdown("camera", list(study.CAMERAS), initial_value=run.camera)
        choices = posture_choices(run.result)
        self.posture = gui.add_dropdown("posture", list(choices), initial_value=next(iter(choices)))
        self.slider = gui.add_slider("sample", 0, max(run.samples - 1, 1), 1, 0)
        self.playing = gui.add_checkbox("play", False, hint="move the robot along its tracked joint path")
        self.summary = gui.add_markdown("")
        self.readout = gui.add_markdown("")
        gui.add_html(colours.legend_html())
        self.placement_note = gui.add_markdown("")
        for d in (self.robot, self.base, self.seam, self.camera):
            d.on_update(lambda _e: self._rerun())
        self.posture.on_update(lambda _e: self._pick_posture())
        self.slider.on_update(lambda _e: self._show_sample(int(self.slider.value)))

    def _rerun(self) -> None:
        with self._lock:
            try:
                run = build_run(self.run.case, self.robot.value, self.base.value, self.seam.value, self.camera.value)
            except ViewerError as e:
                # A choice with nothing to show (no IK at the first pose): a callback that
                # raised would leave the dropdowns on the new choice and the scene on the
                # old run with no word to the user. Say it, and say what is still drawn.
                self.summary.content = f"**{e}.** Still drawn: {self._run_summary(self.run)}"
                return
            choices = posture_choices(run.result)
            self.posture.options = list(choices)
            self.posture.value = next(iter(choices))
            self._show_run(run)

    def _pick_posture(self) -> None:
        with self._lock:
            choices = posture_choices(self.run.result)
            label = choices.get(self.posture.value)
            if label is None or label == self.run.posture.label:
                return
            p = next(p for p in self.run.result.postures if p.label == label)
            r = self.run
            self._show_run(ViewRun(r.case, r.robot, r.base, r.seam, r.camera, r.result, p))

    def _show_run(self, run: ViewRun) -> None:
        self.run = run
        with self.server.atomic():
            self.scene.draw_run(run)
            self.slider.max = max(run.samples - 1, 1)
            self.slider.value = 0
            self.summary.content = self._run_summary(run)
            self.placement_note.content = (placement_layer.draw(self.server.scene, self.placement, run)
                                           if self.placement is not None else "")
            eye, target = camera_view(run)
            self.server.initial_camera.position = eye
            self.server.initial_camera.look_at = target
            self.server.initial_camera.up = (0.0, 0.0, 1.0)
            self._show_sample(0)

    @staticmethod
    def _run_summary(run: ViewRun) -> str:
        p, f = run.posture, run.posture.first_failure
        return (f"{run.robot}, base {run.base}, seam {run.seam}, camera {run.camera}: posture **{p.label}** "
                f"{'FEASIBLE' if p.feasible else 'infeasible'}, {100 * p.feasible_fraction:.1f} % of "
                f"{run.samples} samples" + (f"; first failure {f}" if f else ""))

    def _show_sample(self, i: int) -> None:
        with self._lock:
            i = min(max(i, 0), self.run.samples - 1)
            self.scene.show_sample(i)
            self.readout.content = self.run.readout(i)

    # --- play ----------------------------------------------------------------------------

    def _play_loop(self) -> None:
        while not self._stop.wait(FRAME_S):
            if not self.playing.value:
                continue
            with self._lock:
                t = self.run.result.path.times
                j = int(np.searchsorted(t, t[int(self.slider.value)] + FRAME_S))
                j = j if j < len(t) else 0  # at the end, start over
                self.slider.value = j
                self._show_sample(j)

    def close(self) -> None:
        self._stop.set()
        self._player.join(timeout=2)
        self.server.stop()


def start(run: ViewRun, host: str = "127.0.0.1", port: int = 8080, placement: list[dict] | None = None):
    """Start a viser server on ``host``:``port`` (viser takes the next free port when it is
    busy) showing ``run``; returns (viewer, the port it serves on)."""
    import viser

    with contextlib.redirect_stdout(io.StringIO()):  # viser's banner: weldcpp view prints its own line
        server = viser.ViserServer(host=host, port=port, verbose=False)
    return Viewer(server, run, placement), server.get_port()


def serve_forever(viewer: Viewer) -> None:
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        pass
    finally:
        with contextlib.redirect_stdout(io.StringIO()):
            viewer.close()


__all__ = ["Viewer", "serve_forever", "start"]
