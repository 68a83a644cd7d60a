"""``weldcpp view ... --export FILE.html``: one run as a self-contained page. viser's own
scene serialisation (StateSerializer.as_html) records the scene and the robot moving
along the seam and inlines them, with viser's client, into one HTML file that plays
without a server and without internet. A small overlay adds the title and the legend."""

from __future__ import annotations

import contextlib
import html
import io
from pathlib import Path

import numpy as np

from ..atomic import write_text
from ..file_names import run_stem, safe_name
from . import colours, placement_layer
from .camera import camera_view
from .run import ViewRun
from .scene import RunScene

MAX_FRAMES = 200  # recorded robot poses: enough for a smooth replay, small enough a file


def frame_samples(run: ViewRun, max_frames: int = MAX_FRAMES) -> np.ndarray:
    """The samples recorded as frames: all of them up to max_frames, else evenly spaced,
    the last one included."""
    n = run.samples
    return np.arange(n) if n <= max_frames else np.unique(np.linspace(0, n - 1, max_frames).round().astype(int))


def _overlay(run: ViewRun, note: str | None) -> str:
    p, f = run.posture, run.posture.first_failure
    title = (f"{run.case.id} {run.robot} base {run.base} seam {run.seam} camera {run.camera}: posture {p.label}, "
             f"{'FEASIBLE' if p.feasible else 'infeasible'}, {100 * p.feasible_fraction:.1f} % of {run.samples} "
             f"samples" + (f"; first failure {f}" if f else ""))
    extra = f"<div>{html.escape(note)}</div>" if note else ""
    return ('<div id="weldcpp-overlay" style="position:fixed;left:8px;bottom:52px;z-index:1000;max-width:420px;'
            'background:rgba(255,255,255,0.9);padding:6px 8px;border-radius:4px;font-family:sans-serif;'
            f'font-size:12px;color:#222"><div style="font-weight:bold">{html.escape(title)}</div>'
            f'{colours.legend_html()}{extra}</div>')


def page(run: ViewRun, placement: list[dict] | None = None) -> str:
    """The page's HTML text (see the module docstring)."""
    import viser

    quiet = contextlib.redirect_stdout(io.StringIO())  # viser's banner: no server is offered here
    with quiet:
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        scene = RunScene(server.scene)
        scene.draw_case(run.case)
        scene.draw_run(run)
        note = placement_layer.draw(server.scene, placement, run) if placement is not None else None
        eye, target = camera_view(run)
        server.initial_camera.position = eye
        server.initial_camera.look_at = target
        server.initial_camera.up = (0.0, 0.0, 1.0)
        recording = server.get_scene_serializer()
        t = np.asarray(run.result.path.times)
        frames = frame_samples(run)
        for k, i in enumerate(frames):
            scene.show_sample(int(i))
            if k + 1 < len(frames):
                recording.insert_sleep(float(t[frames[k + 1]] - t[i]))
        text = recording.as_html()
    finally:
        with quiet:
            server.stop()
    end = text.rindex("</body>")
    return text[:end] + _overlay(run, note) + text[end:]


def export(run: ViewRun, out: str | Path, placement: list[dict] | None = None, root: str | Path | None = None) -> Path:
    """Write the page to ``out`` (atomically: no half-written file; under ``root``, if given)."""
    out = Path(out)
    if out.suffix.lower() not in (".html", ".htm"):
        raise ValueError(f"--export {out}: expected an .html file")
    if out.is_dir():
        raise ValueError(f"--export {out}: is a folder, expected an .html file")
    return write_text(out, page(run, placement), root)


def page_name(key: tuple) -> str:
    """The 3D page of a run key (case, robot, base, seam, camera) in a study's 3d/ folder."""
    case, robot, base, seam, camera = key
    return f"{run_stem(case, robot, base, seam)}_{safe_name(camera)}.html"  # issue 30: names are not paths


def export_study(study, out_dir: str | Path, progress=None) -> dict[tuple, str]:
    """One page per run of ``study`` (its best posture) in ``out_dir``/3d/; returns run key ->
    the page's path relative to ``out_dir`` (study.html links them)."""
    from ..study.plan import load_case_cached
    from .run import build_run

    links = {}
    torque_model = study.settings.get("torque_model", "static")
    for r in study.runs:
        key = (r["case"], r["robot"], r["base"], r["seam"], r["camera"])
        if not r["postures"]:
            continue  # the first pose has no IK solution: nothing to show
        run = build_run(load_case_cached(study.case_paths[r["case"]]), *key[1:], torque_model=torque_model)
        export(run, Path(out_dir) / "3d" / page_name(key), root=out_dir)
        links[key] = f"3d/{page_name(key)}"
        if progress:
            progress(1)
    return links


__all__ = ["export", "export_study", "frame_samples", "page", "page_name"]
