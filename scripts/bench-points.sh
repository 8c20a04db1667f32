#!/usr/bin/env bash
# A sweep of one flight a point (scenarios/campaigns/gains_fine.cfg, or the campaign given),
# flown one by one (QUADWIND_LANES=0) and with its points together in the batched step, in
# turns, REPS times each; prints each side's median wall time and their ratio.
# docs/performance.md, "Parameter points in a batch".
# Usage: scripts/bench-points.sh [BUILD_DIR [CAMPAIGN [REPS [JOBS]]]]
set -euo pipefail
B=${1:-build} C=${2:-scenarios/campaigns/gains_fine.cfg} R=${3:-3} J=${4:-$(nproc)}
[ -x "$B/quadwind" ] || { echo "bench-points: build $B/quadwind first" >&2; exit 2; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
one() {  # one campaign; prints its wall time in seconds
  local s e
  s=$(date +%s.%N)
  QUADWIND_LANES=$1 "$B/quadwind" sweep "$C" --jobs "$J" --out "$T/o$1" >/dev/null
  e=$(date +%s.%N)
  rm -rf "$T/o$1"
  awk -v s="$s" -v e="$e" 'BEGIN { printf "%.3f\n", e - s }'
}
a=() b=()
for ((i = 0; i < R; i++)); do
  a+=("$(one 0)")
  b+=("$(one 8)")
done
med() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
ma=$(med "${a[@]}") mb=$(med "${b[@]}")
echo "campaign: $C, $J jobs, median of $R"
echo "one_by_one_seconds: $ma"
echo "points_together_seconds: $mb"
awk -v a="$ma" -v b="$mb" 'BEGIN { printf "speedup: %.2f\n", a / b }'
