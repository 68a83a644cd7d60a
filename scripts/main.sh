#!/usr/bin/env bash
# Set up (runtime dependencies only: scripts/setup.sh), then run the main job: the study of
# the five application cases (the paper's three arms, every base, seam and camera option);
# it writes results/ and prints the relative-performance table. Extra arguments go to
# `weldcpp study`; the study runs on every core available (`--jobs $(nproc)`) unless they
# give --jobs.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=(--jobs "$(nproc)")
for a in "$@"; do
  case "$a" in --jobs|--jobs=*) jobs=() ;; esac
done
exec .venv/bin/weldcpp study "${jobs[@]}" "$@"
