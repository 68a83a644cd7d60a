#!/usr/bin/env bash
# Set up a fresh clone: Debian packages (design.md), a virtual environment in .venv, and
# weldcpp with its test dependencies. Idempotent: a second run only rebuilds what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PACKAGES=(build-essential cmake ninja-build pkg-config libeigen3-dev liborocos-kdl-dev
  libfcl-dev liburdfdom-dev libassimp-dev libgtest-dev nlohmann-json3-dev
  chromium chromium-driver)  # the viewer's browser tests (headless Chromium)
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

# Python dependencies: reinstalled only when pyproject.toml changes.
deps_stamp=.venv/.weldcpp-deps
deps_hash=$(sha256sum pyproject.toml | cut -d' ' -f1)
if [ "$(cat "$deps_stamp" 2>/dev/null)" != "$deps_hash" ]; then
  echo "setup: installing Python dependencies"
  $PY -m pip install -q --disable-pip-version-check -U pip
  # Build requirements too: the package is built without isolation, against this venv.
  $PY -m pip install -q --disable-pip-version-check "scikit-build-core>=0.10" "pybind11>=2.12" numpy
  extras=$($PY - <<'PY'
import tomllib
with open("pyproject.toml", "rb") as f:
    p = tomllib.load(f)["project"]
print("\n".join(p["dependencies"] + p["optional-dependencies"]["test"]))
PY
)
  mapfile -t reqs <<<"$extras"
  $PY -m pip install -q --disable-pip-version-check "${reqs[@]}"
  echo "$deps_hash" >"$deps_stamp"
fi

# The package itself: rebuilt (incrementally, in build/) when a source file is newer than
# the last build.
built_stamp=.venv/.weldcpp-built
if [ ! -f "$built_stamp" ] || [ -n "$(find CMakeLists.txt pyproject.toml cmake cpp python urdf cases \
    -newer "$built_stamp" -type f 2>/dev/null | head -n 1)" ]; then
  echo "setup: building and installing weldcpp"
  touch "$built_stamp.new"
  $PY -m pip install -q --disable-pip-version-check --no-build-isolation --no-deps .
  mv "$built_stamp.new" "$built_stamp"
fi
