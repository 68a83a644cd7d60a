"""Robot uncertainty parameters (issue 27, spec/uncertainty.md "Uncertain parameters"):
measured back from the collision model the engine builds (FCL distances, urdfdom's shapes)
and from the static torques, against hand computations on the nominal URDF read by
Pinocchio and ElementTree, not by weldcpp."""

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
import weldcpp
from test_ik_oracles import pin_q
from weldcpp import robot_uncertainty as ru
from weldcpp import robots

ALL_ROBOTS = robots.names()


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv("WELDCPP_CACHE", str(tmp_path / "cache"))


def _radii(urdf_text: str) -> dict:
    """(link, index) -> radius of every cylinder and sphere, read with ElementTree."""
    out = {}
    for link in ET.fromstring(urdf_text).iterfind("link"):
        for i, shape in enumerate(link.iterfind("collision/geometry/*")):
            if shape.tag in ("cylinder", "sphere"):
                out[(link.get("name"), i)] = float(shape.get("radius"))
    return out


def _model_radii(robot) -> dict:
    """The same, from the collision model the engine loaded (urdfdom's shapes)."""
    return {(link, i): s["size"][0] for link, shapes in robot.collision_geometry.items()
            for i, s in enumerate(shapes) if s["type"] in ("cylinder", "sphere")}


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_link_and_torch_radius_scales_reach_the_collision_model(name):
    nominal = _radii(robots.urdf_path(name).read_text())
    varied = _model_radii(robots.load(ru.variant(name, {"link_radius_scale": 0.9, "torch_radius_scale": 1.2})))
    assert set(varied) == set(nominal)
    arm = [k for k in nominal if k[0] not in ("torch", "nozzle", "camera")]
    tool = [k for k in nominal if k[0] in ("torch", "nozzle")]
    assert len(arm) >= 6 and len(tool) >= 2
    for k in arm:
        assert varied[k] == pytest.approx(0.9 * nominal[k], rel=1e-12), k
    for k in tool:
        assert varied[k] == pytest.approx(1.2 * nominal[k], rel=1e-12), k


def test_link_radius_scale_moves_an_fcl_distance_by_the_radius_change():
    """A box beside the UR-like base's vertical cylinder (radius r, axis z through the
    origin, read from the URDF): FCL's distance is x_face - r, then x_face - 0.9 r."""
    text = robots.urdf_path("ur_like").read_text()
    link = next(lk for lk in ET.fromstring(text).iterfind("link") if lk.get("name") == "base_link")
    r = float(link.find("collision/geometry/cylinder").get("radius"))
    xyz = [float(v) for v in link.find("collision/origin").get("xyz").split()]
    assert xyz[:2] == [0.0, 0.0]  # the base cylinder stands on the origin (its axis is z)
    scene = weldcpp.Scene()
    face = 0.6
    scene.add_box("block", np.array([0.2, 0.2, 0.05]), _translation(face + 0.1, 0.0, xyz[2]))
    q = np.array([np.pi, -np.pi / 2, 0, -np.pi / 2, 0, 0])  # the arm up and away from the block

    def base_distance(robot):
        res = scene.check(robot, q, margin=2.0, report="all", exact=True)
        return min(p.distance for p in res.pairs if p.a == "base_link" and p.b == "block")

    assert base_distance(robots.load("ur_like")) == pytest.approx(face - r, abs=1e-6)
    varied = robots.load(ru.variant("ur_like", {"link_radius_scale": 0.9}))
    assert base_distance(varied) == pytest.approx(face - 0.9 * r, abs=1e-6)


def _translation(x, y, z):
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def _payload_gravity(urdf_path, q) -> np.ndarray:
    """Hand computation of the payload's static torques, G_j = -sum_b m_b (z_j x (c_b - o_j)) . g,
    over the torch's and the hose's masses (the paper's arms: body 6, which holds the torch),
    with the joint frames and link frames placed by Pinocchio and the masses and centres of
    mass read from the URDF with ElementTree."""
    root = ET.parse(urdf_path).getroot()
    inertial = {lk.get("name"): lk.find("inertial") for lk in root.iterfind("link") if lk.find("inertial/mass") is not None}
    parent = {j.find("child").get("link"): j.find("parent").get("link") for j in root.iterfind("joint")}
    model = pin.buildModelFromUrdf(str(urdf_path))
    data = model.createData()
    pin.forwardKinematics(model, data, pin_q(model, q))
    pin.updateFramePlacements(model, data)
    axes = {j.get("name"): np.array([float(v) for v in (j.find("axis").get("xyz") if j.find("axis") is not None
                                                         else "1 0 0").split()])
            for j in root.iterfind("joint")}
    tau = np.zeros(6)
    bodies = set()
    for name in ("torch", "hose_package"):
        while name not in inertial:
            name = parent[name]
        bodies.add(name)
    for name in bodies:
        m = float(inertial[name].find("mass").get("value"))
        com = np.array([float(v) for v in inertial[name].find("origin").get("xyz").split()])
        tau += point_mass_gravity(model, data, axes, name, m, com)
    return tau


def point_mass_gravity(model, data, axes: dict, link: str, mass: float, com) -> np.ndarray:
    """G_j = -m (z_j x (c - o_j)) . g of a point mass at ``com`` in ``link``'s frame, over the
    joints that move it, on Pinocchio's placed frames (``axes``: joint name -> URDF axis)."""
    frame = data.oMf[model.getFrameId(link)]
    c = frame.rotation @ np.asarray(com, dtype=float) + frame.translation
    tau = np.zeros(6)
    # The joints that move this body: those whose subtree holds its parent joint.
    joint = model.frames[model.getFrameId(link)].parentJoint
    while joint > 0:
        o, z = data.oMi[joint].translation, data.oMi[joint].rotation @ axes[model.names[joint]]
        tau[joint - 1] -= mass * np.cross(z, c - o) @ np.array([0.0, 0.0, -9.81])
        joint = model.parents[joint]
    return tau


@pytest.mark.parametrize("name", ["puma_like", "ur_like", "ur10e", "crx10ia_l"])
def test_payload_mass_scale_changes_static_torques_by_the_payloads_share(name, rng):
    path = robots.urdf_path(name)
    nominal, heavier = robots.load(name), robots.load(ru.variant(name, {"payload_mass_scale": 1.2}))
    lo, hi = nominal.position_lower, nominal.position_upper
    for _ in range(20):
        q = rng.uniform(np.maximum(lo, -np.pi), np.minimum(hi, np.pi))
        expected = 0.2 * _payload_gravity(path, q)
        assert np.abs(expected).max() > 0.1  # the payload matters at this posture
        np.testing.assert_allclose(heavier.gravity_torques(q) - nominal.gravity_torques(q), expected, atol=1e-9)


def test_camera_offset_moves_the_camera_along_the_torch_axis():
    base = robots.load("puma_like")
    moved = robots.load(ru.variant("puma_like", {"camera_offset_m": -0.02}))
    (cam0,), (cam1,) = base.collision_geometry["camera"], moved.collision_geometry["camera"]
    # Both in the camera link's frame; the link itself moves: compare the link poses at q.
    q = np.array([0.3, -0.5, 0.4, 0.2, 0.6, -0.1])
    T0, T1 = base.link_poses(q)["camera"], moved.link_poses(q)["camera"]
    torch = base.link_poses(q)["torch"]
    np.testing.assert_allclose(T1[:3, 3] - T0[:3, 3], -0.02 * torch[:3, 2], atol=1e-12)
    np.testing.assert_allclose(T1[:3, :3], T0[:3, :3], atol=1e-12)
    assert np.array_equal(cam0["origin"], cam1["origin"])  # the box keeps its place on the camera link


def test_nominal_values_are_the_robot_itself_and_bad_values_are_refused():
    assert ru.variant("ur_like", {"link_radius_scale": 1.0}) is robots.info("ur_like")
    with pytest.raises(ru.UncertaintyError, match=r"link_radius_scale = 0.5 is outside its range \[0.8, 1.1\]"):
        ru.variant("ur_like", {"link_radius_scale": 0.5})
    with pytest.raises(ru.UncertaintyError, match="unknown robot parameter 'radius'.*link_radius_scale"):
        ru.variant("ur_like", {"radius": 0.9})


def test_a_variant_keeps_the_robots_name_and_metadata_but_loads_its_own_file():
    base, v = robots.info("crx10ia_l"), ru.variant("crx10ia_l", {"link_radius_scale": 0.85})
    assert (v.name, v.title, v.morphology, v.l_arm, v.group) == (base.name, base.title, base.morphology,
                                                                base.l_arm, base.group)
    assert not v.bundled and v.ref == str(v.path) and v.path != base.path
    # Written once per values: the same values give the same file.
    assert ru.variant("crx10ia_l", {"link_radius_scale": 0.85}).path == v.path
    # Every group declares the same names (spec/uncertainty.md: the same names for every robot).
    assert all(tuple(ru.parameters(n)) == ru.NAMES for n in ALL_ROBOTS)


def test_a_variant_of_a_urdf_with_relative_meshes_loads(tmp_path):
    # Was: the varied copy, written into the cache, kept "meshes/base.stl" relative to the
    # user's URDF, and the engine could not find it there.
    from newcomer_files import write_cell

    cell = write_cell(tmp_path / "my_cell")
    info = weldcpp.robot_uncertainty.variant(str(cell / "my_arm.urdf"), {"link_radius_scale": 0.9})
    assert info.path != cell / "my_arm.urdf"
    robot = weldcpp.robots.load(info, tool="flange")
    nominal = weldcpp.robots.load(str(cell / "my_arm.urdf"), tool="flange")
    # The copy names the user's own mesh; the arm's capsules shrank by the scale.
    [base] = robot.collision_geometry["base_link"]
    assert base["type"] == "mesh" and base["mesh_path"] == str(cell / "meshes" / "base.stl")
    varied = [g["size"][0] for g in robot.collision_geometry["forearm_link"] if g["type"] == "cylinder"]
    plain = [g["size"][0] for g in nominal.collision_geometry["forearm_link"] if g["type"] == "cylinder"]
    np.testing.assert_allclose(varied, np.multiply(plain, 0.9), rtol=1e-12)
