#!/usr/bin/env bash
# cli_files_test.sh TEST QUADWIND SOURCE_DIR WORK_DIR: a run's files as a
# Python (or pandas) user reads them (docs/output.md): model.json, timeseries.csv.
set -u
T=$1 QW=$2 SRC=$3 W=$4
. "$SRC/tests/lib.sh"  # the work folder, fail, expect
command -v python3 >/dev/null || { echo "python3 not found: skipped"; exit 77; }
short="--set scenario.duration=12 --set scenario.stats_t0=10.5"

case $T in
model_json)
  opts=(--case drag --set vehicle.mass=1.3 --set "scenario.init_euler=[0,0,30]"
        --set wind.turbulence.model=von-karman --preset track)
  expect 0 "$QW" run "${opts[@]}" $short --out r
  [ -s r/model.json ] && [ -s r/scenario.cfg ] && [ -s r/summary.json ] || fail "files: $(ls r)"
  ls r | grep -q '\.tmp$' && fail "a temporary left: $(ls r)"
  expect 0 "$QW" params "${opts[@]}" $short --json
  cp out.txt params.json
  expect 0 "$QW" params "${opts[@]}" $short
  cp out.txt params.txt
  # the run's model.json loads back from its own scenario.cfg to the same JSON
  expect 0 "$QW" params r/scenario.cfg --json
  cp out.txt reloaded.json
  python3 - r/model.json params.json params.txt reloaded.json <<'EOF' || fail "model.json"
import json, sys
model = json.load(open(sys.argv[1]))
same = json.load(open(sys.argv[2]))
reloaded = json.load(open(sys.argv[4]))
bad = []
if model != same: bad.append("model.json differs from quadwind params --json")
if model != reloaded: bad.append("model.json differs from the one of its scenario.cfg")
rows = {}
for line in open(sys.argv[3]).read().splitlines()[1:]:
    f = line.split()
    # key unit? value meaning: the unit column may be empty
    rows[f[0]] = line
keys = list(rows)
if sorted(keys) != sorted(model): bad.append("keys differ from quadwind params: %s" % (set(keys) ^ set(model)))
def num(x):
    return float(x)
for k, e in model.items():
    if set(e) != {"value", "unit"}: bad.append(k + ": fields " + str(e))
    line = rows.get(k, "")
    # the unit and the value as the table prints them (%.6g, names, commas for arrays)
    rest = line[len(k):].strip()
    if e["unit"]:
        if not rest.startswith(e["unit"] + " "): bad.append("%s: unit %r, table %r" % (k, e["unit"], line))
        rest = rest[len(e["unit"]):].strip()
    val = rest.split()[0] if rest else ""
    v = e["value"]
    vs = v if isinstance(v, list) else [v]
    if isinstance(v, bool) or isinstance(v, str):
        want = str(v).lower() if isinstance(v, bool) else (v or '""')  # no file: ""
        if val != want: bad.append("%s: %r, table %r" % (k, v, val))
        continue
    tv = [float(x) for x in val.split(",")]
    if len(tv) != len(vs) or any(abs(a - b) > 1e-5 * max(1.0, abs(b)) for a, b in zip(vs, tv)):
        bad.append("%s: %r, table %r" % (k, v, val))
checks = {"vehicle.mass": 1.3, "aero.case": "drag", "aero.drag": True, "aero.flapping": False,
          "scenario.kind": "track", "wind.turbulence.model": "von-karman"}
for k, want in checks.items():
    if model[k]["value"] != want: bad.append("%s = %r, expected %r" % (k, model[k]["value"], want))
if model["vehicle.mass"]["unit"] != "kg": bad.append("mass unit")
if model["scenario.init_euler"]["value"] != [0.0, 0.0, 30.0]: bad.append("init_euler in deg: %r" % model["scenario.init_euler"]["value"])
if not isinstance(model["vehicle.inertia"]["value"], list): bad.append("arrays as lists")
for b in bad[:20]: print("model.json:", b)
sys.exit(1 if bad else 0)
EOF
  ;;
csv_floats)
  for c in none flapping drag both; do expect 0 "$QW" run $short --case $c --out $c; done
  python3 - none flapping drag both <<'EOF' || fail "timeseries.csv"
import csv, sys
bad = []
cols = {}
for case in sys.argv[1:]:
    with open(case + "/timeseries.csv") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    for r in rows[1:]:
        for name, v in zip(head, r):
            # a float always looks like one: '.', an exponent, nan or inf
            if not any(ch in v for ch in ".eEni"):
                bad.append("%s: %s = %r reads as an integer" % (case, name, v)); break
    cols[case] = {name: [float(r[i]) for r in rows[1:]] for i, name in enumerate(head)}
new = ["flap_fx_N", "flap_fy_N", "flap_fz_N", "flap_mx_Nm", "flap_my_Nm", "flap_mz_Nm",
       "drag_fx_N", "drag_fy_N", "drag_fz_N", "drag_mx_Nm", "drag_my_Nm", "drag_mz_Nm"]
for n in new:
    if n not in cols["both"]: bad.append("no column " + n)
def peak(case, n): return max(abs(x) for x in cols[case][n])
if not bad:
    for n in new:
        if peak("none", n) != 0.0: bad.append("none: %s not zero" % n)
    for n in ("flap_fx_N", "flap_my_Nm", "drag_fx_N", "drag_mx_Nm"):
        if not peak("both", n) > 1e-4: bad.append("both: %s is %g" % (n, peak("both", n)))
    for n in new:
        if n.startswith("drag") and peak("flapping", n) != 0.0: bad.append("flapping: %s not zero" % n)
        if n.startswith("flap") and peak("drag", n) != 0.0: bad.append("drag: %s not zero" % n)
    # the drag columns follow the drag law of docs/model.md, F = -1/2 rho Cd A v|v| per axis
    import json
    m = json.load(open("both/model.json"))
    rho = m["env.rho"]["value"]
    for i, ax in enumerate("xyz"):
        cd, a = m["vehicle.c_drag"]["value"][i], m["vehicle.area"]["value"][i]
        for v, f in zip(cols["both"]["airspeed_%s_mps" % ax], cols["both"]["drag_f%s_N" % ax]):
            want = -0.5 * rho * cd * a * v * abs(v)
            if abs(f - want) > 1e-6 * (1e-3 + abs(want)):
                bad.append("drag_f%s_N %g, the law gives %g" % (ax, f, want)); break
try:
    import pandas as pd
    for case in sys.argv[1:]:
        df = pd.read_csv(case + "/timeseries.csv")
        ints = [c for c in df.columns if df[c].dtype.kind != "f"]
        if ints: bad.append("pandas %s: not float: %s" % (case, ints[:5]))
    print("pandas checked")
except ImportError:
    print("pandas not installed: csv module only")
for b in bad[:20]: print("csv:", b)
sys.exit(1 if bad else 0)
EOF
  ;;
*) echo "unknown test $T"; exit 1 ;;
esac
[ $fails -eq 0 ] || { echo "$fails failure(s) in $T"; exit 1; }
echo "ok: $T"
