#!/usr/bin/env bash
# Set up with the test oracles (setup.sh --test: pyproject's `test` extra, GoogleTest,
# headless Chromium), then run every test: the C++ suite (ctest) and the Python suite (pytest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --test

# C++: the GoogleTest suite, built in the module's own build directory (pyproject.toml's
# build-dir: the core compiled once, Release, for both), and an installed copy of the core
# that the example consumer (examples/cpp) is built against by tests/test_cpp_consumer.py.
# The next `pip install` of setup.sh turns the tests off again in its configure step; their
# built files stay, so switching back costs only the configure.
build=build/python
cmake -S . -B "$build" -DWELDCPP_BUILD_TESTS=ON >/dev/null
cmake --build "$build"
cmake --install "$build" --component dev --prefix "$PWD/build/install" >/dev/null
(cd "$build" && ctest --output-on-failure)
# The same suite and a smoke test of the bindings under ASan/UBSan (issue 16).
bash scripts/asan.sh

export WELDCPP_INSTALL_PREFIX="$PWD/build/install"
# -rs: a skipped test (e.g. the browser tests on a machine without Chromium) says why in the output;
# --durations: the 20 slowest, to keep CI under its 30 minutes; -n auto: one worker per core
# (pytest-xdist; the tests write only to their tmp_path and the viewer takes a free port; on
# the 2-core CI machine 31 -> 15 minutes in fresh-clone CIs, 2026-12-22).
.venv/bin/python -m pytest -q -rs --durations=20 -n auto "$@"
