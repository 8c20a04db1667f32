#!/usr/bin/env bash
# cli_field_test.sh TEST QUADWIND SOURCE_DIR WORK_DIR: gridded wind fields (wind.field.*,
# docs/wind.md "Gridded wind fields") from the command line, as a user flies them. The
# fields are written here from CDL text with ncgen (netcdf-bin).
set -u
T=$1 QW=$2 SRC=$3 W=$4
. "$SRC/tests/lib.sh"  # the work folder, fail, expect
command -v ncgen >/dev/null || { echo "ncgen missing (apt-get install netcdf-bin)"; exit 77; }
short="--set scenario.duration=25 --set scenario.stats_t0=5"

# a field 3 m/s east (u) and 1 m/s north (v), rising by 0.1 m/s per m of height, in two frames
# 100 s apart (the second 20 % stronger), over x, y in [-100, 100] m, z in [0, 50] m
cat >field.cdl <<'EOF'
netcdf field {
dimensions: x = 2 ; y = 2 ; z = 2 ; time = 2 ;
variables:
  double x(x) ; x:units = "m" ; x:axis = "X" ;
  double y(y) ; y:units = "m" ; y:axis = "Y" ;
  double z(z) ; z:units = "m" ; z:axis = "Z" ;
  double time(time) ; time:units = "s" ; time:axis = "T" ;
  double u(time, z, y, x) ; u:units = "m s-1" ; u:standard_name = "eastward_wind" ;
  double v(time, z, y, x) ; v:units = "m s-1" ; v:standard_name = "northward_wind" ;
  double w(time, z, y, x) ; w:units = "m s-1" ; w:standard_name = "upward_air_velocity" ;
data:
  x = -100, 100 ; y = -100, 100 ; z = 0, 50 ; time = 0, 100 ;
  u = 3, 3, 3, 3, 8, 8, 8, 8, 3.6, 3.6, 3.6, 3.6, 9.6, 9.6, 9.6, 9.6 ;
  v = 1, 1, 1, 1, 1, 1, 1, 1, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2 ;
  w = 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 ;
}
EOF
ncgen -o field.nc field.cdl || fail "ncgen"
mkdir -p sc && printf 'wind = { shear = { enabled = false; }; field = { enabled = true; file = "../field.nc"; }; };\n' >sc/f.cfg

case $T in
run)
  # a scenario file names the field relative to itself; the run's files carry it
  expect 0 "$QW" run sc/f.cfg $short --out r1
  head -1 r1/timeseries.csv | grep -q ',field_x_mps,field_y_mps,field_z_mps$' || fail "no field columns: $(head -1 r1/timeseries.csv)"
  grep -q "file = \"$PWD/field.nc\"" r1/scenario.cfg || fail "scenario.cfg lacks the field's path: $(grep -n file r1/scenario.cfg)"
  python3 - "$PWD" <<'EOF' || fail "model.json or the field columns"
import csv, json, sys
d = sys.argv[1]
m = json.load(open(d + "/r1/model.json"))
assert m["wind.field.file"]["value"] == d + "/field.nc", m["wind.field.file"]
rows = list(csv.DictReader(open(d + "/r1/timeseries.csv")))
r = rows[-1]  # t = 25 s, h near 5 m: u = 3 + 0.1 h, v = 1, times 1 + 0.2 t / 100
h, t = float(r["h_m"]), float(r["t_s"])
k = 1 + 0.2 * t / 100
assert abs(float(r["field_y_mps"]) - k * (3 + 0.1 * h)) < 1e-6, (r["field_y_mps"], h)  # east
assert abs(float(r["field_x_mps"]) - k * 1.0) < 1e-6, r["field_x_mps"]                 # north
assert abs(float(r["wind_y_mps"]) - float(r["field_y_mps"]) - float(r["gust_y_mps"]) - float(r["turb_y_mps"])) < 1e-9
EOF
  # the run's own scenario.cfg flies it again, byte for byte
  expect 0 "$QW" run r1/scenario.cfg --out r2
  cmp -s r1/timeseries.csv r2/timeseries.csv || fail "scenario.cfg does not fly the same run"
  # --set, and params lists the key with the path
  expect 0 "$QW" run $short --set wind.field.file=field.nc --set wind.field.enabled=true --set wind.shear.enabled=false --out r3
  cmp -s r1/timeseries.csv r3/timeseries.csv || fail "--set and the file differ"
  expect 0 "$QW" params sc/f.cfg
  grep -q "^wind.field.file .*$PWD/field.nc" out.txt || fail "params: $(grep field out.txt)"
  # placed elsewhere (heading 0: the field's x, its u, to the north)
  expect 0 "$QW" run sc/f.cfg $short --set wind.field.heading=0 --out r4
  python3 - "$PWD" <<'EOF' || fail "heading 0"
import csv, sys
r = list(csv.DictReader(open(sys.argv[1] + "/r4/timeseries.csv")))[-1]
h, t = float(r["h_m"]), float(r["t_s"])
k = 1 + 0.2 * t / 100
assert abs(float(r["field_x_mps"]) - k * (3 + 0.1 * h)) < 1e-6, r["field_x_mps"]
assert abs(float(r["field_y_mps"]) + k * 1.0) < 1e-6, r["field_y_mps"]  # its y is west
EOF
  ;;
bad)
  # each a message naming the file or the key, exit 2, nothing written
  expect 2 "$QW" run --set wind.field.file=nothere.nc --out b1
  grep -q "wind.field.file=nothere.nc: 'nothere.nc': cannot open: No such file or directory" err.txt || fail "missing: $(cat err.txt)"
  head -c 300 /dev/urandom >junk.nc
  expect 2 "$QW" run --set wind.field.file=junk.nc --out b2
  grep -q "junk.nc: not a NetCDF file" err.txt || fail "junk: $(cat err.txt)"
  printf 'wind = { field = { enabled = true; }; };\n' >nofile.cfg
  expect 2 "$QW" run nofile.cfg --out b3
  grep -q "nofile.cfg:1: wind.field.enabled: no field given" err.txt || fail "no file: $(cat err.txt)"
  printf 'wind = { field = { file = "gone.nc"; }; };\n' >gone.cfg
  expect 2 "$QW" check gone.cfg
  grep -q "gone.cfg:1: wind.field.file: '.*gone.nc': cannot open" err.txt || fail "gone: $(cat err.txt)"
  printf 'wind = { field = { file = 3; }; };\n' >num.cfg
  expect 2 "$QW" check num.cfg
  grep -q "num.cfg:1: wind.field.file: expected a file's path in quotes" err.txt || fail "a number: $(cat err.txt)"
  expect 2 "$QW" run sc/f.cfg --set wind.field.outside=far
  grep -q "wind.field.outside: unknown value 'far' (one of: clamp, zero, stop)" err.txt || fail "outside: $(cat err.txt)"
  [ ! -e b1 ] && [ ! -e b2 ] && [ ! -e b3 ] || fail "a refused run left a folder"
  ;;
outside)
  # placed 250 m east of the vehicle: stop ends the run with the code "field" (exit 3), zero
  # flies without it, clamp with the edge's wind
  expect 3 "$QW" run sc/f.cfg $short --set wind.field.origin=0,250,0 --set wind.field.outside=stop --out s
  grep -q '"code": "field"' s/summary.json || fail "stop: $(cat s/summary.json)"
  grep -q "left the wind field" err.txt || fail "stop: $(cat err.txt)"
  expect 0 "$QW" run sc/f.cfg $short --set wind.field.origin=0,250,0 --set wind.field.outside=zero --out z
  tail -1 z/timeseries.csv | grep -q ',0.0,0.0,0.0$' || fail "zero: $(tail -1 z/timeseries.csv)"
  expect 0 "$QW" run sc/f.cfg $short --set wind.field.origin=0,250,0 --out c
  tail -1 c/timeseries.csv | grep -q ',0.0,0.0,0.0$' && fail "clamp gave no wind"
  true
  ;;
sweep)
  # a campaign sweeps the field's placement; its runs fly batched (the vehicles share the
  # field) and give the same bytes one by one; a run that leaves the field ends with "field"
  cat >camp.cfg <<'EOF'
name = "fieldsweep";
seed = 3;
seeds = 2;
base = {
  scenario = { duration = 25.0; stats_t0 = 5.0; };
  wind = { shear = { enabled = false; }; field = { enabled = true; file = "field.nc"; outside = "stop"; }; };
};
combine = "grid";
sweep = ( { key = "wind.field.heading"; values = [0.0, 45.0, 90.0, 135.0]; },
          { key = "wind.field.scale"; values = [1.0, 0.02]; } );
stats = ["position_std", "max_position_error"];
EOF
  expect 0 "$QW" sweep camp.cfg --out batched --jobs 2
  QUADWIND_LANES=0 expect 0 "$QW" sweep camp.cfg --out alone --jobs 1
  [ "$(grep -c ',field,' batched/runs.csv)" -eq 8 ] || fail "scale 0.02 (the field 4 m wide) should stop 8 runs: $(cut -c1-200 batched/runs.csv)"
  python3 - batched/runs.csv alone/runs.csv <<'EOF' || fail "batched and one by one differ"
import csv, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
assert len(a) == len(b) == 16
for x, y in zip(a, b):
    for k in x:
        if k.endswith("_s") and "time" in k and "stop" not in k:
            continue  # timings
        if x[k] == y[k]:
            continue
        fx, fy = float(x[k]), float(y[k])
        assert abs(fx - fy) <= 1e-9 * (1 + abs(fy)), (k, x[k], y[k])
EOF
  expect 0 "$QW" sweep camp.cfg --out batched --resume
  ;;
*) fail "unknown test $T" ;;
esac
echo "cli_field $T: ok"
