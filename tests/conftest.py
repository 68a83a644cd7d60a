import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import weldcpp

ROOT = Path(__file__).resolve().parents[1]
ROBOTS = ["puma_like", "ur_like"]


@pytest.fixture(autouse=True)
def meshes_anywhere(monkeypatch):
    """Issue 30 refuses a case file's mesh outside the case file's folder unless the user
    allows it. The suite's mutated case files live in temporary folders and point at the
    bundled meshes (or at FIFOs and /proc files, to test those checks): allowed here;
    tests/test_case_limits.py unsets it to test the rule itself."""
    monkeypatch.setenv("WELDCPP_ALLOW_OUTSIDE_MESHES", "1")


@pytest.fixture(params=ROBOTS)
def robot_name(request):
    return request.param


@pytest.fixture
def robot(robot_name):
    return weldcpp.robots.load(robot_name)


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)


@pytest.fixture(scope="session")
def example(tmp_path_factory):
    """examples/cpp built against the installed core (find_package(weldcpp)); the path of
    fk_example, beside it check_seam."""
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


@pytest.fixture
def good():
    """Case 4's file as plain data, to be mutated and written elsewhere (the mesh path made
    absolute): its parameters substituted at their nominals and the block removed, so that
    the tests of the schema see numbers (a file without parameters has no expressions)."""
    import yaml
    from weldcpp.case_expressions import substitute

    case4 = next(p for p in weldcpp.cases.bundled() if p.name.startswith("case4_"))
    data = yaml.safe_load(case4.read_text())
    nominals = {name: p["nominal"] for name, p in data.pop("parameters").items()}
    data = substitute(case4, data, nominals)
    data["scene"]["tube"]["path"] = str(case4.parent / data["scene"]["tube"]["path"])
    return data
