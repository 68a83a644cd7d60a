#!/usr/bin/env bash
# Set up with the test oracles (setup.sh --test: pyproject's `test` extra, GoogleTest,
# headless Chromium), then run every test: the C++ suite (ctest) and the Python suite (pytest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --test

# C++: the core alone (no Python), its GoogleTest suite, and an installed copy that the
# example consumer (examples/cpp) is built against by tests/test_cpp_consumer.py.
cmake -S . -B build/cpp -G Ninja -DCMAKE_BUILD_TYPE=Release -DWELDCPP_BUILD_TESTS=ON \
  -DCMAKE_INSTALL_PREFIX="$PWD/build/install" >/dev/null
cmake --build build/cpp
cmake --install build/cpp --component dev >/dev/null
(cd build/cpp && ctest --output-on-failure)
# The same suite and a smoke test of the bindings under ASan/UBSan (issue 16).
bash scripts/asan.sh

export WELDCPP_INSTALL_PREFIX="$PWD/build/install"
# -rs: a skipped test (e.g. the browser tests on a machine without Chromium) says why in the output;
# --durations: the 20 slowest, to keep CI under its 30 minutes; -n auto: one worker per core
# (pytest-xdist; the tests write only to their tmp_path and the viewer takes a free port; on
# the 2-core CI machine 31 -> 15 minutes in fresh-clone CIs, 2026-12-22).
.venv/bin/python -m pytest -q -rs --durations=20 -n auto "$@"
