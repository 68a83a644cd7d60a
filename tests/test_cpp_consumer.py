"""examples/cpp builds against the installed core (find_package(weldcpp)) and prints the
same FK and torques as Python."""

import subprocess

import numpy as np
import weldcpp


def test_consumer_prints_python_fk(example, robot_name, rng):
    robot = weldcpp.robots.load(robot_name)
    for q in rng.uniform(-np.pi, np.pi, (3, 6)):
        out = subprocess.run([example, weldcpp.robots.urdf_path(robot_name), *(f"{x:.17g}" for x in q)],
                             check=True, capture_output=True, text=True).stdout.split("\n")
        T = np.array([[float(x) for x in line.split()] for line in out[:4]])
        tau = np.array([float(x) for x in out[4].split()])
        np.testing.assert_allclose(T, robot.fk(q), atol=1e-15)
        np.testing.assert_allclose(tau, robot.gravity_torques(q), atol=1e-12)


def test_consumer_reports_bad_file(example):
    r = subprocess.run([example, "/no/such.urdf", *["0"] * 6], capture_output=True, text=True, check=False)
    assert r.returncode == 1 and "/no/such.urdf" in r.stderr
