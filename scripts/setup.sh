#!/usr/bin/env bash
# Set up a fresh clone: Debian packages (design.md), a virtual environment in .venv, and
# weldcpp with what the CLI needs (pyproject's `dependencies`). `setup.sh --test` (run by
# scripts/test.sh) adds the test oracles: pyproject's `test` extra, GoogleTest and the
# headless Chromium of the viewer's browser tests. Idempotent: a second run only installs
# or rebuilds what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

with_tests=0
case "${1:-}" in
  "") ;;
  --test) with_tests=1 ;;
  *) echo "setup.sh: unknown option '$1' (expected none or --test)" >&2; exit 2 ;;
esac

APT_PACKAGES=(build-essential cmake ninja-build pkg-config libeigen3-dev liborocos-kdl-dev
  libfcl-dev liburdfdom-dev libassimp-dev nlohmann-json3-dev)
if [ "$with_tests" -eq 1 ]; then
  APT_PACKAGES+=(libgtest-dev  # the C++ suite (ctest)
    chromium chromium-driver)  # the viewer's browser tests (headless Chromium)
fi
missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

PYTHON=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv"
  "$PYTHON" -m venv .venv
fi
PY=.venv/bin/python
PIP=("$PY" -m pip --disable-pip-version-check)

# pip's lines that show progress (one per package), not its resolver's chatter.
pip_progress() { grep --line-buffered -E '^(Collecting|Installing collected|Successfully installed|ERROR)' || true; }

# Python dependencies: reinstalled only when pyproject.toml changes; the runtime set and
# the test extra each have their stamp, so that a runtime set-up after a test one (main.sh
# after test.sh) installs nothing.
deps_hash=$(sha256sum pyproject.toml | cut -d' ' -f1)
install_deps() {  # $1: the stamp, $2: "runtime" or "test"
  [ "$(cat "$1" 2>/dev/null)" != "$deps_hash" ] || return 0
  echo "setup: installing the Python dependencies ($2)"
  "${PIP[@]}" install -q -U pip
  local list reqs
  list=$("$PY" - "$2" <<'PY'
import sys, tomllib
with open("pyproject.toml", "rb") as f:
    p = tomllib.load(f)["project"]
# runtime: what the CLI needs, and what the package is built with (without isolation,
# against this venv); test: the oracles of the test suite.
build = ["scikit-build-core>=0.10", "pybind11>=2.12", "numpy"]
print("\n".join(build + p["dependencies"] if sys.argv[1] == "runtime" else p["optional-dependencies"]["test"]))
PY
)
  mapfile -t reqs <<<"$list"
  "${PIP[@]}" install --progress-bar off "${reqs[@]}" 2>&1 | pip_progress
  echo "$deps_hash" >"$1"
}
install_deps .venv/.weldcpp-deps runtime
if [ "$with_tests" -eq 1 ]; then
  install_deps .venv/.weldcpp-deps-test test
fi

# The package itself: rebuilt (incrementally, in build/) when a source file is newer than
# the last build. pip -v shows the build backend's output; of it, scikit-build-core's
# stages ("*** Building project with Ninja...") and ninja's "[12/80] Building CXX object"
# lines are printed, so that the few minutes of a first build show their progress; the
# whole log is kept in build/setup-install.log, and its end printed if the build fails.
built_stamp=.venv/.weldcpp-built
# (Also when its build directory, pyproject.toml's build-dir, is gone: scripts/test.sh
# builds the C++ tests there.)
if [ ! -f "$built_stamp" ] || [ ! -f build/python/CMakeCache.txt ] || [ -n "$(find CMakeLists.txt pyproject.toml cmake cpp python urdf cases \
    -newer "$built_stamp" -type f 2>/dev/null | head -n 1)" ]; then
  echo "setup: building and installing weldcpp"
  touch "$built_stamp.new"
  mkdir -p build
  log=build/setup-install.log
  set +e
  "${PIP[@]}" install -v --no-build-isolation --no-deps . 2>&1 | tee "$log" \
    | grep --line-buffered -E '^\s*(\*\*\* |\[[0-9]+/[0-9]+\] )'
  status=${PIPESTATUS[0]}
  set -e
  if [ "$status" -ne 0 ]; then
    echo "setup: building weldcpp failed (exit $status); the end of $log:" >&2
    tail -n 40 "$log" >&2
    exit "$status"
  fi
  mv "$built_stamp.new" "$built_stamp"
fi
