"""Bad input raises a ValueError that names the problem; the library prints nothing."""

import numpy as np
import pytest
import weldcpp

UR = weldcpp.robots.urdf_path("ur_like")


def test_missing_file(capfd):
    with pytest.raises(ValueError, match="/no/such/robot.urdf: cannot open"):
        weldcpp.Robot.from_urdf("/no/such/robot.urdf")
    assert capfd.readouterr() == ("", "")


def test_malformed_urdf(tmp_path, capfd):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='r'><link name='a'/><joint name='j' type='revolute'>")
    with pytest.raises(ValueError, match="bad.urdf: not a valid URDF"):
        weldcpp.Robot.from_urdf(bad)
    assert capfd.readouterr() == ("", "")


def test_not_six_revolute(capfd):
    with pytest.raises(ValueError, match="has 4 revolute joints, expected 6"):
        weldcpp.Robot.from_urdf(UR, tool="link4")
    xml = UR.read_text().replace('name="joint3" type="continuous"', 'name="joint3" type="prismatic"')
    xml = xml.replace('<limit velocity="0.5235987755982988" effort="65.0"/>\n  </joint>\n  <link name="link4">',
                      '<limit lower="0" upper="1" velocity="1" effort="1"/>\n  </joint>\n  <link name="link4">')
    with pytest.raises(ValueError, match="joint 'joint3' is prismatic"):
        weldcpp.Robot.from_urdf_string(xml)
    assert capfd.readouterr() == ("", "")


def test_missing_limits():
    xml = UR.read_text().replace('<limit velocity="1.0471975511965976" effort="20.0"/>', "", 1)
    with pytest.raises(ValueError, match="joint 'joint4' needs <limit velocity= effort=>"):
        weldcpp.Robot.from_urdf_string(xml)


def test_unknown_tool():
    with pytest.raises(ValueError, match="unknown tool frame 'gripper'.*weld_tip"):
        weldcpp.Robot.from_urdf(UR, tool="gripper")


@pytest.mark.parametrize("shape", [(5,), (7,), (2, 5), (3, 6, 1), ()])
def test_wrong_shapes(shape):
    robot = weldcpp.robots.load("ur_like")
    q = np.zeros(shape)
    for f in (robot.fk, robot.jacobian, robot.gravity_torques, robot.link_poses):
        with pytest.raises(ValueError, match=r"q: expected shape \(6,\) or \(N, 6\), got"):
            f(q)


def test_nan_and_bad_base():
    robot = weldcpp.robots.load("puma_like")
    q = np.zeros(6)
    q[3] = np.nan
    for f in (robot.fk, robot.jacobian, robot.gravity_torques, robot.link_poses):
        with pytest.raises(ValueError, match="finite"):
            f(q)
    Q = np.zeros((4, 6))
    Q[2, 1] = np.inf
    with pytest.raises(ValueError, match="row 2"):
        robot.fk(Q)
    with pytest.raises(ValueError, match=r"base_pose: expected a \(4, 4\) pose"):
        robot.fk(np.zeros(6), base_pose=np.eye(3))
    with pytest.raises(ValueError, match=r"base_pose: expected a rotation matrix \(orthonormal, det \+1"):
        robot.gravity_torques(np.zeros(6), base_pose=np.diag([1.0, 1.0, -1.0, 1.0]))
    with pytest.raises(ValueError, match="l_arm"):
        robot.l_arm = -1.0


def test_non_contiguous_and_integer_input(rng):
    robot = weldcpp.robots.load("ur_like")
    Q = rng.uniform(-3, 3, (10, 12))[:, ::2]  # strided view
    assert not Q.flags.c_contiguous
    np.testing.assert_array_equal(robot.fk(Q), robot.fk(np.ascontiguousarray(Q)))
    np.testing.assert_array_equal(robot.gravity_torques(np.zeros(6, dtype=int)), robot.gravity_torques(np.zeros(6)))
