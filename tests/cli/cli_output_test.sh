#!/usr/bin/env bash
# cli_output_test.sh TEST QUADWIND SOURCE_DIR WORK_DIR: how the command-line
# tool writes its files (docs/output.md, docs/campaigns.md): long folder names,
# write errors, atomic files, the campaign folder's lock, the time series'
# size limit. TEST "all" runs each.
set -u
T=$1 QW=$2 SRC=$3 W=$4
. "$SRC/tests/lib.sh"  # the work folder, fail, expect
rows() { if [ -f "$1" ]; then echo $(( $(wc -l < "$1") - 1 )); else echo 0; fi; }
short="--set scenario.duration=3 --set scenario.stats_t0=2"
# a campaign of a few short runs
cat > tiny.cfg <<'EOF'
name = "tiny";
seed = 3;
seeds = 3;
base = { scenario = { duration = 2.0; stats_t0 = 1.0; }; };
sweep = ( { key = "wind.shear.v_ref"; values = [2.0, 4.0]; } );
EOF
# a campaign long enough to be running while another command tries the folder
cat > long.cfg <<'EOF'
name = "long";
seed = 5;
seeds = 400;
base = { scenario = { duration = 20.0; stats_t0 = 1.0; }; };
EOF

# sweep --out longer than the results keep: refused, nothing created (defect 4)
t_long_out() {
  local seg long
  seg=$(printf 'a%.0s' $(seq 1 220))
  long="L$seg/$seg/$seg/$seg/$seg"  # 1105 characters, each part under NAME_MAX
  expect 2 "$QW" sweep tiny.cfg --out "$long"
  grep -q "characters long" err.txt || fail "sweep: no message for a long --out: $(cat err.txt)"
  [ ! -e "L$seg" ] || fail "sweep: a cut --out created folders"
  rm -rf "L$seg"
  expect 2 "$QW" run $short --out "$long"
  [ ! -e "L$seg" ] || fail "run: a long --out created folders"
  # a name that fits still works
  expect 0 "$QW" sweep tiny.cfg --out "ok/$seg" --jobs 1
  [ -s "ok/$seg/aggregate.json" ] || fail "sweep: a 223-character --out wrote no aggregate.json"
}

# every write error is a non-zero exit with a message (defect 6)
t_write_errors() {
  local rc
  "$QW" wind $short --out - >/dev/full 2>err.txt; rc=$?
  [ $rc -ne 0 ] || fail "wind --out - > /dev/full exited 0"
  grep -q "cannot write" err.txt || fail "wind > /dev/full: no message: $(cat err.txt)"
  "$QW" wind $short --out - >&- 2>err.txt; rc=$?
  [ $rc -ne 0 ] || fail "wind --out - with stdout closed exited 0"
  grep -q "cannot write" err.txt || fail "wind, stdout closed: no message: $(cat err.txt)"
  "$QW" wind $short --out /dev/full >out.txt 2>err.txt; rc=$?
  [ $rc -ne 0 ] || fail "wind --out /dev/full exited 0"
  # the messages of the other commands too
  "$QW" version >/dev/full 2>err.txt; rc=$?
  [ $rc -ne 0 ] || fail "version > /dev/full exited 0"
  grep -q "cannot write to standard output" err.txt || fail "version > /dev/full: no message"
  "$QW" run $short --out r >&- 2>err.txt; rc=$?
  [ $rc -ne 0 ] || fail "run with stdout closed exited 0"
  [ -s r/summary.json ] || fail "run with stdout closed: no summary.json"
  head -1 r/timeseries.csv | grep -q '^t_s,' || fail "run with stdout closed: its output landed in timeseries.csv"
  # and a good stdout still gives 0
  expect 0 "$QW" wind $short --out -
  [ "$(wc -l < out.txt)" -gt 2 ] || fail "wind --out -: no rows on standard output"
}

# scenario.cfg replaced through a rename; the aggregates renamed together (defect 7)
t_atomic() {
  expect 0 "$QW" run $short --out r
  cp r/scenario.cfg old.cfg
  ln r/scenario.cfg linked.cfg
  expect 0 "$QW" run $short --set scenario.log_rate=10 --out r
  cmp -s old.cfg linked.cfg || fail "scenario.cfg was rewritten in place (not through a temporary)"
  cmp -s old.cfg r/scenario.cfg && fail "scenario.cfg not updated"
  grep -q "log_rate = 10" r/scenario.cfg || fail "scenario.cfg lacks the new log_rate"
  [ ! -e r/scenario.cfg.tmp ] || fail "scenario.cfg.tmp left behind"
  # both temporaries complete before the first rename: nothing written between
  # the rename of aggregate.csv and that of aggregate.json
  if strace -o /dev/null true 2>/dev/null; then
    # LeakSanitizer cannot run under ptrace: leaks are checked by the run without strace
    ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
      strace -f -qq -e trace=write,close,rename,renameat,renameat2 -o tr.txt \
      "$QW" sweep tiny.cfg --jobs 1 --out agg >/dev/null 2>err.txt || fail "sweep under strace: $(cat err.txt)"
    awk '/rename.*aggregate\.csv\.part/ { on = 1; seen = 1; next }
         /rename.*aggregate\.json\.part/ { if (!on) early = 1; on = 0; done = 1; next }
         on && /write\(|close\(/ { bad = 1; print "between the renames: " $0 }
         END { exit !(seen && done && !bad && !early) }' tr.txt ||
      fail "aggregate.csv and aggregate.json not renamed back to back (csv, then json)"
  else
    echo "strace cannot trace here: the rename order is not checked"
  fi
  expect 0 "$QW" sweep tiny.cfg --jobs 1 --out agg2
  for f in aggregate.csv aggregate.json runs.csv; do [ -s agg2/$f ] || fail "agg2/$f missing"; done
  ls agg2 | grep -q '\.tmp$' && fail "temporaries left in agg2: $(ls agg2)"
  # a resume drops the temporaries and a lone aggregate.csv of a killed finish
  : > agg2/aggregate.json.tmp
  rm agg2/aggregate.json
  expect 0 "$QW" sweep tiny.cfg --jobs 1 --out agg2 --resume
  [ -s agg2/aggregate.json ] || fail "resume did not write aggregate.json again"
  ls agg2 | grep -q '\.tmp$' && fail "resume left temporaries: $(ls agg2)"
  return 0
}

# two campaigns never share a folder: the second is refused while the first runs (defect 5)
t_lock() {
  "$QW" sweep long.cfg --jobs 1 --out L >/dev/null 2>errA.txt &
  local pid=$! i
  for i in $(seq 1 2000); do
    [ "$(rows L/runs.csv)" -ge 1 ] && break
    kill -0 $pid 2>/dev/null || break
    sleep 0.01
  done
  kill -0 $pid 2>/dev/null || { fail "the long campaign ended early: $(cat errA.txt)"; return; }
  cp L/base.cfg baseA.cfg
  expect 2 "$QW" sweep tiny.cfg --out L --force
  grep -q "in use by another campaign (pid $pid" err.txt || fail "--force: holder not named: $(cat err.txt)"
  expect 2 "$QW" sweep long.cfg --out L --resume --jobs 1
  grep -q "pid $pid" err.txt || fail "--resume: holder not named: $(cat err.txt)"
  grep -q '"campaign": "long"' L/campaign.json || fail "campaign.json was replaced"
  cmp -s baseA.cfg L/base.cfg || fail "base.cfg was replaced"
  kill -TERM $pid; wait $pid
  # the lock goes with its holder
  expect 0 "$QW" sweep long.cfg --out L --resume --jobs 2 --dry-run
  expect 0 "$QW" sweep tiny.cfg --out L --force --jobs 1
  grep -q '"campaign": "tiny"' L/aggregate.json || fail "tiny did not take the folder over"
}

# a time series above the limit is refused before anything is written (defect 8)
t_big_output() {
  # the issue's case: 1e7 s at 100 Hz, hundreds of GB (timeout: never let it write them)
  expect 2 timeout 20 "$QW" run --set scenario.duration=1e7 --out big
  grep -q "timeseries.csv would take up to 884 GB" err.txt || fail "1e7 s: no size in the message: $(cat err.txt)"
  [ ! -e big ] || fail "1e7 s: the folder was made"
  # the limit is QUADWIND_MAX_OUTPUT: 60 s at 100 Hz is about 4 MB
  QUADWIND_MAX_OUTPUT=1M expect 2 "$QW" run --out small
  grep -q "above the limit of 0.001 GB" err.txt || fail "1M: no limit in the message: $(cat err.txt)"
  [ ! -e small ] || fail "1M: the folder was made"
  QUADWIND_MAX_OUTPUT=10M expect 0 "$QW" run --out small
  [ "$(rows small/timeseries.csv)" -eq 6001 ] || fail "10M: the run was not written whole"
  QUADWIND_MAX_OUTPUT=1M expect 0 "$QW" run --set scenario.log_rate=10 --out small10
  QUADWIND_MAX_OUTPUT=none expect 0 "$QW" run $short --out smalln
  QUADWIND_MAX_OUTPUT=lots expect 2 "$QW" run $short --out bad
  grep -q "QUADWIND_MAX_OUTPUT = 'lots'" err.txt || fail "a bad limit: no message: $(cat err.txt)"
  # statistics only: nothing to limit
  QUADWIND_MAX_OUTPUT=1 expect 0 "$QW" run $short --set scenario.log_rate=0 --out nolog
  [ ! -e nolog/timeseries.csv ] && [ -s nolog/summary.json ] || fail "log_rate 0: wrong files: $(ls nolog)"
  # 17 digits: up to 25 bytes a value, in the estimate (60 s at 100 Hz: about 7.8 MB)
  QUADWIND_MAX_OUTPUT=6M expect 2 "$QW" run --set scenario.log_digits=17 --out d17
  grep -q "timeseries.csv would take up to 0.00" err.txt || fail "17 digits: no estimate: $(cat err.txt)"
  QUADWIND_MAX_OUTPUT=6M expect 0 "$QW" run --out d9
}

# a run's folder and a campaign's are not mixed (issue 23.12): sweep into a run's folder,
# run, check and sitl into a campaign's are refused naming the file found, nothing written;
# --force writes there
t_mixed_folders() {
  expect 0 "$QW" run $short --out arun
  expect 0 "$QW" sweep tiny.cfg --out acamp --jobs 1
  local before
  before=$(ls acamp | tr '\n' ' ')
  expect 2 "$QW" sweep tiny.cfg --out arun --jobs 1
  grep -q "'arun' holds a run's files (summary.json)" err.txt || fail "sweep into a run: $(cat err.txt)"
  [ ! -e arun/runs.csv ] && [ ! -e arun/campaign.json ] || fail "sweep into a run wrote: $(ls arun)"
  for cmd in run check; do
    expect 2 "$QW" $cmd $short --out acamp
    grep -q "'acamp' holds a campaign's files (campaign.json)" err.txt || fail "$cmd into a campaign: $(cat err.txt)"
  done
  expect 2 "$QW" sitl px4 $short --out acamp --set sitl.wait=0.1
  grep -q "holds a campaign's files" err.txt || fail "sitl into a campaign: $(cat err.txt)"
  [ "$(ls acamp | tr '\n' ' ')" = "$before" ] || fail "the campaign's folder changed: $(ls acamp)"
  expect 0 "$QW" run $short --out acamp --force
  [ -s acamp/summary.json ] && [ -s acamp/runs.csv ] || fail "run --force: $(ls acamp)"
  expect 0 "$QW" sweep tiny.cfg --out arun --jobs 1 --force
  [ -s arun/runs.csv ] && [ -s arun/summary.json ] || fail "sweep --force: $(ls arun)"
}

# the counts said in the singular where one (issue 23.16)
t_counts() {
  cat > one.cfg <<'EOF1'
name = "one";
seeds = 1;
base = { scenario = { duration = 2.0; stats_t0 = 1.0; }; };
EOF1
  expect 0 "$QW" sweep one.cfg --out one --jobs 1
  grep -q "one: 1 run (1 point x 1 seed), 0 diverged" out.txt || fail "sweep counts: $(cat out.txt)"
  expect 0 "$QW" sweep tiny.cfg --out three --jobs 1
  grep -q "tiny: 6 runs (2 points x 3 seeds)" out.txt || fail "sweep counts: $(cat out.txt)"
}

case $T in
  long_out | write_errors | atomic | lock | big_output | mixed_folders | counts) t_$T ;;
  all) for t in long_out write_errors atomic lock big_output mixed_folders counts; do echo "== $t"; t_$t; done ;;
  *) echo "unknown test $T"; exit 1 ;;
esac
[ $fails -eq 0 ] || { echo "$fails failure(s) in $T"; exit 1; }
echo "ok: $T"
