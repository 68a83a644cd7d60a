#!/usr/bin/env bash
# Set up, then run the main job: the study of the five application cases (both robots,
# every base, seam and camera option); it writes results/ and prints the
# relative-performance table. Extra arguments go to `weldcpp study` (e.g. --jobs 2).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
exec .venv/bin/weldcpp study "$@"
