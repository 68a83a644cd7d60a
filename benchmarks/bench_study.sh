#!/usr/bin/env bash
# The whole default study's wall time, this checkout against another build of weldcpp (a
# previous commit), run alternately in the same session so that both see the same load:
#
#   git worktree add /tmp/before <commit> && (cd /tmp/before && bash scripts/setup.sh)
#   bash benchmarks/bench_study.sh /tmp/before [ROUNDS] [-- extra weldcpp study arguments]
#
# Prints each run's wall time with `uptime`'s load beside it, then the ratio of the medians
# (before / after). Outputs go to a temporary folder. Default: 2 rounds, --jobs 2.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
before=${1:?usage: bench_study.sh BEFORE_CHECKOUT [ROUNDS] [-- study args]}
rounds=${2:-2}
shift $(( $# >= 2 ? 2 : 1 ))
[ "${1:-}" = "--" ] && shift
args=("$@")
[ ${#args[@]} -gt 0 ] || args=(--jobs 2)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

run() {  # run NAME CHECKOUT -> prints the wall time in seconds
  local t0 t1
  t0=$(date +%s.%N)
  (cd "$2" && .venv/bin/weldcpp study --quiet --out "$out/$1" "${args[@]}" >/dev/null)
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}'
}

declare -a tb ta
for r in $(seq "$rounds"); do
  load=$(uptime | sed 's/.*load average: //')
  tb+=("$(run before "$before")")
  ta+=("$(run after "$here")")
  printf 'round %d: before %6.1f s, after %6.1f s (load before the round: %s)\n' "$r" "${tb[-1]}" "${ta[-1]}" "$load"
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
mb=$(median "${tb[@]}")
ma=$(median "${ta[@]}")
printf 'median: before %.1f s, after %.1f s, ratio before/after %.2f (weldcpp study %s; %s cores)\n' \
  "$mb" "$ma" "$(awk -v a="$mb" -v b="$ma" 'BEGIN {print a / b}')" "${args[*]}" "$(nproc)"
