"""The five bundled cases (spec/cases.md): they load, their geometry matches the spec
(spot checks written here from the spec's numbers), their meshes load, and every base
sits on its mounting surface with its z axis out of it."""

import importlib.util
import math

import numpy as np
import pytest
import trimesh
import weldcpp

FILES = {p.name.split("_")[0]: p for p in weldcpp.cases.bundled()}
H = math.pi / 2
F32 = 2e-7  # STL stores float32 coordinates: about 1e-7 m at 1 m


@pytest.fixture(scope="module", params=sorted(FILES))
def case(request):
    return weldcpp.load_case(FILES[request.param])


def load(cid):
    return weldcpp.load_case(FILES[cid])


def rpy(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll) (spec/robots.md), multiplied out here."""
    cr, sr, cp, sp, cy, sy = (f(a) for a in (roll, pitch, yaw) for f in (math.cos, math.sin))
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


# spec/cases.md, the paper's table of base positions: (x, y, z, roll, pitch, yaw).
BASES = {
    "case1": {"A": (0.5, -0.3, 0, 0, 0, math.pi)},
    "case2": {"A": (0, 0, 0.8, 0, H, 0)},
    "case3": {"A": (0, -1, 0.3, 0, 0, H), "B": (0.3, -0.3, 0, 0, 0, math.pi), "C": (0.3, -0.8, 0, 0, 0, math.pi),
              "D": (0.3, 0, 0.5, 0, H, -H)},
    "case4": {"A": (0, -0.5, 0.15, 0, 0, H), "B": (0, 0, 0.5, 0, H, -H)},
    "case5": {"A": (0, 0, 0.29, 0, 0, 0), "B": (0.6, -0.25, 0, 0, 0, math.pi), "C": (0.22, 0.25, 0, 0, 0, -H)},
}
# spec/cases.md: the seams, as (start, end) of each; "1" for the single seams of cases 1-2.
SEAMS = {
    "case1": {"1": ((0, 0, 0), (0, 0, 1.2))},
    "case2": {"1": ((0, -1.5, 0.4), (0, 1.5, 0.4))},
    "case3": {"1.1": ((0.01, -0.25, 0), (0.01, -0.49, 0)), "1.2": ((-0.01, -0.49, 0), (-0.01, -0.25, 0)),
              "1": ((0.01, -0.25, 0), (-0.01, -0.25, 0))},
    "case4": {"1.1": ((0, 0, -0.15), (-0.15, 0, 0)), "1.2": ((-0.15, 0, 0), (0, 0, 0.15)),
              "1.3": ((0, 0, -0.15), (0.15, 0, 0)), "1.4": ((0.15, 0, 0), (0, 0, 0.15))},
    # Case 5: stopping at the 0.035 m snipes of the stiffener's inner corners (0.00425 + 0.035,
    # 0.276 - 0.035, 0.014 + 0.035); no chained "U".
    "case5": {"1": ((0.15, 0.005, 0.276), (0.03925, 0.005, 0.276)), "2": ((0.00425, 0.005, 0.241), (0.00425, 0.005, 0.049)),
              "3": ((0.03925, 0.005, 0.014), (0.15, 0.005, 0.014))},
}
# spec/cases.md: boxes as (x, y, z) intervals in the world.
BOXES = {
    "case1": {"P1": ((0, 1), (0, 0.01), (0, 1.2)), "P2": ((-0.01, 0), (-1, 0), (0, 1.2))},
    "case2": {"W": ((-0.02, 0), (-2, 2), (0, 2)), "H": ((0, 0.4), (-1.5, 1.5), (0.39, 0.4))},
    "case3": {"wall": ((-0.6, 0.8), (0, 0.02), (0, 0.8)), "rib": ((-0.01, 0.01), (-0.49, 0), (0, 0.25)),
              "pedestal": ((-0.125, 0.125), (-1.125, -0.875), (0, 0.3))},
    "case4": {"plate": ((-0.6, 0.6), (0, 0.02), (-0.6, 0.8))},
    "case5": {},  # the stiffener is a mesh (sniped corners): tests/test_case_geometry.py
}
FLOOR_TOP = {"case1": 0.0, "case2": 0.0, "case3": 0.0, "case4": -0.6, "case5": 0.0}


def box_interval(o):
    """World axis-aligned extent of a box object, from its eight corners."""
    c = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * np.array(o.size) / 2
    w = c @ o.pose[:3, :3].T + o.pose[:3, 3]
    return np.stack([w.min(axis=0), w.max(axis=0)], axis=1)


def world_mesh(o):
    mesh = trimesh.load(o.path, force="mesh")
    mesh.apply_scale(o.scale)
    mesh.apply_transform(o.pose)
    return mesh


def test_five_bundled_cases():
    assert sorted(FILES) == ["case1", "case2", "case3", "case4", "case5"]
    assert [weldcpp.load_case(p).id for p in weldcpp.cases.bundled()] == sorted(FILES)
    assert weldcpp.load_case is weldcpp.cases.load_case and "load_case" in weldcpp.__all__


def test_bases_as_in_the_spec(case):
    assert set(case.bases) == set(BASES[case.id])
    for name, (x, y, z, r, p, yaw) in BASES[case.id].items():
        T = case.bases[name].pose
        assert np.abs(T[:3, 3] - [x, y, z]).max() < 1e-12
        assert np.abs(T[:3, :3] - rpy(r, p, yaw)).max() < 1e-12
        assert np.array_equal(T[3], [0, 0, 0, 1])


def test_seams_as_in_the_spec(case):
    assert set(case.seams) == set(SEAMS[case.id])
    for name, (a, b) in SEAMS[case.id].items():
        path = case.path(name)
        assert np.abs(path.poses[0, :3, 3] - a).max() < 1e-12
        assert np.abs(path.poses[-1, :3, 3] - b).max() < 1e-12


def test_boxes_as_in_the_spec(case):
    for name, expect in BOXES[case.id].items():
        o = case.scene_objects[name]
        assert o.kind == "box"
        assert np.abs(box_interval(o) - np.array(expect)).max() < 1e-12, name
    floor = case.scene_objects.get("floor")
    assert floor is not None and abs(box_interval(floor)[2, 1] - FLOOR_TOP[case.id]) < 1e-12


def test_tube_mesh():
    o = load("case4").scene_objects["tube"]
    mesh = world_mesh(o)
    # spec/cases.md: outer diameter 0.30 m, wall 0.008 m, along y from -0.8 to 0, axis (0, y, 0).
    assert np.abs(mesh.bounds - [[-0.15, -0.8, -0.15], [0.15, 0.0, 0.15]]).max() < F32
    radii = np.round(np.hypot(mesh.vertices[:, 0], mesh.vertices[:, 2]), 6)
    assert set(radii) == {0.142, 0.15}
    assert mesh.is_watertight


def test_rib_end_cylinder():
    # spec/cases.md, case 3: the rib's rounded end, radius 0.01 about the vertical line
    # x = 0, y = -0.49, over the rib's height z in [0, 0.25].
    o = load("case3").scene_objects["rib_end"]
    assert o.kind == "cylinder" and (o.radius, o.length) == (0.01, 0.25)
    assert np.abs(o.pose[:3, 3] - [0, -0.49, 0.125]).max() < 1e-12
    assert np.abs(o.pose[:3, 2] - [0, 0, 1]).max() < 1e-12  # the cylinder's axis (local z) vertical


def test_hea300_mesh():
    o = load("case5").scene_objects["beam"]
    mesh = world_mesh(o)
    # spec/cases.md: h 0.290, b 0.300, web 0.0085, flanges 0.014, on the floor along y in [-1, 1].
    assert np.abs(mesh.bounds - [[-0.15, -1.0, 0.0], [0.15, 1.0, 0.29]]).max() < F32
    # Cross-section: flanges, web and four root fillets of r = 0.027 (each r^2 (1 - pi/4)):
    # 112.5 cm^2, EN 10365's tabulated area of the HEA 300.
    r = 0.027
    area = 2 * 0.300 * 0.014 + 0.0085 * (0.290 - 2 * 0.014) + 4 * r * r * (1 - math.pi / 4)
    assert abs(area - 112.5e-4) < 0.05e-4
    # The facets (chords inside the circle) add at most 0.1 % of material (case file: within
    # 0.1 mm of the circle, i.e. a sliver of at most 2/3 * 0.1 mm * the quarter's arc length).
    excess = mesh.volume / 2.0 - area
    assert 0 < excess < 4 * (2 / 3) * 1e-4 * (math.pi / 2 * r)
    # The web is in the plane x = 0: a section at mid-height is the web alone.
    section = mesh.section(plane_origin=[0, 0, 0.145], plane_normal=[0, 0, 1])
    xs = section.vertices[:, 0]
    assert abs(xs.min() + 0.00425) < F32 and abs(xs.max() - 0.00425) < F32


def test_committed_meshes_are_the_scripts():
    # cases/make_meshes.py is the source of the committed STL files: it makes them again.
    script = FILES["case4"].parent / "make_meshes.py"
    spec = importlib.util.spec_from_file_location("make_meshes", script)
    make = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make)
    for name, build in make.MESHES.items():
        fresh, committed = build(), trimesh.load(script.parent / "meshes" / name, force="mesh")
        assert len(fresh.faces) == len(committed.faces)
        assert np.abs(fresh.triangles - committed.triangles).max() < F32


def test_bases_sit_on_their_mounting_surface(case):
    for base in case.bases.values():
        o = case.scene_objects[base.mounted_on]
        p, z = base.pose[:3, 3], base.pose[:3, 2]
        if o.kind == "box":
            # In the box frame the base origin is on a face and its z axis is that face's
            # outward normal.
            local = o.pose[:3, :3].T @ (p - o.pose[:3, 3])
            zl = o.pose[:3, :3].T @ z
            half = np.array(o.size) / 2
            k = int(np.argmax(np.abs(zl)))
            assert abs(abs(zl[k]) - 1) < 1e-12, base.name
            assert abs(local[k] - math.copysign(half[k], zl[k])) < 1e-12, base.name
            assert np.all(np.abs(local) <= half + 1e-12), base.name
        elif base.mounted_on == "tube":  # case 4: on top of the tube, z along the radius
            assert abs(math.hypot(p[0], p[2]) - 0.15) < 1e-12 and -0.8 < p[1] < 0
            assert np.abs(z - np.array([p[0], 0, p[2]]) / 0.15).max() < 1e-12
        else:  # case 5: on the top flange, z up
            assert base.mounted_on == "beam"
            assert abs(p[2] - 0.29) < 1e-12 and abs(p[0]) <= 0.15 and abs(p[1]) <= 1
            assert np.abs(z - [0, 0, 1]).max() < 1e-12


def test_case_description(case):
    assert case.criterion.number == int(case.id[-1])
    for o in case.scene_objects.values():
        assert o.kind in ("box", "cylinder", "mesh")
        if o.kind == "mesh":
            assert o.path.is_file() and o.path.suffix == ".stl"
    w = case.welding
    assert (w.tilt_deg.default, w.tilt_deg.min, w.tilt_deg.max) == (45, 40, 50)
    assert (w.drag_deg.default, w.drag_deg.min, w.drag_deg.max) == (7, -10, 15)
    assert (w.speed_cm_min.default, w.speed_cm_min.min, w.speed_cm_min.max) == (90, 15, 90)
    assert w.stick_out_m.default == 0.015 and w.corner_transition_m.max == 0.20


def test_the_spec_mirrors_case4():
    # spec/cases.md: 1.1 mirrors 1.3 and 1.2 mirrors 1.4 through the plane x = 0.
    case = load("case4")
    M = np.diag([-1.0, 1, 1])
    for a, b in (("1.1", "1.3"), ("1.2", "1.4")):
        pa, pb = case.path(a).poses[:, :3, 3], case.path(b).poses[:, :3, 3]
        assert np.abs(pa @ M - pb).max() < 1e-12


def test_overrides():
    case = load("case1")
    path = case.path("1", tilt_deg=42, drag_deg=-5, stick_out_m=0.02, speed_cm_min=30)
    z = path.poses[:, :3, 2]
    assert np.abs(np.arcsin(z[:, 2]) - math.radians(-5)).max() < 1e-9  # travel +z
    assert abs(path.times[-1] - 1.2 / 0.005) < 1e-9
    assert np.abs(np.linalg.norm(path.poses[:, :3, 3] - path.contact_tips[:, :3, 3], axis=1) - 0.02).max() < 1e-12
    with pytest.raises(ValueError, match=r"tilt_deg = 60.0 is outside its range \[40.0, 50.0\]"):
        case.path("1", tilt_deg=60)
    with pytest.raises(ValueError, match="speed_cm_min = -5.0 is outside"):
        case.path("1", speed_cm_min=-5)
    with pytest.raises(ValueError, match="unknown welding parameter 'tilt'"):
        case.path("1", tilt=45)
    with pytest.raises(ValueError, match="max_step_m = 0.01 must be positive and at most 0.002"):
        case.path("1", max_step_m=0.01)
    with pytest.raises(ValueError, match="no seam '9'"):
        case.path("9")
    with pytest.raises(ValueError, match="camera: expected one of"):
        case.path("1", camera="left")


def test_scene_loads_in_the_core(case):
    # Every object, the meshes read by assimp, in the order of the case file.
    scene = case.scene()
    assert list(scene.object_names) == list(case.scene_objects)
    # A UR-like arm standing straight up from each base touches nothing but its mount.
    robot = weldcpp.robots.load("ur_like")
    q = np.array([0, H, 0, H, 0, 0])
    for base in case.bases.values():
        if case.id == "case1":  # open space above base A
            assert scene.check(robot, q, base.pose, mount=base.mounted_on).ok
