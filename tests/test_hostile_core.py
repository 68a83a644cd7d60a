"""issue 16, the C++ half: each hostile-input example of the issue as a regression test,
with the exception type and message checked. Calls that crashed or hung before run in a
forked child (tests/forked.py), so that a regression fails one test instead of killing the
runner. Expected values are hand-derived (shapes of empty batches, which argument is
wrong), never the code's own earlier output."""

import os
import re
import threading
import time

import numpy as np
import pytest
import weldcpp
from forked_core import run_forked
from weldcpp import _core

UR = weldcpp.robots.urdf_path("ur_like")
Q = np.array([0.1, -1.0, 1.2, -0.5, 1.1, 0.3])


def tool_pose(robot_name="ur_like"):
    return weldcpp.robots.load(robot_name).fk(Q)


def short_path(n=4):
    poses = np.stack([tool_pose()] * n)
    poses[:, 0, 3] += np.linspace(0.0, 0.002 * (n - 1), n)
    return poses, np.arange(n, dtype=float)


def raises_in_child(fn, error_type, pattern, timeout_s=30.0):
    out = run_forked(fn, timeout_s)
    assert out.kind == "error", f"expected {error_type}, got {out}"
    assert out.error_type == error_type, str(out)
    assert re.search(pattern, out.message), str(out)
    assert out.stderr == b"", f"the library printed: {out.stderr[:300]!r}"


# --- crashes ---------------------------------------------------------------------------

@pytest.mark.parametrize("margin", [np.inf, np.nan, -0.01])
def test_evaluate_path_margin_is_an_error_not_terminate(margin):
    # Was: std::terminate (SIGABRT), a C++ exception escaping a worker thread.
    def call():
        poses, times = short_path()
        _core.evaluate_path(weldcpp.robots.load("ur_like"), poses, times, np.eye(4), _core.Scene(), margin=margin)
    raises_in_child(call, "ValueError", r"^margin: expected a distance in metres in \[0, 1e\+06\], got")


@pytest.mark.parametrize("method, shape", [("fk", (0, 4, 4)), ("jacobian", (0, 6, 6)),
                                           ("gravity_torques", (0, 6))])
def test_empty_batches_return_empty_results(method, shape):
    # Was: link_poses aborted ("malloc(): invalid size"), jacobian corrupted the heap.
    out = run_forked(lambda: getattr(weldcpp.robots.load("puma_like"), method)(np.zeros((0, 6))).shape)
    assert out.kind == "ok" and out.value == shape, str(out)


def test_empty_batches_of_every_batch_call():
    def call():
        r = weldcpp.robots.load("ur_like")
        e = np.zeros((0, 6))
        poses = r.link_poses(e)
        q, valid = r.ik_batch(np.zeros((0, 4, 4)))
        s = r.singularity(e)
        return (sorted({a.shape for a in poses.values()}), r.inverse_dynamics(e, e, e).shape, q.shape,
                valid.shape, s["wrist"].shape, r.is_singular(e).shape, _core.Scene().check_batch(r, e).shape,
                len(poses) == len(r.link_names))
    out = run_forked(call)
    assert out.kind == "ok", str(out)
    assert out.value == ([(0, 4, 4)], (0, 6), (0, 8, 6), (0, 8), (0,), (0,), (0,), True)


def test_an_empty_path_is_an_error():
    with pytest.raises(ValueError, match="^poses: expected at least one pose, got an empty path"):
        _core.evaluate_path(weldcpp.robots.load("ur_like"), np.zeros((0, 4, 4)), np.zeros(0), np.eye(4))


def test_deeply_nested_xml_is_refused_not_a_crash():
    # Was: SIGSEGV at 50,000 levels (TinyXML recurses once per nested element).
    n = 50_000
    xml = "<robot name='x'>" + "<a>" * n + "</a>" * n + "</robot>"
    raises_in_child(lambda: _core.Robot.from_urdf_string(xml), "ValueError",
                    r"^<string>: XML nested deeper than 64 levels$")


# --- hangs -----------------------------------------------------------------------------

def loop_urdf() -> str:
    # Joint 1 hung under link 6: a kinematic loop.
    xml = UR.read_text()
    new = re.sub(r'<parent link="base_link"/>(\s*)<child link="link1"/>', r'<parent link="link6"/>\1<child link="link1"/>',
                 xml, count=1)
    assert new != xml
    return new


def test_kinematic_loop_is_refused_not_a_hang():
    # Was: from_urdf_string looped forever holding the GIL.
    raises_in_child(lambda: _core.Robot.from_urdf_string(loop_urdf()), "ValueError",
                    r"^<string>: links not connected to the root link 'base_link' \(a kinematic loop of joints\?\): "
                    r".*link1", timeout_s=20)


def test_more_than_one_chain_to_a_link_is_refused(capfd):
    xml = UR.read_text().replace(
        "</robot>", '<joint name="extra" type="fixed"><parent link="base_link"/><child link="link3"/></joint></robot>')
    with pytest.raises(ValueError, match=r"link 'link3' is the child of two joints \('extra' and 'joint3'\): more than "
                                         r"one chain leads to it"):
        _core.Robot.from_urdf_string(xml)
    assert capfd.readouterr() == ("", "")


# --- silently wrong answers ------------------------------------------------------------

def test_nan_mass_is_an_error_naming_link_and_element(capfd):
    xml = re.sub(r'(<link name="link3">\s*<inertial>\s*(?:<origin[^>]*>\s*)?)<mass value="[^"]*"',
                 r'\1<mass value="nan"', UR.read_text(), count=1)
    assert 'mass value="nan"' in xml
    with pytest.raises(ValueError, match=r"invalid URDF element \(urdfdom would drop it\): Inertial: mass \[nan\] is "
                                         r"not a float; Could not parse inertial element for Link \[link3\]"):
        _core.Robot.from_urdf_string(xml)
    assert capfd.readouterr() == ("", "")  # urdfdom's console_bridge output is captured


def test_nan_box_size_is_an_error_naming_link_and_element(capfd):
    xml = re.sub(r'<box size="[^"]*"', '<box size="nan 0.1 0.1"', UR.read_text(), count=1)
    link = re.findall(r'<link name="([^"]+)">', xml[:xml.index('size="nan')])[-1]
    with pytest.raises(ValueError, match=rf"Could not parse collision element for Link \[{link}\]"):
        _core.Robot.from_urdf_string(xml)
    assert capfd.readouterr() == ("", "")


def non_rotations():
    X = tool_pose()
    scaled, reflected, nearly, last = X.copy(), X.copy(), X.copy(), X.copy()
    scaled[:3, :3] *= 1.5
    reflected[:3, 0] *= -1  # orthonormal, det -1
    nearly[0, 0] += 1e-7  # beyond the 1e-9 tolerance
    last[3, 0] = 1e-12  # the last row must be exact
    return {"scaled": (scaled, "expected a rotation matrix"), "reflected": (reflected, "expected a rotation matrix .*det = -1$"),
            "off by 1e-7": (nearly, "expected a rotation matrix"), "last row": (last, r"expected the last row to be exactly \(0, 0, 0, 1\), got \(1e-12, 0, 0, 1\)")}


@pytest.mark.parametrize("kind", ["scaled", "reflected", "off by 1e-7", "last row"])
def test_ik_batch_refuses_non_rotations(kind):
    # Was: "valid" solutions whose FK is far from the pose.
    X, why = non_rotations()[kind]
    robot = weldcpp.robots.load("ur_like")
    poses = np.stack([tool_pose(), X])
    with pytest.raises(ValueError, match=rf"^poses\[1\]: {why}"):
        robot.ik_batch(poses)
    with pytest.raises(ValueError, match=rf"^pose: {why}"):
        robot.ik(X)
    with pytest.raises(ValueError, match=rf"^poses\[1\]: {why}"):
        _core.evaluate_path(robot, poses, np.arange(2.0), np.eye(4))
    with pytest.raises(ValueError, match=rf"^base_pose: {why}"):
        robot.fk(Q, X)


def test_a_rotation_within_1e_9_is_accepted():
    # An exact rotation about z, perturbed by 1e-12: well inside the tolerance.
    a = 0.3
    X = np.array([[np.cos(a), -np.sin(a), 0, 0.4], [np.sin(a), np.cos(a), 0, 0.1], [0, 0, 1, 0.3], [0, 0, 0, 1.0]])
    X[0, 0] += 1e-12
    robot = weldcpp.robots.load("ur_like")
    assert np.allclose(robot.fk(Q, X), X @ robot.fk(Q), atol=1e-9)


@pytest.mark.parametrize("method", ["singularity", "is_singular"])
def test_singularity_of_nan_joints_is_an_error(method):
    robot = weldcpp.robots.load("puma_like")
    q = Q.copy()
    q[4] = np.nan  # was: numbers, or False
    with pytest.raises(ValueError, match=r"^q: expected finite joint angles, got NaN or inf in row 0"):
        getattr(robot, method)(q)
    with pytest.raises(ValueError, match=r"^q: expected finite joint angles, got NaN or inf in row 2"):
        getattr(robot, method)(np.stack([Q, Q, q]))


@pytest.mark.parametrize("argument, value, expected", [
    ("singularity_margin_deg", np.nan, r"an angle in degrees in \[0, 90\], got nan"),
    ("singularity_margin_deg", -1.0, r"an angle in degrees in \[0, 90\], got -1"),
    ("jump_tol_deg", np.nan, r"an angle in degrees in \(0, 360\], got nan"),
    ("jump_tol_deg", 0.0, r"an angle in degrees in \(0, 360\], got 0"),
    ("spin_step_deg", np.inf, r"an angle in degrees in \[0.1, 180\], got inf"),
    ("spin_step_deg", 1e-300, r"an angle in degrees in \[0.1, 180\], got 1e-300"),
    ("threads", 100000, r"a count in \[0, 1024\]"),
    ("threads", -1, r"a count in \[0, 1024\] \(0: one per core\), got -1$"),  # was: TypeError, the signature
])
def test_evaluate_path_request_out_of_range(argument, value, expected):
    # Was: a NaN margin or tolerance switched its rule off; spin step 1e-300 asked for an
    # impossible allocation.
    poses, times = short_path()
    with pytest.raises(ValueError, match=rf"^{argument}: expected {expected}"):
        _core.evaluate_path(weldcpp.robots.load("ur_like"), poses, times, np.eye(4), free_spin=True,
                            **{argument: value})


@pytest.mark.parametrize("step", [5e-324, 1e-300, 1e-12])
def test_evaluate_path_time_steps_below_1_ns_name_times(step):
    # Was: "qd: expected finite joint angles, got NaN or inf" (the speeds over a 5e-324 s
    # step overflow), naming an internal array, not the argument.
    poses, _ = short_path()
    with pytest.raises(ValueError, match=rf"^times: expected steps of at least 1e-09 s, got times\[1\] - times\[0\] "
                                         rf"= {step:.6g}$"):
        _core.evaluate_path(weldcpp.robots.load("ur_like"), poses, np.arange(4) * step, np.eye(4))


def test_is_singular_margin_out_of_range():
    with pytest.raises(ValueError, match=r"^margin_deg: expected an angle in degrees in \[0, 90\], got nan"):
        weldcpp.robots.load("ur_like").is_singular(Q, np.nan)


@pytest.mark.parametrize("dtype, what", [(complex, "complex128"), (str, "<U"), (object, "object")])
def test_non_real_arrays_are_refused(dtype, what):
    # Was: complex silently lost its imaginary part; strings raised a TypeError that
    # printed the whole input.
    robot = weldcpp.robots.load("ur_like")
    q = np.zeros(6).astype(dtype)
    with pytest.raises(ValueError, match=rf"^q: expected real numbers \(a float or integer array\), got dtype {what}"):
        robot.fk(q)
    with pytest.raises(ValueError, match=r"^q: expected an array of numbers, got a list"):
        robot.fk([[0.0] * 6, [0.0] * 5])


# --- the library prints nothing: FCL's and Eigen's messages ------------------------------

def stl_triangle(path):
    path.write_text("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                    "endloop\nendfacet\nendsolid t\n")
    return path


def test_mesh_scale_1e300_is_refused_and_prints_nothing(tmp_path):
    # Was: "eigen: too many iterations in Jacobi transform." on stderr (FCL's OBB fit).
    mesh = str(stl_triangle(tmp_path / "t.stl"))
    raises_in_child(lambda: _core.Scene().add_mesh("m", mesh, scale=1e300), "ValueError",
                    r"t\.stl: scale: the scaled mesh reaches beyond 1000000 m")


@pytest.mark.parametrize("call, pattern", [
    (lambda s: s.add_box("b", np.full(3, 1e300), np.eye(4)), r"^box size: expected a length in metres in \(0, 1e\+06\]"),
    (lambda s: s.add_sphere("s", np.inf, np.eye(4)), r"^sphere radius: expected a length in metres"),
    (lambda s: s.add_cylinder("c", 0.1, np.nan, np.eye(4)), r"^cylinder length: expected a length in metres"),
    (lambda s: s.add_box("b", np.full(3, 0.1), np.diag([1, 1, 1, 1.0]) + np.eye(4, k=3) * 1e300),
     r"^pose: expected a translation within 1e\+06 m"),
])
def test_scene_values_out_of_range(call, pattern):
    with pytest.raises(ValueError, match=pattern):
        call(_core.Scene())


# --- threads ---------------------------------------------------------------------------

def test_scene_add_while_check_batch_runs_is_an_error():
    # Was: a heap-use-after-free (AddressSanitizer): add_* reallocated the objects that
    # check_batch was reading with the GIL released.
    robot = weldcpp.robots.load("ur_like")
    scene = _core.Scene()
    scene.add_box("floor", np.array([2.0, 2.0, 0.01]), np.diag([1, 1, 1, 1.0]) - np.eye(4, k=3) * 0.5)
    q = np.tile(Q, (400_000, 1))
    worker = threading.Thread(target=scene.check_batch, args=(robot, q))
    refused = None
    worker.start()
    i = 0
    while worker.is_alive() and refused is None:
        try:
            X = np.eye(4)
            X[0, 3] = 5.0 + i
            scene.add_sphere(f"s{i}", 0.1, X)
            i += 1
        except RuntimeError as e:
            refused = str(e)
        time.sleep(0.001)
    worker.join()
    assert refused is not None, "no add_* overlapped the check: make the batch longer"
    assert refused.startswith("Scene.add_sphere: the scene is being checked in another thread"), refused
    scene.add_sphere("after", 0.1, np.eye(4) + np.eye(4, k=3) * 9)  # allowed again once the check is over
    assert "after" in scene


# --- files that are not regular files ---------------------------------------------------

def test_a_fifo_or_device_as_mesh_or_urdf_is_refused_not_a_hang(tmp_path):
    # Was: opening a FIFO blocks until a writer comes, forever.
    fifo = tmp_path / "part.stl"
    os.mkfifo(fifo)
    raises_in_child(lambda: _core.Scene().add_mesh("m", str(fifo)), "ValueError",
                    r"part\.stl: the mesh file is not a regular file \(a device, FIFO, socket or folder\)",
                    timeout_s=20)
    raises_in_child(lambda: _core.Robot.from_urdf(str(fifo)), "ValueError",
                    r"part\.stl: the URDF file is not a regular file", timeout_s=20)
    raises_in_child(lambda: _core.load_mesh("/dev/zero"), "ValueError", r"^/dev/zero: the mesh file is not a regular",
                    timeout_s=20)
    raises_in_child(lambda: _core.Scene().add_mesh("m", str(tmp_path)), "ValueError", r"is not a regular file",
                    timeout_s=20)


def test_posture_label_out_of_range():
    # Was: 1000 wrapped to a uint8 and named a posture.
    assert _core.posture_name(5) == "S-E+W-"
    with pytest.raises(ValueError, match=r"^label: expected a closed-form posture label in 0..7, got 1000"):
        _core.posture_name(1000)


def test_a_mesh_of_degenerate_triangles_is_refused(tmp_path):
    # Was: loaded, a collision body that nothing can ever touch.
    mesh = tmp_path / "line.stl"
    mesh.write_text("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\n"
                    "endloop\nendfacet\nendsolid t\n")
    with pytest.raises(ValueError, match=r"line\.stl: every triangle of the mesh has zero area"):
        _core.Scene().add_mesh("m", str(mesh))


def test_inverse_dynamics_rates_out_of_range():
    # Found by test_array_properties: qd = 1e300 (finite) gave NaN torques.
    robot = weldcpp.robots.load("puma_like")
    qd = np.zeros(6)
    qd[0] = 1e300
    with pytest.raises(ValueError, match=r"^qd: expected a joint rate \(rad/s, rad/s\^2\) in \[-1e\+06, 1e\+06\], got 1e\+300"):
        robot.inverse_dynamics(Q, qd, np.zeros(6))


def test_a_mount_without_a_scene_is_refused():
    # issue 30: a mount name with no scene to name it in was ignored without a word.
    r = weldcpp.robots.load("ur_like")
    q = np.array([0.1, -1.0, 1.2, -0.4, 1.1, 0.2])
    poses = np.stack([r.fk(q)] * 2)
    with pytest.raises(ValueError, match=r"^mount: 'table' names a scene object, but no scene was given$"):
        _core.evaluate_path(r, poses, np.array([0.0, 0.1]), np.eye(4), None, mount="table")
    assert len(_core.evaluate_path(r, poses, np.array([0.0, 0.1]), np.eye(4), None)) > 0
