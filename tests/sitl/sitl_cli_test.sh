#!/usr/bin/env bash
# sitl_cli_test.sh TEST QUADWIND SOURCE_DIR WORK_DIR: quadwind sitl as a user runs it, without
# a peer: its options and keys, one message naming file, line and key for each mistake and
# exit code 2 with nothing written; the motor map of every vehicle; the files of a run that
# no peer joined.
set -u
T=$1 QW=$2 SRC=$3 W=$4
. "$SRC/tests/lib.sh"  # the work folder, fail, expect
has() { grep -qF -- "$1" err.txt || fail "no '$1' in: $(cat err.txt)"; }
nothing() { [ -e "$1" ] && fail "$1 was written on bad input"; return 0; }
# a free port of the loopback
port() { python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
# the bridge with no peer: sitl.wait = 0.2 s, then exit 4 (no peer)
nopeer() { expect 4 "$QW" sitl "$@" --port "$(port)" --set sitl.wait=0.2 --set scenario.stats_t0=0; }

case $T in
usage)
  expect 2 "$QW" sitl
  has "usage: quadwind sitl px4|ardupilot"
  expect 2 "$QW" sitl betaflight
  has "quadwind sitl: 'betaflight': expected px4 or ardupilot"
  expect 0 "$QW" help sitl
  grep -qF -- "--address ADDR" out.txt || fail "help sitl lacks --address"
  grep -qF "127.0.0.1" out.txt || fail "help sitl does not say the default address"
  expect 0 "$QW" help
  grep -qF "sitl px4|ardupilot" out.txt || fail "quadwind help lacks sitl"
  expect 2 "$QW" sitl px4 --jobs 2
  has "--jobs is not an option of sitl"
  expect 2 "$QW" sitl px4 --port 70000 --out r1
  has "--port '70000': expected a port number from 1 to 65535"; nothing r1
  expect 2 "$QW" sitl px4 --port x --out r1
  has "--port 'x'"; nothing r1
  expect 2 "$QW" sitl ardupilot --address localhost --out r1
  has "--address localhost: not a numeric IPv4 or IPv6 address"; nothing r1
  expect 2 "$QW" sitl px4 --address 192.0.2.1 --port "$(port)" --out r1
  has "cannot bind 192.0.2.1:"; nothing r1
  ;;
port_in_use)
  # a port another program holds: refused at once, nothing written
  python3 -c 'import socket, sys, time
s = socket.socket(); s.bind(("127.0.0.1", 0)); s.listen(1)
print(s.getsockname()[1], flush=True); time.sleep(10)' > held.txt &
  holder=$!
  for i in 1 2 3 4 5 6 7 8 9 10; do [ -s held.txt ] && break; sleep 0.2; done
  p=$(cat held.txt)
  expect 2 "$QW" sitl px4 --port "$p" --set sitl.wait=2 --out r1
  has "cannot bind 127.0.0.1:$p (TCP): Address already in use"; nothing r1
  kill "$holder" 2>/dev/null
  wait "$holder" 2>/dev/null
  ;;
keys)
  # the group sitl = { ... } of a scenario file: each mistake at its line
  printf 'scenario = { duration = 5.0; stats_t0 = 0.0; };\nsitl = {\n  gps_rat = 5.0;\n};\n' > k1.cfg
  expect 2 "$QW" sitl px4 k1.cfg --out r1
  has "k1.cfg:3: sitl.gps_rat: unknown key; did you mean 'sitl.gps_rate'?"; nothing r1
  printf 'sitl = {\n  home = [47.0, 8.0];\n};\n' > k2.cfg
  expect 2 "$QW" sitl px4 k2.cfg --out r1
  has "k2.cfg:2: sitl.home: expected 3 values, got 2"
  printf 'sitl = {\n\n  baro_noise = -1.0;\n};\n' > k3.cfg
  expect 2 "$QW" sitl px4 k3.cfg --out r1
  has "k3.cfg:3: sitl.baro_noise = -1 must be >= 0 Pa"
  printf 'sitl = {\n  frame = "tricopter";\n};\n' > k4.cfg
  expect 2 "$QW" sitl px4 k4.cfg --out r1
  has "k4.cfg:2: sitl.frame: 'tricopter' is not one of auto, identity, quad_x"
  printf 'sitl = {\n  stand = 1;\n};\n' > k5.cfg
  expect 2 "$QW" sitl px4 k5.cfg --out r1
  has "k5.cfg:2: sitl.stand: expected true or false"
  printf 'sitl = 3;\n' > k6.cfg
  expect 2 "$QW" sitl px4 k6.cfg --out r1
  has "k6.cfg:1: sitl: expected a group"
  printf 'sitl = {\n  rate = 300.0;\n};\n' > k7.cfg
  expect 2 "$QW" sitl px4 k7.cfg --out r1
  has "k7.cfg:2: sitl.rate: 300 Hz is not a whole division of the step rate"
  printf 'sitl = {\n  home = [95.0, 8.0, 400.0];\n};\n' > k8.cfg
  expect 2 "$QW" sitl px4 k8.cfg --out r1
  has "k8.cfg:2: sitl.home: latitude 95 deg is outside [-90, 90]"
  printf 'sitl = {\n  mag_rate = 500.0;\n};\n' > k9.cfg
  expect 2 "$QW" sitl px4 k9.cfg --out r1
  has "k9.cfg:2: sitl.mag_rate: 500 Hz is above sitl.rate (250 Hz)"
  # the scenario's own keys keep io's messages, lines and all
  printf 'sitl = { rate = 250.0; };\nvehicle = {\n  mas = 1.0;\n};\n' > k10.cfg
  expect 2 "$QW" sitl px4 k10.cfg --out r1
  has "k10.cfg:3: vehicle.mas: unknown key; did you mean 'vehicle.mass'?"
  # --set
  expect 2 "$QW" sitl px4 --set sitl.gps_latency=2 --out r1
  has "--set sitl.gps_latency=2: sitl.gps_latency = 2 must be <= 1 s"
  expect 2 "$QW" sitl px4 --set sitl.pwm=2000,1000 --out r1
  has "--set sitl.pwm: the full rotor's PWM (1000 us) must be above the stopped one's (2000 us)"
  expect 2 "$QW" sitl px4 --set sitl.motor_order=1,2,2,3 --out r1
  has "--set sitl.motor_order: rotor 2 is named twice"
  expect 2 "$QW" sitl px4 --set sitl.motor_order=1,2,3 --out r1
  has "--set sitl.motor_order: names 3 rotors; the vehicle has 4"
  expect 2 "$QW" sitl px4 --set sitl.frame=quad_x --out r1
  has "sitl.frame: quad_x: no rotor of the vehicle sits at motor 1's azimuth (45 deg)"
  expect 2 "$QW" sitl px4 --set scenario.dt=0.003 --out r1
  has "sitl.rate: 250 Hz is not a whole division of the step rate"
  expect 2 "$QW" sitl ardupilot --set scenario.kind=open-loop --out r1
  has "scenario.kind = open-loop"
  nothing r1
  ;;
vehicles)
  # every vehicle file and preset layout has its firmware motor table (sitl.frame auto)
  for v in paper:quad_plus_rev iris:quad_x crazyflie:quad_x hexacopter:hex_x; do
    f=${v%%:*}; want=${v##*:}
    nopeer px4 "$SRC/vehicles/$f.cfg" --out "v_$f"
    grep -q "\"frame\": \"$want\"" "v_$f/sitl.json" || fail "$f: frame $(grep '"frame"' "v_$f/sitl.json")"
  done
  for v in x:quad_x hex:hex_x octo:octo_cw_x x8:octoquad_x; do
    l=${v%%:*}; want=${v##*:}
    nopeer ardupilot --set vehicle.layout="$l" --out "l_$l"
    grep -q "\"frame\": \"$want\"" "l_$l/sitl.json" || fail "$l: frame $(grep '"frame"' "l_$l/sitl.json")"
  done
  grep -q '"motor_order": \[1, 2, 3, 4\]' v_iris/sitl.json || fail "iris: PX4's quad x order is the file's"
  # PX4's control allocation geometry of the vehicle, in the bridge's order
  grep -qx "param set CA_ROTOR2_KM -0.0600" v_iris/px4_rotors.txt || fail "iris: px4_rotors.txt: $(cat v_iris/px4_rotors.txt)"
  grep -qx "param set CA_ROTOR0_PY 0.2250" v_paper/px4_rotors.txt || fail "paper: px4_rotors.txt"
  # a geometry no table matches: refused with the way out; sitl.motor_order is the way
  # (a quad x whose spins are the firmware's quad x turned over)
  expect 2 "$QW" sitl px4 --set vehicle.layout=custom --set vehicle.rotors=4 \
    --set vehicle.rotor1.pos=0.16,0.16,0 --set vehicle.rotor2.pos=-0.16,-0.16,0 \
    --set vehicle.rotor3.pos=0.16,-0.16,0 --set vehicle.rotor4.pos=-0.16,0.16,0 \
    --set vehicle.rotor1.spin=cw --set vehicle.rotor2.spin=cw --set vehicle.rotor3.spin=ccw \
    --set vehicle.rotor4.spin=ccw --out r1
  has "sitl.frame: auto: no motor table fits the vehicle's 4 rotors"
  nopeer px4 --set sitl.motor_order=3,1,4,2 --out mo
  grep -q '"motor_order": \[3, 1, 4, 2\]' mo/sitl.json || fail "sitl.motor_order not used"
  ;;
files)
  # a run no peer joined: exit 4 with the message, and its files as quadwind run's
  printf 'scenario = { duration = 5.0; stats_t0 = 0.0; };\nsitl = {\n  home = [-35.363261, 149.16523, 584.0];\n  gps_rate = 5.0;\n};\n' > f.cfg
  nopeer ardupilot f.cfg --out run
  has "no peer within 0.2 s (sitl.wait)"
  for f in scenario.cfg model.json timeseries.csv summary.json sitl.json; do
    [ -s "run/$f" ] || fail "run/$f missing"
  done
  grep -q '"home": \[-35.363261, 149.16523, 584.0\]' run/sitl.json || fail "sitl.json keys: $(cat run/sitl.json)"
  grep -q '"gps_rate": 5' run/sitl.json || fail "sitl.json gps_rate"
  grep -q '"end": "no_peer"' run/sitl.json || fail "sitl.json end"
  # the folder's scenario.cfg flies again with quadwind run (the sitl keys are in sitl.json)
  expect 0 "$QW" run run/scenario.cfg --out again
  # interrupted while it waits: exit 130, the files written, the end named
  p=$(port)
  "$QW" sitl px4 --port "$p" --set scenario.stats_t0=0 --out int >int.out 2>int.err &
  pid=$!
  for i in $(seq 50); do grep -q "listening on" int.err 2>/dev/null && break; sleep 0.1; done
  kill -INT "$pid"
  wait "$pid"; rc=$?
  [ "$rc" -eq 130 ] || fail "SIGINT: exit $rc: $(cat int.err)"
  grep -q '"end": "signal"' int/sitl.json 2>/dev/null || fail "SIGINT: sitl.json end"
  grep -qF "interrupted at t = 0.000 s" int.err || fail "SIGINT: message: $(cat int.err)"
  ;;
*) echo "unknown test $T"; exit 2 ;;
esac
exit $((fails > 0))
