"""Pictures of a case (matplotlib 3D): the scene, the seams with travel arrows, the bases
with their axes (x red, y green, z blue)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib
import numpy as np

# A Figure without pyplot draws to files on any machine and leaves the user's backend alone.
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

from .case_input import CaseError, bounded
from .cases import Case, SceneObject

_BOX_FACES = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]


def _box_faces(size, pose) -> np.ndarray:
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * np.asarray(size) / 2
    world = corners @ pose[:3, :3].T + pose[:3, 3]
    return world[np.array(_BOX_FACES)]


def _cylinder_faces(radius, length, pose, n=48) -> np.ndarray:
    a = np.linspace(0, 2 * np.pi, n + 1)
    ring = np.stack([radius * np.cos(a), radius * np.sin(a), np.zeros_like(a)], axis=1)
    lo, hi = ring - [0, 0, length / 2], ring + [0, 0, length / 2]
    quads = np.stack([lo[:-1], lo[1:], hi[1:], hi[:-1]], axis=1)
    return quads @ pose[:3, :3].T + pose[:3, 3]


def _mesh_faces(path: Path, scale, pose) -> np.ndarray:
    import trimesh  # only pictures of mesh objects need it

    mesh = trimesh.load(path, force="mesh")
    if len(getattr(mesh, "faces", ())) == 0:
        raise ValueError("no triangles in the mesh file")
    tri = mesh.vertices[mesh.faces] * scale
    return tri @ pose[:3, :3].T + pose[:3, 3]


def _faces(o: SceneObject, case_file: Path) -> np.ndarray:
    if o.kind == "box":
        return _box_faces(o.size, o.pose)
    if o.kind == "cylinder":
        return _cylinder_faces(o.radius, o.length, o.pose)
    try:
        return _mesh_faces(o.path, o.scale, o.pose)
    except Exception as e:  # noqa: BLE001 - trimesh raises many types for a file it cannot read
        raise CaseError(bounded(f"{case_file}: scene.{o.name}.path: cannot read mesh file {o.path}: {e}")) from None


def _clip_to(faces: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Faces clamped into the view box: a 3 m floor would otherwise swamp a 0.5 m rib."""
    return np.clip(faces, lo, hi)


@dataclass(frozen=True)
class CasePicture:
    """One picture of a case: its file, and the bases' colours and notes (base name ->
    matplotlib colour, text), e.g. by a study's result; ``title`` replaces the default
    second title line."""

    out: str | Path
    base_colours: dict | None = None
    base_notes: dict | None = None
    title: str | None = None


def draw_case(case: Case, out: str | Path, dpi: int = 120, base_colours: dict | None = None,
              base_notes: dict | None = None, title: str | None = None) -> Path:
    """Draw a case into a PNG file ``out``; returns its path. ``base_colours``,
    ``base_notes`` and ``title`` as in :class:`CasePicture`."""
    return draw_case_pictures(case, [CasePicture(out, base_colours, base_notes, title)], dpi)[0]


def draw_case_pictures(case: Case, pictures: list[CasePicture], dpi: int = 120) -> list[Path]:
    """Draw several pictures of one case that differ in the bases' colours, notes and title
    only (the study's one per robot): the scene and seams are built once, then each picture
    adds its bases and title, is saved, and removes its bases again. Each file has the
    pixels that :func:`draw_case` gives it alone (tests/test_plots.py): building the
    scene, its axes and their ticks was a third of a picture (issue 11)."""
    seam_pts = {n: case.path(n).poses[:, :3, 3] for n in case.seams}
    key_pts = np.concatenate(list(seam_pts.values()) + [np.array([b.pose[:3, 3] for b in case.bases.values()])])
    lo, hi = key_pts.min(axis=0) - 0.3, key_pts.max(axis=0) + 0.3
    # Equal scales on the three axes, so that angles look like angles.
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2
    lo, hi = centre - half, centre + half

    fig = Figure(figsize=(8, 7))
    FigureCanvasAgg(fig)  # one renderer for every picture: its text layouts are cached
    ax = fig.add_subplot(projection="3d")
    # Draw in call order (scene, then seams, then bases): mplot3d's depth sort would bury
    # the seams, which lie on the faces, under the plates.
    ax.computed_zorder = False
    colours = matplotlib.colormaps["tab10"]
    for i, o in enumerate(case.scene_objects.values()):
        mounting = any(b.mounted_on == o.name for b in case.bases.values())
        # Meshes have many facets: their edges would paint them black.
        edges = (0, 0, 0, 0.15) if o.kind == "box" else "none"
        poly = Poly3DCollection(_clip_to(_faces(o, case.file), lo, hi), alpha=0.12 if mounting else 0.35,
                                facecolor=colours(i % 10), edgecolor=edges, linewidth=0.3)
        ax.add_collection3d(poly)
        ax.text(*np.clip(o.pose[:3, 3], lo, hi), o.name, fontsize=7, color="dimgray")

    for name, pts in seam_pts.items():
        ax.plot(*pts.T, color="red", linewidth=2.5)
        # Travel arrows: a few along the seam, pointing the way it is welded.
        idx = np.linspace(0, len(pts) - 2, 4).astype(int)[1:]
        d = pts[idx + 1] - pts[idx]
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        ax.quiver(*pts[idx].T, *d.T, length=0.08 * half, color="black", linewidth=1.5, arrow_length_ratio=0.6)
        # Label at the seam's start; a chain that starts like another seam gets its label later.
        ax.text(*pts[min(len(pts) - 1, len(pts) // 8)], f" {name}", color="darkred", fontsize=9)

    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.view_init(elev=case.spec.picture.elev_deg, azim=case.spec.picture.azim_deg)
    out = []
    for pic in pictures:
        bases = _draw_bases(ax, case, half, pic.base_colours or {}, pic.base_notes or {})
        try:
            second = pic.title or "seams red (arrows: travel), bases blue (axes x, y, z: red, green, blue)"
            ax.set_title(f"{case.id}: {case.title}\n{second}", fontsize=10)
            fig.savefig(pic.out, dpi=dpi, bbox_inches="tight")
        finally:
            for artist in bases:
                artist.remove()
        out.append(Path(pic.out))
    return out


def _draw_bases(ax, case: Case, half: float, base_colours: dict, base_notes: dict) -> list:
    """Each base's axes (x red, y green, z blue), its dot and its label; returns the artists."""
    artists = []
    for b in case.bases.values():
        origin, R = b.pose[:3, 3], b.pose[:3, :3]
        axes = [[origin, origin + 0.15 * half * R[:, k]] for k in range(3)]
        artists.append(ax.add_collection3d(Line3DCollection(axes, colors=["red", "green", "blue"], linewidths=2)))
        colour = base_colours.get(b.name, "blue")
        artists.append(ax.scatter(*origin, color=colour, s=25 if b.name not in base_colours else 120,
                                  edgecolors="black"))
        label = f"{b.name} {base_notes[b.name]}" if b.name in base_notes else b.name
        artists.append(ax.text(*(origin + 0.04 * (R[:, 0] + R[:, 2])), label, color=colour, fontsize=11,
                               weight="bold"))
    return artists
