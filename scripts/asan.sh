#!/usr/bin/env bash
# issue 16: the C++ suite (ctest) and a Python smoke test of the bindings under
# AddressSanitizer + UndefinedBehaviorSanitizer, in build/asan (Debug at -O1, so that it
# stays a few minutes). Run by scripts/test.sh after setup; any report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=$PWD/.venv/bin/python
SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# -g1: line tables for the reports, at a fraction of -g's compile time.
cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-g1 -DCMAKE_CXX_FLAGS="-O1 $SAN" \
  -DCMAKE_EXE_LINKER_FLAGS="$SAN" -DCMAKE_SHARED_LINKER_FLAGS="$SAN" -DCMAKE_MODULE_LINKER_FLAGS="$SAN" \
  -DWELDCPP_BUILD_TESTS=ON -DWELDCPP_BUILD_PYTHON=ON -DPython_EXECUTABLE="$PY" \
  -Dpybind11_DIR="$($PY -m pybind11 --cmakedir)" >/dev/null
cmake --build build/asan
(cd build/asan && ctest --output-on-failure)

# The bindings: the package's Python files beside the sanitized module, first on the path.
# Python itself is not instrumented: libasan is preloaded, with libstdc++ (the interpreter
# does not link it, and ASan's __cxa_throw interceptor needs it from the start), and leak
# checking is off (the interpreter keeps its objects until exit).
site=build/asan/site
rm -rf "$site"
cmake --install build/asan --component python --prefix "$site" >/dev/null
cp -r python/weldcpp/. "$site/weldcpp/"
mkdir -p "$site/weldcpp/data"
ln -s "$PWD/cases" "$site/weldcpp/data/cases"
export LD_PRELOAD="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libstdc++.so)"
export ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 PYTHONPATH="$PWD/$site"
"$PY" -c "import weldcpp._core as c, sys; sys.exit(0 if '/build/asan/site/' in c.__file__ else 'not the sanitized module: ' + c.__file__)"
# -n auto (pytest-xdist): the workers inherit LD_PRELOAD and PYTHONPATH, so each runs the sanitized module.
WELDCPP_HYPOTHESIS_EXAMPLES=240 "$PY" -m pytest -q -p no:cacheprovider -n auto tests/test_hostile_core.py tests/test_threads.py \
  tests/test_array_properties.py tests/test_robot_errors.py

# issue 30: check_seam (examples/cpp) built against the sanitized core, run on the
# controller files' hostile tests and property suites (scene JSON and path CSV, structural
# and byte-level). check_seam is the instrumented process here: pytest runs on the plain
# package (no preload), and leak checking is on; a sanitizer report exits 86, which the
# tests refuse (they accept 0, 1 and 2 only). 500 examples a suite (the plain suite runs
# 1,000) and not the 100,000-object scene: 2.6 min of CPU, 3.8 min at a load of 5.8
# (8.3 min with 1,000 and it, at a load of 7).
cmake --install build/asan --component dev --prefix build/asan/prefix >/dev/null
cmake -S examples/cpp -B build/asan/example -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-g1 \
  -DCMAKE_CXX_FLAGS="-O1 $SAN" -DCMAKE_EXE_LINKER_FLAGS="$SAN" -DCMAKE_PREFIX_PATH="$PWD/build/asan/prefix" >/dev/null
cmake --build build/asan/example
env -u LD_PRELOAD -u PYTHONPATH WELDCPP_CHECK_SEAM="$PWD/build/asan/example/check_seam" \
  WELDCPP_HYPOTHESIS_EXAMPLES=500 ASAN_OPTIONS=detect_leaks=1:exitcode=86 \
  UBSAN_OPTIONS=print_stacktrace=1:exitcode=86 \
  "$PY" -m pytest -q -p no:cacheprovider -n auto tests/test_controller_hostile.py tests/test_controller_properties.py \
  -k "not 100000"
