#!/usr/bin/env bash
# cli_test.sh TEST QUADWIND SOURCE_DIR WORK_DIR: one test of the command-line tool.
set -u
T=$1 QW=$2 SRC=$3 W=$4
. "$SRC/tests/lib.sh"  # the work folder, fail, expect
# json_num FILE KEY [SUBKEY]: a number from summary.json
json_num() {
  if [ $# -eq 2 ]; then grep -o "\"$2\": [-0-9.eE+]*" "$1" | head -1 | awk '{print $2}'
  else grep -o "\"$2\": {[^}]*}" "$1" | grep -o "\"$3\": [-0-9.eE+]*" | awk '{print $2}'; fi
}
short="--set scenario.duration=12 --set scenario.stats_t0=10.5"

case $T in
help)
  for c in run paper check params plot sweep wind; do
    expect 0 "$QW" $c --help
    grep -q "usage: quadwind $c" out.txt || fail "$c --help prints no usage"
  done
  expect 0 "$QW" --help
  expect 2 "$QW"
  expect 2 "$QW" fly
  grep -q "unknown command" err.txt || fail "no message for an unknown command"
  expect 2 "$QW" run --bogus
  grep -q "unknown option '--bogus'" err.txt || fail "no message for a bad option"
  expect 2 "$QW" run --seed
  expect 2 "$QW" run --seed -3
  expect 0 "$QW" version
  ;;
run_files)
  expect 0 "$QW" run $short --out r
  for f in timeseries.csv summary.json scenario.cfg; do [ -s r/$f ] || fail "r/$f missing"; done
  head -1 r/timeseries.csv | grep -q '^t_s,x_m,y_m,z_m,h_m,' || fail "time series header"
  for col in roll_deg omega4_radps x_cmd_m shear_x_mps gust_x_mps turb_z_mps wind_y_mps airspeed_x_mps; do
    head -1 r/timeseries.csv | tr ',' '\n' | grep -qx $col || fail "column $col missing"
  done
  rows=$(($(wc -l < r/timeseries.csv) - 1))
  [ "$rows" -eq 1201 ] || fail "expected 1201 rows at 100 Hz over 12 s, got $rows"
  ncol=$(head -1 r/timeseries.csv | tr ',' '\n' | wc -l)
  awk -F, -v n="$ncol" 'NF != n { bad = 1 } END { exit bad }' r/timeseries.csv || fail "ragged rows"
  for k in scenario case seed window_s position_std_m position_mean_error_m max_position_error_m \
           attitude_mean_deg attitude_std_deg diverged; do
    grep -q "\"$k\":" r/summary.json || fail "summary.json lacks $k"
  done
  grep -q '"scenario": "hover"' r/summary.json || fail "scenario name"
  grep -q '"case": "both"' r/summary.json || fail "case name"
  grep -q '"diverged": false' r/summary.json || fail "diverged flag"
  grep -q '"window_s": \[10.5, 12.0\]' r/summary.json || fail "window: $(grep window r/summary.json)"
  # the gust is zero before its start and 5 m/s after its peak (t >= 13 s)
  awk -F, 'NR > 1 && $1 < 9.99 && $29 != 0 { bad = 1 } END { exit bad }' r/timeseries.csv || fail "gust before onset"
  # the log rate is a parameter
  expect 0 "$QW" run $short --set scenario.log_rate=10 --out r10
  rows=$(($(wc -l < r10/timeseries.csv) - 1))
  [ "$rows" -eq 121 ] || fail "expected 121 rows at 10 Hz, got $rows"
  # an unwritable output folder is a clear error
  touch afile
  expect 2 "$QW" run $short --out afile/sub
  grep -q "afile" err.txt || fail "no message naming the bad folder"
  ;;
same_seed)
  expect 0 "$QW" run $short --seed 7 --out a
  expect 0 "$QW" run $short --seed 7 --out b
  expect 0 "$QW" run $short --seed 8 --out c
  cmp -s a/timeseries.csv b/timeseries.csv || fail "same seed, different time series"
  cmp -s a/timeseries.csv c/timeseries.csv && fail "another seed, same time series"
  grep -q '"seed": 7' a/summary.json || fail "seed not in the summary"
  ;;
bad_input)
  # each case: a scenario text; exit 2 with file:line: key in the message; nothing simulated
  n=0
  check_bad() {  # check_bad LINE KEY TEXT
    n=$((n + 1)); printf '%b' "$3" > bad$n.cfg
    expect 2 "$QW" run bad$n.cfg --out out$n
    grep -q "bad$n.cfg:$1" err.txt || fail "case $n: no file:line ($1) in: $(cat err.txt)"
    [ -z "$2" ] || grep -q -- "$2" err.txt || fail "case $n: key $2 not named in: $(cat err.txt)"
    [ "$(wc -l < err.txt)" -eq 1 ] || fail "case $n: more than one line of message"
    [ -e out$n ] && fail "case $n: an output folder was left behind"
  }
  check_bad 2 "" 'vehicle = { mass = 1.45 \n'
  check_bad 2 "vehicle.mas" 'vehicle = {\n  mas = 1.45;\n};\n'
  check_bad 1 "vehicle.mass" 'vehicle = { mass = "heavy"; };\n'
  check_bad 1 "vehicle.mass" 'vehicle = { mass = 0.0; };\n'
  check_bad 1 "vehicle.mass" 'vehicle = { mass = -1.0; };\n'
  check_bad 3 "vehicle.inertia" '# comment\n\nvehicle = { inertia = [0.041, 0.0, 0.043]; };\n'
  check_bad 1 "vehicle.inertia" 'vehicle = { inertia = [0.041, 0.043]; };\n'
  check_bad 1 "scenario.dt" 'scenario = { dt = 0.0; };\n'
  check_bad 1 "scenario.dt" 'scenario = { dt = -0.001; };\n'
  check_bad 1 "wind.shear.z0" 'wind = { shear = { z0 = 0.0; }; };\n'
  check_bad 2 "vehicle.omega_min" 'vehicle = {\n omega_min = 900.0;\n omega_max = 800.0; };\n'
  check_bad 1 "vehicle.layout" 'vehicle = { layout = "hexa"; };\n'
  check_bad 1 "wind.shear.enabled" 'wind = { shear = { enabled = 3; }; };\n'
  check_bad 1 "scenario.kind" 'scenario = { kind = 1; };\n'
  check_bad 1 "vehicle.mass" 'vehicle = { mass = 1e400; };\n'
  check_bad 1 "aero.case" 'aero = { case = "all"; };\n'
  check_bad 1 "" '\x01\x02garbage\xff'
  check_bad 1 "" ''
  check_bad 1 "" '# only a comment\n\n'
  check_bad 1 "scenario.dt" 'scenario = { dt = 1e-320; };\n'
  check_bad 1 "" "$(printf 'k%.0s' $(seq 1 6000)) = 1;\n"
  check_bad 1 "foo.bar" 'foo = { bar = 1; };\n'
  check_bad 1 "vehicle.mass.x" 'vehicle = { mass = { x = 1.0; }; };\n'
  check_bad 1 "" 'vehicle = { inertia = [0.04, "a", 0.04]; };\n'
  check_bad 1 "vehicle.inertia" 'vehicle = { inertia = ("a", 0.04, 0.04); };\n'
  check_bad 1 "wind.turbulence.sigma" 'wind = { turbulence = { sigma = [-1.0, 1.0, 1.0]; }; };\n'
  check_bad 1 "wind.shear.z0" 'wind = { shear = { z0 = -0.1; }; };\n'
  check_bad 1 "scenario.stats_t1" 'scenario = { stats_t0 = 30.0; stats_t1 = 25.0; };\n'
  check_bad 1 "scenario.log_rate" 'scenario = { log_rate = 5000.0; };\n'
  check_bad 1 "scenario.log_digits" 'scenario = { log_digits = 18; };\n'
  check_bad 1 "scenario.log_digits" 'scenario = { log_digits = 8; };\n'
  check_bad 1 "" 'vehicle = { mass = 1.0; mass = 2.0; };\n'
  check_bad 1 "wind.gust.t_peak" 'wind = { gust = { t_peak = 0.0; }; };\n'
  check_bad 1 "controller.tilt_max" 'controller = { tilt_max = 95.0; };\n'
  check_bad 1 "scenario.init_euler" 'scenario = { init_euler = [0.0, 200.0, 0.0]; };\n'
  check_bad 1 "aero.flapping" 'aero = { flapping = "yes"; };\n'
  check_bad 1 "scenario.init_pos" 'scenario = { init_pos = [0.0, 0.0, 1.0]; };\n'
  check_bad 1 "controller.vel_x.kp" 'controller = { vel_x = { kp = -12.0; }; };\n'
  [ $n -ge 30 ] || fail "only $n malformed files"

  # overrides: the message names --set and the key
  expect 2 "$QW" run --set vehicle.mass=nan --out o1
  grep -q -- "--set vehicle.mass" err.txt || fail "NaN override: $(cat err.txt)"
  expect 2 "$QW" run --set vehicle.mass=-2 --out o2
  grep -q -- "--set vehicle.mass" err.txt || fail "negative override: $(cat err.txt)"
  expect 2 "$QW" run --set no.such.key=1 --out o3
  grep -q "unknown key 'no.such.key'" err.txt || fail "unknown override key: $(cat err.txt)"
  expect 2 "$QW" run --set vehicle.mass --out o4
  expect 2 "$QW" run missing.cfg --out o5
  grep -q "missing.cfg" err.txt || fail "missing file not named"
  ls o1 o2 o3 o4 o5 2>/dev/null | grep -q . && fail "an output folder was left behind"
  ;;
divergence)
  # no roll-rate loop: the wind rolls the vehicle over; exit 3, series flushed, summary says so
  expect 3 "$QW" run $short --set controller.rate_roll.kp=0 --set controller.rate_roll.ki=0 \
    --set controller.rate_roll.kd=0 --out d
  grep -q "diverged at t = " err.txt || fail "no divergence message: $(cat err.txt)"
  grep -q '"diverged": true' d/summary.json || fail "summary does not say diverged"
  tdiv=$(grep -o '"time_s": [0-9.eE+-]*' d/summary.json | awk '{print $2}')
  tlast=$(tail -1 d/timeseries.csv | cut -d, -f1)
  awk -v a="$tdiv" -v b="$tlast" 'BEGIN { exit !(a == b && a > 0) }' || fail "last row t=$tlast, divergence t=$tdiv"
  ;;
paper)
  expect 0 "$QW" paper --no-plots --out p $short
  for s in hover track; do for c in none flapping drag both; do
    [ -s p/$s/$c/summary.json ] || fail "p/$s/$c/summary.json missing"
    grep -q "\"case\": \"$c\"" p/$s/$c/summary.json || fail "$s/$c case name"
  done; done
  [ -s p/paper_table.md ] && [ -s p/paper_table.csv ] || fail "paper tables missing"
  grep -q "0.0241" p/paper_table.md && grep -q "0.4842" p/paper_table.md || fail "paper's figures missing"
  grep -q "hover | both" out.txt || fail "table not printed"
  # the table's numbers are the summaries' numbers
  x=$(json_num p/hover/both/summary.json position_std_m x)
  xt=$(awk -F, '$1 == "hover" && $2 == "both" { print $3 }' p/paper_table.csv)
  awk -v a="$x" -v b="$xt" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-5 * a) }' || fail "table $xt vs summary $x"
  ;;
presets)
  # the shipped presets reproduce the built-in defaults exactly
  expect 0 "$QW" run "$SRC/scenarios/paper_hover.cfg" $short --out f
  expect 0 "$QW" run $short --out d
  cmp -s f/timeseries.csv d/timeseries.csv || fail "paper_hover.cfg differs from the defaults"
  expect 0 "$QW" run "$SRC/scenarios/paper_track.cfg" $short --out ft
  expect 0 "$QW" run --preset track $short --out dt
  cmp -s ft/timeseries.csv dt/timeseries.csv || fail "paper_track.cfg differs from --preset track"
  # a run's scenario.cfg flies the same run again
  expect 0 "$QW" run d/scenario.cfg --out again
  cmp -s d/timeseries.csv again/timeseries.csv || fail "scenario.cfg does not reproduce the run"
  for f in "$SRC"/scenarios/*.cfg; do expect 0 "$QW" check "$f"; done
  ;;
check)
  expect 0 "$QW" check "$SRC/scenarios/paper_hover.cfg"
  grep -qx ok out.txt || fail "check prints ok"
  printf 'scenario = {\n  duration = 5.0;\n  stats_t0 = 9.0;\n};\n' > w.cfg
  expect 2 "$QW" check w.cfg
  grep -q "w.cfg:3: scenario.stats_t0" err.txt || fail "cross-check message: $(cat err.txt)"
  # without FILE: what run would fly without one (the defaults)
  expect 0 "$QW" check
  expect 2 "$QW" check a.cfg b.cfg
  ;;
params)
  expect 0 "$QW" params
  for k in vehicle.mass controller.rate_yaw.kd wind.turbulence.sigma scenario.dt aero.case; do
    grep -q "^$k " out.txt || fail "params lacks $k"
  done
  ;;
overrides)
  # arrays, angles in degrees, enums, booleans and the case
  expect 0 "$QW" run $short --set "scenario.init_euler=[0,0,90]" --set scenario.yaw_cmd=90 --case drag \
    --set wind.turbulence.enabled=false --set "vehicle.inertia=0.05,0.05,0.06" --out o
  grep -q '"case": "drag"' o/summary.json || fail "--case"
  grep -q 'init_euler = \[0.0, 0.0, 90.0\]' o/scenario.cfg || fail "init_euler in scenario.cfg: $(grep init_euler o/scenario.cfg)"
  grep -q 'inertia = \[0.05, 0.05, 0.06\]' o/scenario.cfg || fail "inertia array"
  yaw=$(json_num o/summary.json attitude_mean_deg yaw)
  awk -v y="$yaw" 'BEGIN { exit !(y > 89.9 && y < 90.1) }' || fail "yaw held at 90 deg: $yaw"
  awk -F, 'NR > 1 && $32 != 0 { bad = 1 } END { exit bad }' o/timeseries.csv || fail "turbulence not off"
  ;;
plot)
  # quadwind paper draws the study's figures and writes the report
  expect 0 "$QW" paper --out p $short
  for f in report.html report.md figures/hover_position.png figures/track_attitude.png \
           hover/both/figures/position.png track/drag/figures/wind.png; do
    [ -s p/$f ] || fail "p/$f missing"
  done
  grep -q 'report.html' out.txt || fail "paper does not point to the report"
  # quadwind plot on a run folder
  expect 0 "$QW" run $short --out r
  expect 0 "$QW" plot r
  for f in position attitude wind rotors error path; do
    [ -s r/figures/$f.png ] && [ -s r/figures/$f.gp ] || fail "r/figures/$f missing"
  done
  [ -s r/report.html ] || fail "no report for a run folder"
  grep -q "viewer in r/viewer.html" out.txt && [ -s r/viewer.html ] || fail "plot does not say where the viewer is: $(cat out.txt)"
  expect 2 "$QW" plot
  expect 2 "$QW" plot nowhere
  ;;
no_gnuplot)
  # without gnuplot on the PATH: paper still writes every result and says how to get figures
  mkdir -p emptybin
  expect 0 env PATH="$PWD/emptybin" "$QW" paper --out p $short
  grep -qi "gnuplot" err.txt || fail "no message about gnuplot: $(cat err.txt)"
  grep -q "apt-get install gnuplot-nox" err.txt || fail "no hint how to get the figures"
  [ -s p/paper_table.csv ] && [ -s p/hover/both/summary.json ] && [ -s p/report.html ] || fail "results missing"
  ls p/figures/*.png >/dev/null 2>&1 && fail "figures without gnuplot?"
  expect 0 "$QW" run $short --out r
  expect 2 env PATH="$PWD/emptybin" "$QW" plot r
  grep -q "apt-get install gnuplot-nox" err.txt || fail "plot without gnuplot: $(cat err.txt)"
  ;;
*) fail "unknown test $T" ;;
esac
[ $fails -eq 0 ] && echo "cli_$T: ok" || { echo "cli_$T: $fails failure(s)"; exit 1; }
