#!/usr/bin/env bash
# Instructions per full-model step, exactly repeatable: callgrind on
# build/instr_step (bench/instr_step.c) for 60 s and 120 s flights of the
# paper's hover; prints the difference divided by the extra steps.
# Usage: scripts/instr-per-step.sh [BUILD_DIR [ARG...]]  (ARG: key=value, or callback:
# the built-in controller as a user's callback, or batch=N: N vehicles in the batched step,
# per vehicle-step). QW_INSTR_T="T0 T1" sets the two durations (default "60 120"); the
# batched step's figure in docs/performance.md is QUADWIND_LANES=4 QW_INSTR_T="12 14"
# with batch=32 scenario.stats_t0=10 (the wind on from 10 s).
set -euo pipefail
B=${1:-build}
shift || true
exe="$B/instr_step"
[ -x "$exe" ] || { echo "instr-per-step: build $exe first (cmake --build $B)" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "instr-per-step: needs valgrind (apt-get install valgrind)" >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
count() {
  valgrind --tool=callgrind --error-exitcode=3 --callgrind-out-file="$tmp/cg.$1" "$exe" "$1" "${@:2}" >/dev/null 2>"$tmp/log.$1" ||
    { echo "instr-per-step: $exe $* failed:" >&2; grep -v '^==' "$tmp/log.$1" >&2; exit 2; }
  sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$tmp/log.$1"
}
read -r t0 t1 <<<"${QW_INSTR_T:-60 120}"
nv=1
for arg in "$@"; do case $arg in batch=*) nv=${arg#batch=} ;; esac; done
a=$(count "$t0" "$@"); b=$(count "$t1" "$@")
steps=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%d", (b - a) * 1000 + 0.5 }')  # dt 1 ms
per=$([ "$nv" -gt 1 ] && echo "vehicle-step" || echo "step")
echo "instructions per $per: $(( (b - a) / (steps * nv) ))  ($t0 s: $a, $t1 s: $b)"
