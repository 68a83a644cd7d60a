"""examples/cpp builds against the installed core (find_package(weldcpp)) and prints the
same FK and torques as Python."""

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import weldcpp

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    prefix = os.environ.get("WELDCPP_INSTALL_PREFIX")
    if not prefix:
        # Not run through scripts/test.sh: install the core into a temporary prefix.
        build = tmp_path_factory.mktemp("core")
        prefix = str(tmp_path_factory.mktemp("prefix"))
        subprocess.run(["cmake", "-S", ROOT, "-B", build, "-DWELDCPP_BUILD_TESTS=OFF", f"-DCMAKE_INSTALL_PREFIX={prefix}"],
                       check=True, capture_output=True)
        subprocess.run(["cmake", "--build", build], check=True, capture_output=True)
        subprocess.run(["cmake", "--install", build, "--component", "dev"], check=True, capture_output=True)
    assert shutil.which("cmake")
    build = tmp_path_factory.mktemp("example")
    subprocess.run(["cmake", "-S", ROOT / "examples" / "cpp", "-B", build, f"-DCMAKE_PREFIX_PATH={prefix}"],
                   check=True, capture_output=True)
    subprocess.run(["cmake", "--build", build], check=True, capture_output=True)
    return build / "fk_example"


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
