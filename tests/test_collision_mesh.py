"""CAD meshes for the scene: every format the issue names (written here by trimesh, or by
hand for Collada), units and up axis, bad input, a 1,000,000-triangle mesh, and bodies
wholly inside a closed mesh (FCL's meshes are hollow, design.md)."""

import json
import struct
import time

import numpy as np
import pytest
import trimesh
import weldcpp
from collision_oracle import pose
from collision_probe import probe

EXTENTS = np.array([0.4, 0.3, 0.2])
OFFSET = np.array([0.2, 0.15, 0.1])  # the box spans [0, EXTENTS]


def box_mesh():
    m = trimesh.creation.box(extents=EXTENTS)
    m.apply_translation(OFFSET)
    return m


def write_dae(path, vertices, faces, meter=1.0, up="Z_UP"):
    """A minimal Collada 1.4 file with its <unit meter=> and <up_axis>."""
    pos = " ".join(f"{v:.9g}" for v in np.asarray(vertices).ravel())
    idx = " ".join(str(i) for i in np.asarray(faces).ravel())
    n = len(vertices)
    path.write_text(f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="unit" meter="{meter}"/><up_axis>{up}</up_axis></asset>
  <library_geometries><geometry id="g" name="g"><mesh>
    <source id="p"><float_array id="pa" count="{3 * n}">{pos}</float_array>
      <technique_common><accessor source="#pa" count="{n}" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="{len(faces)}"><input semantic="VERTEX" source="#v" offset="0"/><p>{idx}</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
""")


def write(tmp_path, fmt):
    m = box_mesh()
    if fmt == "dae":
        path = tmp_path / "box.dae"
        write_dae(path, m.vertices, m.faces)
    elif fmt == "gltf":  # JSON with its buffer beside it
        files = m.export(file_type="gltf")
        for name, data in files.items():
            (tmp_path / name).write_bytes(data if isinstance(data, bytes) else data.encode())
        (path,) = [tmp_path / n for n in files if n.endswith(".gltf")]
        json.loads(path.read_text())
    else:
        file_type = {"stl_ascii": "stl_ascii", "ply_ascii": "ply"}.get(fmt, fmt)
        kw = {"encoding": "ascii"} if fmt == "ply_ascii" else {}
        path = tmp_path / ("box." + fmt.split("_")[0])
        data = m.export(file_type=file_type, **kw)
        path.write_bytes(data.encode() if isinstance(data, str) else data)
    return path


FORMATS = ["stl", "stl_ascii", "obj", "ply", "ply_ascii", "glb", "gltf", "dae"]


@pytest.mark.parametrize("fmt", FORMATS)
def test_every_format_loads_the_same_box(tmp_path, fmt):
    path = write(tmp_path, fmt)
    if fmt == "stl_ascii":
        assert path.read_bytes().startswith(b"solid")
    V, F, closed = weldcpp.load_mesh(path)
    assert len(F) == 12 and len(V) == 8  # vertices joined (STL repeats them per triangle)
    assert closed
    np.testing.assert_allclose(V.min(axis=0), 0.0, atol=1e-7)
    np.testing.assert_allclose(V.max(axis=0), EXTENTS, atol=1e-7)
    # And it collides where the box is: a ball 0.02 m beyond the top face, radius 0.01.
    s = weldcpp.Scene()
    s.add_mesh("box", path)
    robot = probe('<sphere radius="0.01"/>')
    res = s.check(robot, np.zeros(6), pose((0.2, 0.15, 0.2 + 0.02 + 0.01)), exact=True)
    assert res.min_distance == pytest.approx(0.02, abs=1e-6)


def test_pose_and_scale_place_the_mesh(tmp_path):
    path = write(tmp_path, "stl")
    s = weldcpp.Scene()
    s.add_mesh("box", path, pose((1.0, 0.0, 0.0), (0, 0, np.pi / 2)), scale=2.0)
    s.add_mesh("flat", path, pose((0.0, 3.0, 0.0)), scale=[1.0, 1.0, 0.5])
    robot = probe('<sphere radius="0.01"/>')
    # Scaled by 2 and turned 90 deg about z: x in [1 - 0.6, 1], top face at z = 0.4.
    res = s.check(robot, np.zeros(6), pose((0.7, 0.4, 0.4 + 0.05)), exact=True)
    assert res.nearest.b == "box" and res.min_distance == pytest.approx(0.04, abs=1e-6)
    res = s.check(robot, np.zeros(6), pose((0.2, 3.15, 0.1 + 0.03)), exact=True)
    assert res.nearest.b == "flat" and res.min_distance == pytest.approx(0.02, abs=1e-6)


def test_collada_in_millimetres_is_scaled_by_its_unit(tmp_path):
    m = box_mesh()
    path = tmp_path / "mm.dae"
    write_dae(path, m.vertices * 1000.0, m.faces, meter=0.001)
    V, _, _ = weldcpp.load_mesh(path)
    np.testing.assert_allclose(V.max(axis=0), EXTENTS, atol=1e-6)
    # A scale given by the caller multiplies the file's unit.
    V2, _, _ = weldcpp.load_mesh(path, scale=2.0)
    np.testing.assert_allclose(V2.max(axis=0), 2 * EXTENTS, atol=1e-6)


def test_stl_has_no_unit_the_scale_says_it(tmp_path):
    m = box_mesh()
    path = tmp_path / "mm.stl"
    path.write_bytes(trimesh.Trimesh(m.vertices * 1000.0, m.faces).export(file_type="stl"))
    V, _, _ = weldcpp.load_mesh(path)
    np.testing.assert_allclose(V.max(axis=0), 1000 * EXTENTS, rtol=1e-6)
    V, _, _ = weldcpp.load_mesh(path, scale=0.001)
    np.testing.assert_allclose(V.max(axis=0), EXTENTS, atol=1e-6)


def test_collada_keeps_its_up_axis(tmp_path):
    m = box_mesh()
    # Z_UP (what CAD tools write): the coordinates as they are, not turned Y-up.
    z = tmp_path / "z.dae"
    write_dae(z, m.vertices, m.faces, up="Z_UP")
    V, _, _ = weldcpp.load_mesh(z)
    np.testing.assert_allclose([V.min(axis=0), V.max(axis=0)], [[0, 0, 0], EXTENTS], atol=1e-7)
    # Y_UP: the file's up (+y) becomes the world's up (+z), right-handed: (x, y, z) -> (x, -z, y).
    y = tmp_path / "y.dae"
    write_dae(y, m.vertices, m.faces, up="Y_UP")
    V, _, _ = weldcpp.load_mesh(y)
    np.testing.assert_allclose(V.min(axis=0), [0, -EXTENTS[2], 0], atol=1e-7)
    np.testing.assert_allclose(V.max(axis=0), [EXTENTS[0], 0, EXTENTS[1]], atol=1e-7)


def test_urdf_mesh_collision_with_scale(tmp_path):
    # A robot body given as a mesh file in millimetres, with the URDF's scale (design.md).
    m = trimesh.creation.box(extents=(100.0, 100.0, 100.0))
    (tmp_path / "cube_mm.stl").write_bytes(m.export(file_type="stl"))
    xml = f'<mesh filename="{tmp_path / "cube_mm.stl"}" scale="0.001 0.001 0.001"/>'
    robot = probe(xml)
    s = weldcpp.Scene()
    s.add_box("slab", [2, 2, 0.1], pose((0, 0, -0.05)))
    res = s.check(robot, np.zeros(6), pose((0, 0, 0.05 + 0.007)), exact=True)
    assert not res.ok and res.pairs[0].distance == pytest.approx(0.007, abs=1e-6)


def test_body_wholly_inside_a_closed_mesh_is_a_collision(tmp_path):
    path = write(tmp_path, "stl")
    s = weldcpp.Scene()
    s.add_mesh("block", path)
    robot = probe('<sphere radius="0.02"/>')
    # The ball's centre 0.07 m under the top face: 0.05 m from the surface, wholly inside.
    res = s.check(robot, np.zeros(6), pose((0.2, 0.15, 0.13)), report="all")
    assert not res.ok
    assert res.pairs[0].distance == pytest.approx(-(0.07 - 0.02), abs=1e-6)
    # Just outside the same mesh: clear.
    assert s.check(robot, np.zeros(6), pose((0.2, 0.15, 0.2 + 0.02 + 0.011))).ok


def corrupt_files(tmp_path):
    out = {}
    out["unsupported"] = tmp_path / "part.xyz123"
    out["unsupported"].write_text("this is no mesh\n")
    truncated = tmp_path / "truncated.stl"  # binary STL claiming 1000 triangles, holding 1
    truncated.write_bytes(b"\0" * 80 + struct.pack("<I", 1000) + b"\0" * 50)
    out["truncated"] = truncated
    out["bad_xml"] = tmp_path / "broken.dae"
    out["bad_xml"].write_text("<?xml version='1.0'?><COLLADA><asset><unit meter='1'/>")
    out["bad_glb"] = tmp_path / "garbage.glb"
    out["bad_glb"].write_bytes(b"glTF" + bytes(range(256)) * 4)
    out["bad_index"] = tmp_path / "bad_index.obj"
    out["bad_index"].write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    return out


@pytest.mark.parametrize("kind", ["unsupported", "truncated", "bad_xml", "bad_glb", "bad_index"])
def test_unsupported_or_corrupt_file_raises(tmp_path, kind):
    path = corrupt_files(tmp_path)[kind]
    s = weldcpp.Scene()
    with pytest.raises(ValueError, match=str(path.name)):
        s.add_mesh("part", path)
    assert len(s) == 0
    with pytest.raises(ValueError, match="cannot read|no triangles"):
        weldcpp.load_mesh(path)


def test_non_finite_vertex_raises(tmp_path):
    path = tmp_path / "nan.obj"
    path.write_text("v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.raises(ValueError, match=r"nan\.obj: the mesh has a non-finite vertex"):
        weldcpp.Scene().add_mesh("part", path)


def test_missing_file_raises(tmp_path):
    path = tmp_path / "nowhere" / "part.stl"
    with pytest.raises(ValueError, match=r"part\.stl: cannot open mesh file \(missing"):
        weldcpp.Scene().add_mesh("part", path)


@pytest.mark.parametrize(
    "name, content",
    [
        ("zero.stl", b""),
        ("points.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\n"),
        ("lines.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n"),
        ("nofaces.ply", (b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                         b"property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"
                         b"0 0 0\n1 0 0\n0 1 0\n")),
    ],
)
def test_empty_mesh_raises(tmp_path, name, content):
    path = tmp_path / name
    path.write_bytes(content)
    with pytest.raises(ValueError, match=name.replace(".", r"\.") + ": .*(empty|no triangles|cannot read)"):
        weldcpp.Scene().add_mesh("part", path)


def test_bad_robot_mesh_names_the_link(tmp_path):
    robot = probe(f'<mesh filename="{tmp_path / "gone.stl"}"/>')
    with pytest.raises(ValueError, match="link 'link6'.*gone.stl"):
        weldcpp.Scene().check(robot, np.zeros(6))


def test_million_triangle_mesh(tmp_path):
    # A 500 x 1000 grid of quads (1,000,000 triangles) as binary STL, written with numpy.
    nx, ny = 500, 1000
    x, y = np.meshgrid(np.linspace(0, 1, nx + 1), np.linspace(0, 2, ny + 1), indexing="ij")
    z = 0.01 * np.sin(7 * x) * np.cos(5 * y)
    P = np.stack([x, y, z], axis=-1)
    a, b, c, d = P[:-1, :-1], P[1:, :-1], P[1:, 1:], P[:-1, 1:]
    tris = np.concatenate([np.stack([a, b, c], -2).reshape(-1, 3, 3), np.stack([a, c, d], -2).reshape(-1, 3, 3)])
    rec = np.zeros(len(tris), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    rec["v"] = tris
    path = tmp_path / "big.stl"
    with open(path, "wb") as f:
        f.write(b"\0" * 80 + struct.pack("<I", len(tris)))
        f.write(rec.tobytes())
    t0 = time.perf_counter()
    s = weldcpp.Scene()
    s.add_mesh("big", path)
    elapsed = time.perf_counter() - t0
    V, F, closed = weldcpp.load_mesh(path)
    assert len(F) == 1_000_000 and len(V) == (nx + 1) * (ny + 1) and not closed
    robot = probe('<sphere radius="0.01"/>')
    # Over the surface's highest point region: distance to the sampled surface from above.
    res = s.check(robot, np.zeros(6), pose((0.5, 1.0, 0.05)), exact=True)
    expected = np.min(np.linalg.norm(V - [0.5, 1.0, 0.05], axis=1)) - 0.01  # an upper bound (vertices)
    assert 0.0 < res.min_distance <= expected + 1e-9
    print(f"1,000,000-triangle STL: loaded and BVH built in {elapsed:.2f} s")


@pytest.mark.parametrize("gap", [0.004, 0.05, -0.01])
def test_robot_mesh_against_scene_mesh(tmp_path, gap):
    # Two axis-aligned cubes, both meshes (robot body from the URDF, scene object from a
    # file): the distance is the gap between facing faces; overlapping cubes are in contact.
    cube = tmp_path / "cube.obj"
    cube.write_text(trimesh.creation.box(extents=(0.1, 0.1, 0.1)).export(file_type="obj"))
    robot = probe(f'<mesh filename="{cube}"/>')
    s = weldcpp.Scene()
    s.add_mesh("block", write(tmp_path, "stl"))  # spans [0, EXTENTS]
    res = s.check(robot, np.zeros(6), pose((EXTENTS[0] + 0.05 + gap, 0.15, 0.1)), exact=True)
    assert res.min_distance == pytest.approx(max(gap, 0.0), abs=1e-6)
    assert res.ok == (gap >= 0.01)
