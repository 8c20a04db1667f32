#!/usr/bin/env bash
# The batched step's speed in one run: quadwind-bench --batch (each lane width, each core
# count, beside the single-vehicle step), and, when given the path of an outside speed
# anchor's `run` script that prints "l2f_steps_per_second: N", that anchor before and after,
# with the ratio of our best width on one core to the anchor's mean. docs/performance.md.
# Usage: scripts/bench-batch.sh [BUILD_DIR [ANCHOR_RUN [REPS]]]
set -euo pipefail
B=${1:-build} A=${2:-} R=${3:-7}
[ -x "$B/quadwind-bench" ] || { echo "bench-batch: build $B/quadwind-bench first" >&2; exit 2; }
anchor() { "$A" 3000000 double | sed -n 's/.*l2f_steps_per_second: \([0-9.e+]*\).*/\1/p'; }
a1=""; [ -n "$A" ] && a1=$(anchor)
out=$("$B/quadwind-bench" --reps "$R" --batch 64)
a2=""; [ -n "$A" ] && a2=$(anchor)
echo "$out"
if [ -n "$A" ]; then
  best=$(echo "$out" | awk '/^batch_width_[0-9]+_vehicle_steps_per_second/ { v = $2 } END { print v }')
  awk -v a="$a1" -v b="$a2" -v q="$best" 'BEGIN {
    m = (a + b) / 2; printf "anchor_steps_per_second: %.0f (mean of %.0f before and %.0f after)\n", m, a, b;
    printf "best_width_over_anchor_one_core: %.2f\n", q / m }'
fi
