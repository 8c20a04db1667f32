#!/usr/bin/env bash
# campaign_test.sh TEST QUADWIND SOURCE_DIR WORK_DIR [MPI=ON|OFF] [MPIEXEC] [HDF5=ON|OFF]:
# one test of `quadwind sweep`, run as a user runs it. Exit 0 pass, 1 fail, 77 skip.
set -u
T=$1 QW=$2 SRC=$3 W=$4 MPI=${5:-OFF} MPIEXEC=${6:-mpirun} HDF5=${7:-ON}
C=$SRC/tests/campaign
. "$SRC/tests/lib.sh"  # the work folder, fail, expect
# same A B: the result files of two campaign folders are byte-identical
same() {
  local f
  for f in runs.csv aggregate.csv aggregate.json campaign.json base.cfg; do
    if [ ! -f "$1/$f" ] || [ ! -f "$2/$f" ]; then fail "$f missing in $1 or $2"; continue; fi
    cmp -s "$1/$f" "$2/$f" || fail "$1/$f and $2/$f differ: $(cmp "$1/$f" "$2/$f" 2>&1 | head -1)"
  done
}
rows() { if [ -f "$1" ]; then echo $(( $(wc -l < "$1") - 1 )); else echo 0; fi; }
# column NAME FILE: the index (1-based) of a CSV column
column() { head -1 "$2" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
# sorted_ok FILE: rows in run order 0, 1, 2, ...
sorted_ok() { tail -n +2 "$1" | cut -d, -f1 | awk '$1 != NR - 1 { bad = 1 } END { exit bad }'; }
# runs.h5 is read with h5py (Debian's python3-h5py), by h5check.py
PY=/usr/bin/python3; [ -x "$PY" ] || PY=python3
need_h5() {
  if [ "$HDF5" != "ON" ]; then echo "SKIP: this build has no HDF5"; exit 77; fi
  "$PY" -c "import h5py" 2>/dev/null || { echo "SKIP: no h5py (apt-get install python3-h5py)"; exit 77; }
}
# h5same A B: the runs.h5 of two folders hold the same datasets; h5csv A: A/runs.h5 is A/runs.csv
h5same() { "$PY" "$C/h5check.py" same "$1/runs.h5" "$2/runs.h5" || fail "runs.h5 of $1 and $2 differ"; }
h5csv() { "$PY" "$C/h5check.py" csv "$1/runs.h5" "$2/runs.csv" || fail "$1/runs.h5 is not $2/runs.csv"; }
# mpi_flags: for mpirun on this machine (oversubscribed; as root if root)
mpi_flags() { flags="--oversubscribe"; [ "$(id -u)" -eq 0 ] && flags="$flags --allow-run-as-root"; }
# ckpt_runs DIR: the runs done at DIR's checkpoint
ckpt_runs() { sed -n 's/^runs_done //p' "$1/checkpoint" 2>/dev/null || echo 0; }

# stop_at N SIG PID PROBE...: once PROBE prints at least N (or PID has ended), SIG to PID;
# its exit status in rc
stop_at() {
  local n=$1 sig=$2 p=$3
  shift 3
  for _ in $(seq 1 4000); do
    [ "$("$@")" -ge "$n" ] && break
    kill -0 "$p" 2>/dev/null || break
    sleep 0.005
  done
  kill -"$sig" "$p" 2>/dev/null
  wait "$p"
  rc=$?
}
# resumed CFG DIR LEFT WHAT: DIR's campaign resumes from its earlier runs, flying at most LEFT
resumed() {
  expect 0 "$QW" sweep "$1" --jobs 2 --out "$2" --resume
  grep -q "from an earlier invocation" out.txt || fail "$4: resume did not use the earlier runs"
  local flown
  flown=$(grep -o '^[0-9]* flown' out.txt | cut -d' ' -f1)
  [ "$flown" -le "$3" ] || fail "$4: resume flew $flown runs, $3 were left"
}

case $T in
threads)
  # --jobs 1 and --jobs 2 give the same bytes; runs.csv in run order
  expect 0 "$QW" sweep "$C/threads.cfg" --jobs 1 --out j1
  expect 0 "$QW" sweep "$C/threads.cfg" --jobs 2 --out j2
  expect 0 "$QW" sweep "$C/threads.cfg" --jobs 3 --out j3
  same j1 j2
  same j1 j3
  [ "$(rows j1/runs.csv)" -eq 24 ] || fail "runs.csv has $(rows j1/runs.csv) rows, expected 24"
  [ "$(rows j1/aggregate.csv)" -eq 4 ] || fail "aggregate.csv has $(rows j1/aggregate.csv) rows, expected 4"
  sorted_ok j2/runs.csv || fail "runs.csv is not in run order"
  head -1 j1/runs.csv | grep -q '^run,point,seed_index,seed,wind.shear.v_ref \[m/s\],aero.case,diverged,divergence,divergence_time_s,position_std_x_m,' \
    || fail "runs.csv header: $(head -1 j1/runs.csv | cut -c1-200)"
  # the seeds differ run to run, and so do the results
  [ "$(tail -n +2 j1/runs.csv | cut -d, -f4 | sort -u | wc -l)" -eq 24 ] || fail "seeds repeat"
  k=$(column position_std_x_m j1/runs.csv)
  [ "$(tail -n +2 j1/runs.csv | cut -d, -f"$k" | sort -u | wc -l)" -ge 20 ] || fail "results repeat"
  # a run is reproduced by `quadwind run` from base.cfg with its seed and values
  row=$(grep '^13,' j1/runs.csv)
  seed=$(echo "$row" | cut -d, -f4) vref=$(echo "$row" | cut -d, -f5) case=$(echo "$row" | cut -d, -f6)
  expect 0 "$QW" run j1/base.cfg --seed "$seed" --set aero.case="$case" \
    --set wind.shear.v_ref="$vref" --out r13
  want=$(printf '%.9g' "$(echo "$row" | cut -d, -f"$k")")
  got=$(grep -o '"position_std_m": {"x": [-0-9.eE+]*' r13/summary.json | awk '{print $NF}')
  [ "$want" = "$got" ] || fail "run 13 position std x: sweep $want, quadwind run $got"
  # aggregate.csv agrees with runs.csv: mean of point 2's position_std_x_m
  m=$(awk -F, -v k="$k" 'NR > 1 && $2 == 2 { s += $k; n++ } END { printf "%.6g", s / n }' j1/runs.csv)
  a=$(awk -F, -v k="$(column position_std_x_m_mean j1/aggregate.csv)" 'NR == 4 { printf "%.6g", $k }' j1/aggregate.csv)
  [ "$m" = "$a" ] || fail "point 2 mean from runs.csv $m, aggregate.csv $a"
  grep -q '"wind.shear.v_ref": 8.0, "aero.case": "both"' j1/aggregate.json || fail "aggregate.json parameters"
  # quiet when not on a terminal
  [ ! -s err.txt ] || fail "stderr not empty without a terminal: $(head -c 200 err.txt)"
  # a second sweep into the same folder needs --resume or --force
  expect 2 "$QW" sweep "$C/threads.cfg" --out j1
  grep -q "holds a campaign already" err.txt || fail "no message for an occupied folder"
  expect 0 "$QW" sweep "$C/threads.cfg" --out j1 --force --jobs 2
  same j1 j2
  # --resume on a finished campaign flies nothing and changes nothing
  expect 0 "$QW" sweep "$C/threads.cfg" --out j2 --resume
  grep -q "^0 flown" out.txt || fail "resume of a finished campaign flew runs: $(cat out.txt)"
  same j1 j2
  ;;
mpi)
  if [ "$MPI" != "ON" ]; then
    echo "SKIP: this build has no MPI (configure with -DQUADWIND_MPI=ON to test mpirun -np 2)"
    exit 77
  fi
  command -v "$MPIEXEC" >/dev/null 2>&1 || { echo "SKIP: no $MPIEXEC"; exit 77; }
  flags="--oversubscribe"
  [ "$(id -u)" -eq 0 ] && flags="$flags --allow-run-as-root"
  expect 0 "$QW" sweep "$C/threads.cfg" --jobs 1 --out j1
  expect 0 "$MPIEXEC" $flags -np 2 "$QW" sweep "$C/threads.cfg" --out mpi2
  grep -q "2 ranks" out.txt || fail "mpirun -np 2 did not run 2 ranks: $(cat out.txt)"
  same j1 mpi2
  expect 0 "$MPIEXEC" $flags -np 2 "$QW" sweep "$C/threads.cfg" --jobs 2 --out mpi2x2
  same j1 mpi2x2
  expect 0 "$MPIEXEC" $flags -np 2 "$QW" sweep "$C/diverge.cfg" --out mpid
  expect 0 "$QW" sweep "$C/diverge.cfg" --jobs 1 --out d1
  same d1 mpid
  # resume under MPI of a campaign cut short
  expect 0 "$QW" sweep "$C/threads.cfg" --jobs 1 --out part
  head -c 4000 j1/runs.csv > part/runs.csv
  rm -f part/aggregate.csv part/aggregate.json
  expect 0 "$MPIEXEC" $flags -np 2 "$QW" sweep "$C/threads.cfg" --out part --resume
  same j1 part
  # and of a finished one: nothing to fly on any rank
  expect 0 timeout 60 "$MPIEXEC" $flags -np 2 "$QW" sweep "$C/threads.cfg" --out part --resume
  grep -q "^0 flown" out.txt || fail "MPI resume of a finished campaign: $(cat out.txt err.txt)"
  same j1 part
  # SIGTERM to mpirun half-way (it passes it on to the ranks), then resume under MPI
  # (6000 runs of 20 s: mpirun takes a while to pass the signal on, and a batch flies 64
  # runs at once)
  sed 's/^seeds = 100;/seeds = 3000;/' "$C/resume.cfg" > long.cfg
  expect 0 "$QW" sweep long.cfg --jobs 2 --out rref
  "$MPIEXEC" $flags -np 2 "$QW" sweep long.cfg --out mcut >/dev/null 2>mcut.txt &
  pid=$!
  for _ in $(seq 1 6000); do
    [ "$(rows mcut/runs.csv)" -ge 20 ] && break
    kill -0 $pid 2>/dev/null || break
    sleep 0.005
  done
  kill -TERM $pid 2>/dev/null
  wait $pid
  n=$(rows mcut/runs.csv)
  if [ "$n" -ge 6000 ]; then
    fail "MPI: the campaign finished before it could be stopped"
  else
    echo "MPI: SIGTERM to mpirun after $n of 6000 runs"
    grep -q "stopped by SIGTERM" mcut.txt || fail "MPI SIGTERM: no message: $(head -c 400 mcut.txt)"
    expect 0 "$MPIEXEC" $flags -np 2 "$QW" sweep long.cfg --out mcut --resume
    same rref mcut
  fi
  # bad input: every rank says no, exit 2
  printf 'seeds = 2;\nsweep = ( { key = "no.such.key"; values = [1.0]; } );\n' > bad.cfg
  expect 2 "$MPIEXEC" $flags -np 2 "$QW" sweep bad.cfg --out bad
  grep -q "bad.cfg:2: no.such.key" err.txt || fail "MPI bad input message: $(head -c 300 err.txt)"
  [ "$(grep -c 'bad.cfg:2' err.txt)" -eq 1 ] || fail "the message is printed more than once"
  [ ! -e bad ] || fail "MPI bad input created its folder"
  ;;
resume)
  # the references, uninterrupted
  expect 0 "$QW" sweep "$C/resume.cfg" --jobs 2 --out ref
  # 1000 runs to stop: a batch flies up to 64 runs at once, so 200 are only four blocks
  sed 's/^seeds = 100;/seeds = 500;/' "$C/resume.cfg" > long.cfg
  expect 0 "$QW" sweep long.cfg --jobs 2 --out ref_long
  for sig in TERM KILL; do
    d=cut_$sig
    "$QW" sweep long.cfg --jobs 2 --out $d >/dev/null 2>err_$sig.txt &
    stop_at 20 $sig $! rows $d/runs.csv  # early (at least 20 of 1000 runs written)
    n=$(rows $d/runs.csv)
    if [ "$n" -ge 1000 ]; then
      fail "SIG$sig: the campaign finished before it could be stopped (machine too fast for this test?)"
      continue
    fi
    echo "SIG$sig after $n of 1000 runs (exit $rc)"
    if [ $sig = TERM ]; then
      [ $rc -eq 143 ] || fail "SIGTERM: exit $rc, expected 143"
      grep -q "stopped by SIGTERM" err_$sig.txt || fail "SIGTERM: no message: $(cat err_$sig.txt)"
      grep -q -- "--resume" err_$sig.txt || fail "SIGTERM: the message does not say how to resume"
      [ "$(tail -c 1 $d/runs.csv | od -An -c | tr -d ' ')" = '\n' ] || fail "SIGTERM left half a row"
    else
      [ $rc -eq 137 ] || fail "SIGKILL: exit $rc, expected 137"
    fi
    [ ! -e $d/aggregate.csv ] || fail "SIG$sig: an interrupted campaign has aggregate.csv"
    resumed long.cfg $d $((1000 - n)) "SIG$sig"
    same ref_long $d
  done
  # a folder written before the swept columns had units (header 'wind.shear.v_ref'):
  # resumed, and rewritten with the units at the end
  mkdir old && cp ref/campaign.json ref/base.cfg old/
  head -40 ref/runs.csv | sed '1s/wind.shear.v_ref \[m\/s\]/wind.shear.v_ref/' > old/runs.csv
  head -1 old/runs.csv | grep -q '^run,point,seed_index,seed,wind.shear.v_ref,' || fail "test setup: old header"
  expect 0 "$QW" sweep "$C/resume.cfg" --jobs 2 --out old --resume
  same ref old
  head -1 ref/aggregate.csv | grep -q '^point,wind.shear.v_ref \[m/s\],' || fail "aggregate.csv header: $(head -1 ref/aggregate.csv)"
  grep -q '"column": "wind.shear.v_ref \[m/s\]", "unit": "m/s"' ref/campaign.json || fail "campaign.json: no column"
  # an earlier build's folder killed half-way: rows in the order the runs
  # finished, some missing, one repeated, no checkpoint: put in run order
  mkdir unsorted && cp ref/campaign.json ref/base.cfg unsorted/
  { head -1 ref/runs.csv; tail -n +2 ref/runs.csv | head -120 | awk 'NR != 50 && NR != 77' | sort -t, -k4,4 ; sed -n 30p ref/runs.csv; } > unsorted/runs.csv
  sorted_ok unsorted/runs.csv && fail "test setup: the rows are in order"
  expect 0 "$QW" sweep "$C/resume.cfg" --jobs 2 --out unsorted --resume
  # runs 0 to 48 are taken (run 49 is missing), the rest flown again
  grep -q "200 runs (2 points x 100 seeds), 0 diverged, 49 from an earlier invocation" out.txt || fail "unsorted: $(cat out.txt)"
  same ref unsorted
  # a row cut in the middle (as a kill during a write leaves it) is flown again
  mkdir half && cp ref/campaign.json ref/base.cfg half/
  head -c 9000 ref/runs.csv > half/runs.csv
  [ "$(tail -c 1 half/runs.csv | od -An -c | tr -d ' ')" != '\n' ] || fail "test setup: not a half row"
  expect 0 "$QW" sweep "$C/resume.cfg" --jobs 1 --out half --resume
  same ref half
  # a damaged row, or another campaign's folder: refused, exit 2
  mkdir dmg && cp ref/campaign.json ref/base.cfg dmg/
  head -20 ref/runs.csv | sed '7s/^\([0-9]*\),0,/\1,1,/' > dmg/runs.csv
  expect 2 "$QW" sweep "$C/resume.cfg" --out dmg --resume
  grep -q "dmg/runs.csv:7:" err.txt || fail "damaged row: $(cat err.txt)"
  sed 's/seeds = 100;/seeds = 50;/' "$C/resume.cfg" > other.cfg
  expect 2 "$QW" sweep other.cfg --out ref --resume
  grep -q "different campaign" err.txt || fail "another campaign's folder: $(cat err.txt)"
  ;;
layouts)
  # 1, 2 and 3 MPI ranks x 1 and 2 threads, and a reorder window of 5 records
  # (the hand-out waits for it): the same runs.csv and aggregates, byte for
  # byte, and the same runs.h5 datasets
  need_h5
  expect 0 "$QW" sweep "$C/layouts.cfg" --jobs 1 --format both --out l1x1
  # which of the unstable (kd = 12) runs diverge in 2 s hangs on the last bits (one by one
  # and width 1 against the vector widths' maths): the summary's count is runs.csv's, and
  # the campaign has both outcomes
  nd=$(sed -n 's/.*320 runs (8 points x 40 seeds), \([0-9]*\) diverged.*/\1/p' out.txt)
  kd=$(column diverged l1x1/runs.csv)
  rd=$(tail -n +2 l1x1/runs.csv | cut -d, -f"$kd" | grep -c '^1$')
  { [ -n "$nd" ] && [ "$nd" = "$rd" ] && [ "$nd" -gt 0 ] && [ "$nd" -lt 320 ]; } \
    || fail "summary: $(cat out.txt) (runs.csv: $rd diverged)"
  h5csv l1x1 l1x1
  sorted_ok l1x1/runs.csv || fail "runs.csv is not in run order"
  expect 0 "$QW" sweep "$C/layouts.cfg" --jobs 2 --format both --out l1x2
  same l1x1 l1x2
  h5same l1x1 l1x2
  QUADWIND_TEST_WINDOW=5 expect 0 "$QW" sweep "$C/layouts.cfg" --jobs 2 --format both --out w5
  same l1x1 w5
  h5same l1x1 w5
  # --format csv writes the same runs.csv and aggregates; hdf5 the same runs.h5
  expect 0 "$QW" sweep "$C/layouts.cfg" --jobs 2 --out csv
  same l1x1 csv
  [ ! -e csv/runs.h5 ] || fail "--format csv wrote runs.h5"
  expect 0 "$QW" sweep "$C/layouts.cfg" --jobs 2 --format hdf5 --out h5
  h5same l1x1 h5
  [ ! -e h5/runs.csv ] || fail "--format hdf5 wrote runs.csv"
  for f in aggregate.csv aggregate.json; do cmp -s l1x1/$f h5/$f || fail "--format hdf5: $f differs"; done
  if [ "$MPI" != "ON" ] || ! command -v "$MPIEXEC" >/dev/null 2>&1; then
    echo "layouts: threads only (this build has no MPI, or no $MPIEXEC)"
  else
    mpi_flags
    for np in 2 3; do
      for j in 1 2; do
        expect 0 "$MPIEXEC" $flags -np $np "$QW" sweep "$C/layouts.cfg" --jobs $j --format both --out m${np}x$j
        grep -q "$np ranks x $j threads" out.txt || fail "-np $np --jobs $j: $(cat out.txt)"
        same l1x1 m${np}x$j
        h5same l1x1 m${np}x$j
      done
    done
    QUADWIND_TEST_WINDOW=5 expect 0 "$MPIEXEC" $flags -np 3 -x QUADWIND_TEST_WINDOW "$QW" sweep "$C/layouts.cfg" --jobs 2 --format both --out mw5
    same l1x1 mw5
    h5same l1x1 mw5
  fi
  ;;
resume_h5)
  # kill and resume with runs.h5: after a kill at any moment (SIGTERM, SIGKILL,
  # a checkpoint every 7 runs, and kills at random times), the same files as an
  # uninterrupted campaign
  need_h5
  # 1000 runs: a batch flies up to 64 runs at once, so the 200 of resume.cfg are only four
  # blocks, too few to stop half-way
  sed 's/^seeds = 100;/seeds = 500;/' "$C/resume.cfg" > long.cfg
  expect 0 "$QW" sweep long.cfg --jobs 2 --format both --out ref
  expect 0 "$QW" sweep long.cfg --jobs 2 --format hdf5 --out ref5
  h5same ref ref5
  for fmt in both hdf5; do
    for sig in TERM KILL; do
      d=cut_${fmt}_$sig
      QUADWIND_CHECKPOINT_RUNS=7 "$QW" sweep long.cfg --jobs 2 --format $fmt --out $d >/dev/null 2>err_$d.txt &
      stop_at 30 $sig $! ckpt_runs $d
      n=$(ckpt_runs $d)
      [ "$n" -lt 1000 ] || { fail "$fmt SIG$sig: finished before it could be stopped"; continue; }
      echo "--format $fmt, SIG$sig at checkpoint $n of 1000 runs (exit $rc)"
      [ ! -e $d/aggregate.json ] || fail "$fmt SIG$sig: an interrupted campaign has aggregate.json"
      resumed long.cfg $d $((1000 - n)) "$fmt SIG$sig"
      h5same ref $d
      if [ $fmt = both ]; then same ref $d; h5csv $d $d; fi
      for x in aggregate.csv aggregate.json; do cmp -s ref/$x $d/$x || fail "$fmt SIG$sig: $x differs"; done
    done
  done
  # killed again and again at random moments, resumed each time
  d=random
  QUADWIND_CHECKPOINT_RUNS=5 "$QW" sweep long.cfg --jobs 2 --format both --out $d >/dev/null 2>&1 &
  pid=$!
  for i in 1 2 3 4 5 6; do
    sleep "0.$(( (RANDOM % 9) + 1 ))"
    kill -KILL $pid 2>/dev/null
    wait $pid 2>/dev/null
    [ -e $d/aggregate.json ] && break
    QUADWIND_CHECKPOINT_RUNS=5 "$QW" sweep long.cfg --jobs 2 --out $d --resume >/dev/null 2>err_r$i.txt &
    pid=$!
  done
  wait $pid 2>/dev/null
  expect 0 "$QW" sweep long.cfg --jobs 2 --out $d --resume
  same ref $d
  h5same ref $d
  # a finished campaign resumes at once, flying and writing nothing
  cp -p ref/runs.h5 before.h5
  expect 0 "$QW" sweep long.cfg --out ref --resume
  grep -q "^0 flown" out.txt || fail "resume of a finished campaign flew runs: $(cat out.txt)"
  cmp -s before.h5 ref/runs.h5 || fail "resume of a finished campaign changed runs.h5"
  # a kill between the renames of the end: aggregate.csv without aggregate.json
  cp -a ref fin && rm fin/aggregate.json
  expect 0 "$QW" sweep long.cfg --out fin --resume
  same ref fin
  # another --format than the folder's: refused
  expect 2 "$QW" sweep long.cfg --out ref5 --resume --format csv
  grep -q "written as --format hdf5" err.txt || fail "another --format: $(cat err.txt)"
  # runs.h5 alone without its checkpoint: flown again from the start, the same file
  cp -a cut_hdf5_KILL nock && rm nock/aggregate.* nock/checkpoint
  expect 0 "$QW" sweep long.cfg --out nock --resume
  grep -q "no checkpoint" err.txt || fail "no checkpoint: no message: $(cat err.txt)"
  h5same ref nock
  ;;
full)
  # a full disk while runs.h5 is written: exit 1 with a clear message, and a
  # folder that resumes to the same files
  need_h5
  expect 0 "$QW" sweep "$C/short.cfg" --jobs 2 --format both --out ref
  QUADWIND_TEST_H5_FULL_AFTER=150000 QUADWIND_CHECKPOINT_RUNS=500 expect 1 "$QW" sweep "$C/short.cfg" --jobs 2 --format both --out hook
  grep -q "cannot write '.*runs.h5': No space left on device" err.txt || fail "full disk (hook): $(cat err.txt)"
  [ ! -e hook/aggregate.json ] || fail "full disk (hook): aggregate.json written"
  expect 0 "$QW" sweep "$C/short.cfg" --jobs 2 --out hook --resume
  same ref hook
  h5same ref hook
  # a real one: a small tmpfs (root only), the folder copied out and resumed
  mkdir -p mnt
  if [ "$(id -u)" -eq 0 ] && mount -t tmpfs -o size=400k tmpfs mnt 2>/dev/null; then
    expect 1 "$QW" sweep "$C/short.cfg" --jobs 2 --format both --out mnt/d
    grep -q "No space left on device" err.txt || fail "full tmpfs: $(cat err.txt)"
    cp -a mnt/d tmpfs_copy
    umount mnt
    expect 0 "$QW" sweep "$C/short.cfg" --jobs 2 --out tmpfs_copy --resume
    same ref tmpfs_copy
    h5same ref tmpfs_copy
  else
    echo "full: no tmpfs to fill (not root, or mount not allowed): the hook alone"
  fi
  ;;
nohdf5)
  # a build without HDF5: --format hdf5 and both say so, exit 2, before anything
  if [ "$HDF5" = "ON" ]; then echo "SKIP: this build has HDF5"; exit 77; fi
  for f in hdf5 both; do
    expect 2 "$QW" sweep "$C/threads.cfg" --format $f --out nh
    grep -q "built without HDF5" err.txt || fail "--format $f without HDF5: $(cat err.txt)"
    [ ! -e nh ] || fail "--format $f without HDF5 created its folder"
  done
  expect 0 "$QW" sweep "$C/threads.cfg" --format csv --out nh
  ;;
diverge)
  expect 0 "$QW" sweep "$C/diverge.cfg" --jobs 2 --out d
  grep -q "24 runs (3 points x 8 seeds), 8 diverged" out.txt || fail "summary: $(cat out.txt)"
  [ "$(rows d/runs.csv)" -eq 24 ] || fail "runs.csv has $(rows d/runs.csv) rows, expected 24"
  kd=$(column diverged d/runs.csv) kc=$(column divergence d/runs.csv) kt=$(column divergence_time_s d/runs.csv)
  # point 1 (kd = 6): every run diverged, with a reason and a time; points 0 and 2: none
  awk -F, -v d="$kd" -v c="$kc" -v t="$kt" 'NR > 1 {
      if ($2 == 1 && ($d != 1 || $c == "" || $t == "")) bad = 1
      if ($2 != 1 && ($d != 0 || $c != "" || $t != "")) bad = 1 }
    END { exit bad }' d/runs.csv || fail "diverged rows: $(cut -d, -f1-9 d/runs.csv | head -20)"
  ks=$(column diverged_share d/aggregate.csv)
  [ "$(awk -F, -v k="$ks" 'NR > 1 { printf "%s ", $k }' d/aggregate.csv)" = "0 1 0 " ] \
    || fail "diverged shares: $(cut -d, -f1-8 d/aggregate.csv)"
  # the points after the diverged one have their statistics
  km=$(column position_std_x_m_mean d/aggregate.csv)
  awk -F, -v k="$km" 'NR == 4 && $k > 0 { ok = 1 } END { exit !ok }' d/aggregate.csv \
    || fail "point 2 has no statistics: $(sed -n 4p d/aggregate.csv | cut -c1-200)"
  grep -q '"diverged_share": 1.0,' d/aggregate.json || fail "aggregate.json diverged share"
  ;;
div_codes)
  # every divergence code of the core's list, through runs.csv, runs.h5, --resume and
  # summary.json: a point for each (div_codes.cfg), none first
  need_h5
  codes=("" tilt position rate ground nonfinite command field)
  expect 0 "$QW" sweep "$C/div_codes.cfg" --jobs 2 --format both --out ref
  grep -q "16 runs (8 points x 2 seeds), 14 diverged" out.txt || fail "campaign: $(cat out.txt)"
  # runs.csv: each point's runs end on its code ("" for none), with a time for a divergence
  got=$("$PY" - ref/runs.csv <<'EOF2'
import csv, sys
for r in csv.DictReader(open(sys.argv[1], newline="")):
    print(r["point"], r["diverged"], r["divergence"] or "-", "t" if r["divergence_time_s"] else "-")
EOF2
)
  want=""
  for p in 0 1 2 3 4 5 6 7; do
    c=${codes[$p]}
    for s in 0 1; do
      if [ -z "$c" ]; then want+="$p 0 - -"$'\n'; else want+="$p 1 $c t"$'\n'; fi
    done
  done
  [ "$got"$'\n' = "$want" ] || fail "runs.csv divergence columns: $got"
  grep -q unknown ref/runs.csv && fail "runs.csv names a code 'unknown'"
  # runs that end before the statistics window (0.5 s; all but none's and nonfinite's):
  # every statistic empty, standard deviations too, never 0
  "$PY" - ref/runs.csv <<'EOF2' || fail "statistics of runs without samples: not empty"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
stats = [k for k in rows[0] if k.startswith(("position_", "max_", "attitude_"))]
bad = [(r["run"], k, r[k]) for r in rows if r["point"] in "12346" for k in stats if r[k] != ""]
bad += [(r["run"], k, r[k]) for r in rows if r["point"] == "0" for k in stats if r[k] == ""]
print(bad[:5])
sys.exit(1 if bad or len(stats) != 13 else 0)
EOF2
  # runs.h5 holds the same codes, value by value
  h5csv ref ref
  # --resume reads every code back: runs.csv (and runs.h5) without a checkpoint or the
  # aggregates, as a kill leaves a folder of an earlier build, finished as the uninterrupted one
  for cut in 14 9; do
    d=resumed_$cut
    mkdir $d && cp ref/campaign.json ref/base.cfg ref/runs.h5 $d/
    head -n $((cut + 1)) ref/runs.csv > $d/runs.csv
    expect 0 "$QW" sweep "$C/div_codes.cfg" --jobs 2 --out $d --resume
    grep -q "$cut from an earlier invocation" out.txt || fail "resume of $cut rows: $(cat out.txt)"
    same ref $d
    h5same ref $d
  done
  # summary.json of each diverged run, flown alone by quadwind run: the code runs.csv has
  sets=(scenario.max_tilt scenario.max_pos_error scenario.max_rate scenario.ground_h
        "scenario.init_vel[2]" "scenario.init_pos[2]" wind.gust.v_peak vehicle.inertia
        controller.type controller.on_limit wind.field.enabled wind.field.outside)
  for p in 1 2 3 4 5 6 7; do
    args=()
    for k in "${!sets[@]}"; do
      v=$("$PY" - ref/runs.csv "$p" "$k" <<'EOF2'
import csv, sys
rows = [r for r in csv.reader(open(sys.argv[1], newline=""))]
print([r for r in rows[1:] if r[1] == sys.argv[2]][0][4 + int(sys.argv[3])])
EOF2
)
      key=${sets[$k]}
      case $key in
        *"[2]") args+=(--set "${key%\[2\]}=0,0,$v") ;;  # x and y are 0 in div_codes.cfg
        *) args+=(--set "$key=$v") ;;
      esac
    done
    seed=$(awk -F, -v p=$p '$2 == p { print $4; exit }' ref/runs.csv)
    expect 3 "$QW" run ref/base.cfg --seed "$seed" "${args[@]}" --out run_$p
    code=$("$PY" -c 'import json, sys; print(json.load(open(sys.argv[1]))["divergence"]["code"])' run_$p/summary.json)
    [ "$code" = "${codes[$p]}" ] || fail "point $p: summary.json's code '$code', runs.csv's '${codes[$p]}'"
  done
  ;;
bad_input)
  # each: message FILE:LINE: KEY, exit 2, nothing created
  bad() {  # bad NAME EXPECTED_MESSAGE [options]: the campaign is on stdin
    local name=$1 msg=$2; shift 2
    cat > $name.cfg
    expect 2 "$QW" sweep $name.cfg --out out_$name "$@"
    grep -qF -- "$msg" err.txt || fail "$name: expected '$msg', got: $(cat err.txt)"
    [ ! -e out_$name ] || fail "$name: the output folder was created"
  }
  bad unknown_key "unknown_key.cfg:3: wind.shear.vref: unknown parameter key in sweep" <<'EOF'
seeds = 2;
sweep = (
  { key = "wind.shear.vref"; values = [1.0, 2.0]; }
);
EOF
  bad empty_list "empty_list.cfg:4: wind.shear.v_ref: empty list of values" <<'EOF'
seeds = 2;
sweep = (
  { key = "wind.shear.v_ref";
    values = []; }
);
EOF
  bad zero_step "zero_step.cfg:3: wind.gust.v_peak: range step is zero" <<'EOF'
seeds = 2;
sweep = ( { key = "wind.gust.v_peak"; from = 1.0; to = 5.0;
            step = 0.0; } );
EOF
  bad too_many "too_many.cfg:2: seeds: 2000 seeds x 91 points = 182000 runs, more than the maximum of 100000 without --force" <<'EOF'
name = "big";
seeds = 2000;
sweep = ( { key = "wind.shear.v_ref"; from = 1.0; to = 10.0; step = 0.1; } );
EOF
  expect 0 "$QW" sweep too_many.cfg --force --dry-run
  grep -q "182000 runs" out.txt || fail "--force --dry-run: $(cat out.txt)"
  bad wrong_sign "wrong_sign.cfg:2: wind.shear.v_ref: range from 5 to 1 with step 1 is empty" <<'EOF'
seeds = 2;
sweep = ( { key = "wind.shear.v_ref"; from = 5.0; to = 1.0; step = 1.0; } );
EOF
  bad bad_value "bad_value.cfg:4: vehicle.mass = -1 must be >= 0.001" <<'EOF'
seeds = 2;
sweep = ( { key = "vehicle.mass";
            values = [1.4,
                      -1.0]; } );
EOF
  bad bad_enum "bad_enum.cfg:2: aero.case: 'fluttering'" <<'EOF'
seeds = 2;
sweep = ( { key = "aero.case"; values = ["none", "fluttering"]; } );
EOF
  bad top_level "top_level.cfg:2: seedz: unknown campaign setting" <<'EOF'
seeds = 2;
seedz = 3;
EOF
  bad scenario_top "scenario_top.cfg:2: vehicle: scenario settings go inside base" <<'EOF'
seeds = 2;
vehicle = { mass = 2.0; };
EOF
  bad base_key "base_key.cfg:3: base.scenario.durashun: unknown key" <<'EOF'
seeds = 2;
base = {
  scenario = { durashun = 5.0; };
};
EOF
  bad base_file "base_file.cfg:2: base: nowhere.cfg: cannot read the file" <<'EOF'
seeds = 2;
base = "nowhere.cfg";
EOF
  bad zip_len "zip_len.cfg:4: aero.case: combine = \"zip\" needs sweeps of the same length" <<'EOF'
seeds = 2;
combine = "zip";
sweep = ( { key = "wind.shear.v_ref"; values = [1.0, 2.0]; },
          { key = "aero.case"; values = ["none"]; } );
EOF
  bad syntax "syntax.cfg:2: syntax error" <<'EOF'
seeds = 2;
sweep = ( { key = "wind.shear.v_ref"; values = [1.0; } );
EOF
  bad stats "stats.cfg:2: stats: unknown statistic 'position_sdt'" <<'EOF'
seeds = 2;
stats = ["position_sdt"];
EOF
  bad seeds0 "seeds0.cfg:1: seeds: expected a whole number" <<'EOF'
seeds = 0;
EOF
  bad point "point.cfg:3: scenario.stats_t0 (20 s) must be before the end (10 s) (at sweep point 1: scenario.duration=10)" <<'EOF'
seeds = 2;
base = { scenario = { duration = 30.0; }; };
sweep = ( { key = "scenario.duration"; values = [30.0, 10.0]; } );
EOF
  # a base scenario file, relative to the campaign file: fine
  mkdir -p sub && printf 'scenario = { duration = 3.0; stats_t0 = 1.0; };\n' > sub/short.cfg
  printf 'seeds = 2;\nbase = "short.cfg";\nset = ["wind.shear.v_ref=4"];\n' > sub/ok.cfg
  expect 0 "$QW" sweep sub/ok.cfg --out ok
  grep -q ' v_ref = 4.0;' ok/base.cfg || fail "base file + set: $(grep -n v_ref ok/base.cfg)"
  grep -q ' duration = 3.0;' ok/base.cfg || fail "base file: $(grep -n duration ok/base.cfg)"
  # usage errors
  expect 2 "$QW" sweep
  expect 2 "$QW" sweep sub/ok.cfg --jobs 0
  expect 2 "$QW" sweep sub/ok.cfg --bogus
  expect 2 "$QW" sweep sub/ok.cfg --format xml
  grep -q "format 'xml': expected csv, hdf5 or both" err.txt || fail "--format xml: $(cat err.txt)"
  expect 0 "$QW" sweep --help
  grep -q "usage: quadwind sweep FILE" out.txt || fail "sweep --help"
  ;;
progress)
  command -v script >/dev/null 2>&1 || { echo "SKIP: no 'script' to make a terminal"; exit 77; }
  script -qec "'$QW' sweep '$C/threads.cfg' --jobs 2 --out tty" /dev/null > tty.txt 2>&1 \
    || fail "sweep on a terminal failed: $(tail -c 300 tty.txt)"
  tr '\r' '\n' < tty.txt | grep -q '24/24 runs (100%).*runs/s.*ETA' || fail "no progress on a terminal: $(tr '\r' '\n' < tty.txt | head -5)"
  expect 0 "$QW" sweep "$C/threads.cfg" --jobs 2 --out notty
  [ ! -s err.txt ] || fail "progress without a terminal: $(head -c 200 err.txt)"
  ;;
examples)
  for f in "$SRC"/scenarios/campaigns/*.cfg; do
    expect 0 "$QW" sweep "$f" --dry-run
    grep -q "runs" out.txt || fail "$f: $(cat out.txt err.txt)"
  done
  ;;
*)
  echo "unknown test $T"
  exit 1
  ;;
esac
if [ $fails -ne 0 ]; then
  echo "$T: $fails failure(s)"
  exit 1
fi
echo "$T: ok"
exit 0
