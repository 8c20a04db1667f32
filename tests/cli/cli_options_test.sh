#!/usr/bin/env bash
# cli_options_test.sh TEST QUADWIND SOURCE_DIR WORK_DIR: the one option set of
# every command (tools/quadwind/args.c, docs/cli.md), as a user runs it.
set -u
T=$1 QW=$2 SRC=$3 W=$4
. "$SRC/tests/lib.sh"  # the work folder, fail, expect
short="--set scenario.duration=3 --set scenario.stats_t0=1"

case $T in
check_like_run)
  # check takes run's options and validates what run would fly with them
  expect 0 "$QW" check "$SRC/scenarios/paper_track.cfg" --case none --preset track --seed 4 $short
  grep -qx ok out.txt || fail "check: no ok"
  # a --case / --preset / --set that run refuses, check refuses the same way
  for bad in "--case wet" "--preset orbit" "--set vehicle.mass=-1" "--seed -2" "--set scenario.duration=3"; do
    # shellcheck disable=SC2086
    expect 2 "$QW" check $bad
    cp err.txt check_err.txt
    # shellcheck disable=SC2086
    expect 2 "$QW" run $bad --out r_bad
    [ "$(sed 's/^quadwind run: //' err.txt)" = "$(sed 's/^quadwind check: //' check_err.txt)" ] ||
      fail "$bad: check and run say different things: $(cat check_err.txt) / $(cat err.txt)"
  done
  [ ! -e r_bad ] || fail "a refused run left a folder"
  # the size limit too
  expect 2 "$QW" check --set scenario.duration=1e7
  grep -q "above the limit" err.txt || fail "check: no size refusal: $(cat err.txt)"
  expect 0 "$QW" check --set scenario.duration=1e7 --max-output none
  # check writes nothing
  expect 0 "$QW" check --out nothing_here
  [ ! -e nothing_here ] || fail "check wrote its --out"
  ;;
equals_form)
  # --opt=value for every option taking one
  expect 0 "$QW" run --set=scenario.duration=3 --set=scenario.stats_t0=1 --seed=3 --case=none \
    --preset=hover --out=eq --max-output=100M
  grep -q '"seed": 3' eq/summary.json || fail "--seed=3"
  grep -q '"case": "none"' eq/summary.json || fail "--case=none"
  expect 0 "$QW" run $short --seed 3 --case none --out sp
  cmp -s eq/timeseries.csv sp/timeseries.csv || fail "--opt=value and --opt value differ"
  expect 0 "$QW" wind --duration=1 --rate=10 --at=0,0,-5 --out=weq
  [ "$(wc -l < weq/wind.csv)" -eq 12 ] || fail "wind --opt=value rows"
  expect 0 "$QW" sweep "$SRC/tests/campaign/threads.cfg" --dry-run --jobs=1 --out=sweq
  expect 2 "$QW" sweep "$SRC/tests/campaign/threads.cfg" --dry-run=yes
  grep -q "takes no value" err.txt || fail "--dry-run=yes: $(cat err.txt)"
  expect 2 "$QW" run --seed=
  expect 2 "$QW" run --out=
  ;;
help)
  expect 0 "$QW" help
  grep -q "usage: quadwind COMMAND" out.txt || fail "quadwind help: no usage"
  for c in run paper check plot sweep wind params; do
    expect 0 "$QW" help $c
    grep -q "usage: quadwind $c" out.txt || fail "help $c prints no usage"
    "$QW" $c --help > direct.txt
    cmp -s out.txt direct.txt || fail "help $c and $c --help differ"
  done
  expect 2 "$QW" help fly
  expect 2 "$QW" help run sweep
  ;;
did_you_mean)
  expect 2 "$QW" swep x.cfg
  grep -q "unknown command 'swep'; did you mean 'sweep'?" err.txt || fail "command: $(cat err.txt)"
  expect 2 "$QW" help chek
  grep -q "did you mean 'check'?" err.txt || fail "help chek: $(cat err.txt)"
  expect 2 "$QW" run --seeds 3
  grep -q "unknown option '--seeds'; did you mean '--seed'?" err.txt || fail "option: $(cat err.txt)"
  expect 2 "$QW" sweep x.cfg --resum
  grep -q "did you mean '--resume'?" err.txt || fail "sweep option: $(cat err.txt)"
  # an option of another command: said so, no guess
  expect 2 "$QW" run --jobs 2
  grep -q -- "--jobs is not an option of run" err.txt || fail "another command's option: $(cat err.txt)"
  # keys: --set, scenario files, campaign sweeps
  expect 2 "$QW" run --set wind.shear.vref=8 --out k1
  grep -q "unknown key 'wind.shear.vref'; did you mean 'wind.shear.v_ref'? (quadwind params lists them all)" err.txt || fail "--set: $(cat err.txt)"
  expect 2 "$QW" check --set mass=2
  grep -q "did you mean 'vehicle.mass'?" err.txt || fail "--set leaf: $(cat err.txt)"
  printf 'vehicle = {\n  mas = 1.2;\n};\n' > k.cfg
  expect 2 "$QW" check k.cfg
  grep -q "k.cfg:2: vehicle.mas: unknown key; did you mean 'vehicle.mass'?" err.txt || fail "file: $(cat err.txt)"
  printf 'seeds = 2;\nsweep = { key = "wind.shear.vref"; values = [1.0, 2.0]; };\n' > ks.cfg
  expect 2 "$QW" sweep ks.cfg --out ks
  grep -q "ks.cfg:2: wind.shear.vref: unknown parameter key in sweep; did you mean 'wind.shear.v_ref'?" err.txt ||
    fail "sweep key: $(cat err.txt)"
  printf 'sed = 2;\n' > kt.cfg
  expect 2 "$QW" sweep kt.cfg --out kt
  grep -q "did you mean 'seed'?" err.txt || fail "campaign setting: $(cat err.txt)"
  # nothing close: no guess
  expect 2 "$QW" run --set zzzzzz=1
  grep -q "did you mean" err.txt && fail "a guess for zzzzzz: $(cat err.txt)"
  ;;
sweep_set)
  cat > s.cfg <<'EOF'
name = "s";
seeds = 2;
base = { scenario = { duration = 3.0; stats_t0 = 1.0; }; };
set = ["wind.gust.v_peak=2"];
sweep = { key = "wind.shear.v_ref"; values = [2.0, 4.0]; };
EOF
  expect 0 "$QW" sweep s.cfg --jobs 1 --out a
  expect 0 "$QW" sweep s.cfg --jobs 1 --out b --set wind.turbulence.enabled=false --set=vehicle.mass=1.6
  grep -q "mass = 1.6" b/base.cfg || fail "--set not in base.cfg: $(grep 'mass =' b/base.cfg)"
  cmp -s a/runs.csv b/runs.csv && fail "--set changed nothing"
  # applied before the campaign's own set: the file's set wins
  expect 0 "$QW" sweep s.cfg --jobs 1 --out c --set wind.gust.v_peak=7
  X
  # a bad --set: exit 2, named as run names it, nothing written
  expect 2 "$QW" sweep s.cfg --out d --set vehicle.mass=-1
  grep -q -- "--set vehicle.mass" err.txt || fail "bad --set: $(cat err.txt)"
  [ ! -e d ] || fail "a refused sweep made its folder"
  # a resume with other --set is another campaign: refused
  expect 2 "$QW" sweep s.cfg --jobs 1 --out b --resume --set wind.turbulence.enabled=true
  expect 0 "$QW" sweep s.cfg --jobs 1 --out b --resume --set wind.turbulence.enabled=false --set vehicle.mass=1.6
  ;;
wind_out)
  expect 0 "$QW" wind --duration 1 --rate 10 --out wdir
  [ "$(wc -l < wdir/wind.csv)" -eq 12 ] || fail "wind --out DIR: no DIR/wind.csv"
  grep -qx "wind in wdir/wind.csv" out.txt || fail "wind --out DIR: does not say where: $(cat out.txt)"
  expect 0 "$QW" wind --duration 1 --rate 10 --out wdir/sub
  [ -s wdir/sub/wind.csv ] || fail "wind --out DIR/sub: folders not made"
  expect 0 "$QW" wind --duration 1 --rate 10 --out -
  [ "$(wc -l < out.txt)" -eq 12 ] || fail "wind --out -: not on standard output"
  expect 2 "$QW" wind --duration 1 --out w.csv
  grep -q "names a folder" err.txt || fail "wind --out w.csv: $(cat err.txt)"
  [ ! -e w.csv ] || fail "wind --out w.csv made something"
  # the default, as run's results/run: results/wind.csv
  expect 0 "$QW" wind --duration 1 --rate 10
  [ -s results/wind.csv ] || fail "wind: no results/wind.csv by default"
  ;;
max_output)
  # a run above the notice size says so before writing; --max-output refuses; one mechanism with the env
  expect 0 "$QW" run --set scenario.duration=120 --set scenario.log_rate=1000 --out big --max-output 2G
  grep -q "timeseries.csv will take up to" err.txt || fail "no notice above 100 MB: $(cat err.txt)"
  expect 0 "$QW" run $short --out small
  [ -s err.txt ] && fail "a small run printed on stderr: $(cat err.txt)"
  expect 2 "$QW" run --out lim --max-output 500k
  grep -q "above the limit of 0.0005 GB" err.txt || fail "--max-output 500k: $(cat err.txt)"
  [ ! -e lim ] || fail "--max-output: the refused run made its folder"
  expect 2 "$QW" run --out lim --max-output=lots
  grep -q -- "--max-output 'lots'" err.txt || fail "a bad --max-output: $(cat err.txt)"
  # the option wins over the environment
  QUADWIND_MAX_OUTPUT=1k expect 0 "$QW" run $short --out both --max-output 1G
  QUADWIND_MAX_OUTPUT=10G expect 2 "$QW" run $short --out both2 --max-output 1k
  expect 2 "$QW" paper --no-plots $short --out p --max-output 1k
  grep -q "above the limit" err.txt || fail "paper --max-output: $(cat err.txt)"
  ;;
include_error)
  # defect 3: an error inside an @include'd file is reported at that file's name and line
  mkdir -p inc
  printf 'vehicle = {\n  mass = 1.2;\n  mas = 3;\n};\n' > inc/veh.cfg
  printf '# outer\n@include "inc/veh.cfg"\nscenario = { duration = 5.0; };\n' > outer.cfg
  expect 2 "$QW" check outer.cfg
  grep -q "inc/veh.cfg:3: vehicle.mas: unknown key" err.txt || fail "include: $(cat err.txt)"
  printf 'vehicle = {\n  mass = -1.0;\n};\n' > inc/neg.cfg
  printf '@include "inc/neg.cfg"\n' > outer2.cfg
  expect 2 "$QW" run outer2.cfg --out o2
  grep -q "inc/neg.cfg:2: vehicle.mass" err.txt || fail "include range: $(cat err.txt)"
  printf 'vehicle = {\n  mass = 1.0;\n  arm = = 0.2;\n};\n' > inc/syn.cfg
  printf '@include "inc/syn.cfg"\n' > outer3.cfg
  expect 2 "$QW" check outer3.cfg
  grep -q "inc/syn.cfg:3" err.txt || fail "include syntax: $(cat err.txt)"
  ;;
*) echo "unknown test $T"; exit 1 ;;
esac
[ $fails -eq 0 ] || { echo "$fails failure(s) in $T"; exit 1; }
echo "ok: $T"
