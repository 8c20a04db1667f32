#!/usr/bin/env bash
# lanes_test.sh QUADWIND SOURCE_DIR WORK_DIR: the campaign's lane width forced to each path
# (QUADWIND_LANES: 0 one vehicle at a time, 1, 2, 4, 8 the batched step's widths this
# processor has; at 1, no vector width, the campaign flies one by one, so l0 = l1 says only
# that; width 1 of the batch itself is checked against qw_step in test_batch); widths
# 2, 4 and 8 share the vector maths, so theirs equal each other byte for byte,
# and each statistic agrees with width 1 to 1e-9 relative. Exit 0 pass, 1 fail.
set -u
QW=$1 SRC=$2 W=$3
C=$SRC/tests/campaign
. "$SRC/tests/lib.sh"
for l in 0 1 2 4 8; do
  export QUADWIND_LANES=$l
  expect 0 "$QW" sweep "$C/threads.cfg" --jobs 2 --out l$l
done
unset QUADWIND_LANES
cmp -s l0/runs.csv l1/runs.csv || fail "width 1 and one by one differ: $(cmp l0/runs.csv l1/runs.csv | head -1)"
cmp -s l0/aggregate.csv l1/aggregate.csv || fail "aggregate.csv: width 1 and one by one differ"
# widths the processor lacks run at the best it has, so l2, l4 and l8 are batched whatever it
# is (threads.cfg has 6 seeds a point; one seed a point, below)
cmp -s l2/runs.csv l4/runs.csv || fail "widths 2 and 4 differ: $(cmp l2/runs.csv l4/runs.csv | head -1)"
cmp -s l4/runs.csv l8/runs.csv || fail "widths 4 and 8 differ: $(cmp l4/runs.csv l8/runs.csv | head -1)"
# near A B: every statistic of runs.csv B within 1e-9 relative of A's (1e-3 floor)
near() {
  awk -F, 'NR == FNR { if (FNR > 1) for (i = 10; i <= NF; i++) a[FNR, i] = $i; next }
    FNR > 1 { for (i = 10; i <= NF; i++) {
        x = $i + 0; y = a[FNR, i] + 0; d = x - y; if (d < 0) d = -d; s = y < 0 ? -y : y;
        if (s < 1e-3) s = 1e-3;
        if (d > 1e-9 * s) { printf "row %d column %d: %s against %s\n", FNR, i, $i, a[FNR, i]; bad = 1 } } }
    END { exit bad }' "$1" "$2"
}
# every value of width 4 (or the best width) against width 1
near l1/runs.csv l4/runs.csv || fail "width 4 strays from width 1 by more than 1e-9"
# one seed a point, and no two points that fly together (aero.case differs in what the
# vehicles of a batch share): flown one by one whatever the processor, so byte for byte the
# QUADWIND_LANES=0 campaign
sed -e 's/^seeds = .*/seeds = 1;/' -e '/wind.shear.v_ref/d' -e 's/"aero.case"; values = \[.*\]/"aero.case"; values = ["none", "flapping", "drag", "both"]/' \
  "$C/threads.cfg" >apart.cfg
grep -q '"none", "flapping"' apart.cfg || fail "apart.cfg: the sweep was not rewritten"
expect 0 "$QW" sweep apart.cfg --jobs 2 --out apart
export QUADWIND_LANES=0
expect 0 "$QW" sweep apart.cfg --jobs 2 --out apart0
unset QUADWIND_LANES
cmp -s apart/runs.csv apart0/runs.csv || fail "one seed a point, points apart: not flown one by one ($(cmp apart/runs.csv apart0/runs.csv | head -1))"
# one seed a point, but points that differ only in the shear's speed fly together, as one
# batch of several points (qw_batch_new_each): the same bytes at every vector width and
# thread count, each value within 1e-9 of the campaign flown one by one
sed -e 's/^seeds = .*/seeds = 1;/' -e 's/values = \[3.0, 8.0\]/values = [1.0, 3.0, 5.0, 8.0, 10.0]/' "$C/threads.cfg" >one.cfg
grep -q '10.0' one.cfg || fail "one.cfg: the sweep was not rewritten"
for l in 2 4 8; do
  export QUADWIND_LANES=$l
  expect 0 "$QW" sweep one.cfg --jobs 2 --out one$l
done
export QUADWIND_LANES=0
expect 0 "$QW" sweep one.cfg --jobs 2 --out one0
unset QUADWIND_LANES
expect 0 "$QW" sweep one.cfg --jobs 1 --out one_j1
cmp -s one2/runs.csv one4/runs.csv || fail "points together: widths 2 and 4 differ ($(cmp one2/runs.csv one4/runs.csv | head -1))"
cmp -s one4/runs.csv one8/runs.csv || fail "points together: widths 4 and 8 differ ($(cmp one4/runs.csv one8/runs.csv | head -1))"
cmp -s one_j1/runs.csv one8/runs.csv || fail "points together: 1 and 2 threads differ ($(cmp one_j1/runs.csv one8/runs.csv | head -1))"
[ "$(wc -l <one0/runs.csv)" -eq 11 ] || fail "one0/runs.csv: $(wc -l <one0/runs.csv) lines, not 11"
near one0/runs.csv one4/runs.csv || fail "points together: width 4 strays from one by one by more than 1e-9"
exit $((fails > 0))
