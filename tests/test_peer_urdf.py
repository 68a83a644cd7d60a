"""The bundled URDF files load in peer URDF libraries with the same FK (issue 2)."""

import numpy as np
import pinocchio as pin
import weldcpp
import yourdfpy
from test_statics import pinocchio_q


def test_yourdfpy_same_fk(robot, robot_name, rng):
    urdf = yourdfpy.URDF.load(str(weldcpp.robots.urdf_path(robot_name)), load_meshes=False)
    for q in rng.uniform(-np.pi, np.pi, (50, 6)):
        urdf.update_cfg(dict(zip(robot.joint_names, q)))
        poses = robot.link_poses(q)
        for link in ("link3", "flange", "camera", "weld_tip"):
            np.testing.assert_allclose(urdf.get_transform(link, "base_link"), poses[link], atol=1e-12)


def test_pinocchio_same_fk(robot, robot_name, rng):
    model = pin.buildModelFromUrdf(str(weldcpp.robots.urdf_path(robot_name)))
    data = model.createData()
    tip = model.getFrameId("weld_tip")
    for q in rng.uniform(-np.pi, np.pi, (50, 6)):
        pin.framesForwardKinematics(model, data, pinocchio_q(model, q))
        np.testing.assert_allclose(data.oMf[tip].homogeneous, robot.fk(q), atol=1e-12)
