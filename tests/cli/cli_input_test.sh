#!/usr/bin/env bash
# cli_input_test.sh TEST QUADWIND SOURCE_DIR WORK_DIR: bad input's messages name
# the file, line and key the user wrote.
set -u
T=$1 QW=$2 SRC=$3 W=$4
. "$SRC/tests/lib.sh"  # the work folder, fail, expect
# has TEXT: err.txt holds TEXT (fixed string)
has() { grep -qF -- "$1" err.txt || fail "no '$1' in: $(cat err.txt)"; }
# lacks TEXT: err.txt does not hold TEXT
lacks() { grep -qF -- "$1" err.txt && fail "'$1' in: $(cat err.txt)"; }

case $T in
blame)
  # a value valid alone but invalid with a default: name the setting written
  printf 'scenario = {\n  duration = 10.0;\n};\n' > d.cfg
  expect 2 "$QW" check d.cfg
  has "d.cfg:2: scenario.duration: scenario.stats_t0"; lacks "from the built-in defaults"
  printf 'wind = {\n  shear = {\n    z0 = 10.0;\n  };\n};\n' > z.cfg
  expect 2 "$QW" check z.cfg
  has "z.cfg:3: wind.shear.z0: "; lacks "from the built-in defaults"
  printf 'vehicle = {\n  mass = 16.0;\n};\n' > m.cfg
  expect 2 "$QW" run m.cfg --out rm
  has "m.cfg:2: vehicle.mass: "; lacks "from the built-in defaults"
  [ -e rm ] && fail "an output folder was left behind"
  expect 2 "$QW" run --set scenario.duration=3 --out r3
  has "--set scenario.duration: scenario.stats_t0"; lacks "from the built-in defaults"
  printf 'name = "c";\nseeds = 1;\nset = ["scenario.duration=5"];\nsweep = { key = "wind.gust.v_peak"; values = [1.0, 2.0]; };\n' > c.cfg
  expect 2 "$QW" sweep c.cfg --out cc
  has "c.cfg:3: set: scenario.duration: scenario.stats_t0"; lacks "from the built-in defaults"
  expect 2 "$QW" wind --duration 1e300 --out w
  has "--duration 1e+300: "; lacks "from the built-in defaults"
  # the key at fault itself is still named at its own line
  printf 'scenario = {\n  duration = 30.0;\n  stats_t0 = 40.0;\n};\n' > t.cfg
  expect 2 "$QW" check t.cfg
  has "t.cfg:3: scenario.stats_t0"
  ;;
include)
  # an error in an @include'd file is that file's, at its line
  printf 'a = {\n\n\n  b = ;\n};\n' > bad_inner.cfg
  printf '\n\n@include "bad_inner.cfg"\n' > outer1.cfg
  expect 2 "$QW" check outer1.cfg
  has "bad_inner.cfg:4: syntax error"; lacks "outer1.cfg"
  printf '\nwind = {\n  shear = {\n    zz = 1.0;\n  };\n};\n' > keys_inner.cfg
  printf 'scenario = { dt = 0.01; };\n@include "keys_inner.cfg"\n' > outer2.cfg
  expect 2 "$QW" check outer2.cfg
  has "keys_inner.cfg:4: wind.shear.zz: unknown key"; lacks "outer2.cfg"
  # a value out of range in an @include'd file: that file and line
  printf 'wind = {\n  shear = {\n    z0 = -1.0;\n  };\n};\n' > range_inner.cfg
  printf 'scenario = { dt = 0.01; };\n\n\n@include "range_inner.cfg"\n' > outer3.cfg
  expect 2 "$QW" check outer3.cfg
  has "range_inner.cfg:3: wind.shear.z0"; lacks "outer3.cfg"
  ;;
not_a_file)
  # a folder given for a file: said so, by every command that reads one
  mkdir -p adir
  for c in run check params wind sweep; do
    expect 2 "$QW" $c adir
    has "adir: is a directory, not a file"; lacks "unreadable"
  done
  # an @include'd file that is missing, or a folder: its name and the line
  printf 'scenario = { dt = 0.01; };\n\n@include "nothere.cfg"\n' > inc_missing.cfg
  expect 2 "$QW" run inc_missing.cfg --out im
  has 'inc_missing.cfg:3: @include "nothere.cfg": cannot open the file: No such file or directory'
  [ -e im ] && fail "an output folder was left behind"
  printf '@include "adir"\n' > inc_dir.cfg
  expect 2 "$QW" check inc_dir.cfg
  has 'inc_dir.cfg:1: @include "adir": is a directory, not a file'
  # one level down: the file that holds the @include
  printf 'vehicle = { mass = 1.2; };\n@include "gone.cfg"\n' > inner.cfg
  printf '@include "inner.cfg"\n' > outer.cfg
  expect 2 "$QW" check outer.cfg
  has 'inner.cfg:2: @include "gone.cfg": cannot open the file'
  # a campaign file's @include
  printf 'name = "c";\nseeds = 2;\n@include "gone.cfg"\n' > camp.cfg
  expect 2 "$QW" sweep camp.cfg --out co
  has '@include "gone.cfg"'; has 'camp.cfg:3'
  ;;
messages)
  printf 'vehicle = { mass = 1.45 \n' > syn.cfg
  expect 2 "$QW" check syn.cfg
  has "syn.cfg:2: syntax error"; lacks "syntax error: syntax error"
  expect 2 "$QW" check no_such_file.cfg
  has "no_such_file.cfg: cannot read the file: No such file or directory"
  : > empty.cfg
  expect 2 "$QW" sweep empty.cfg --out ee
  has "empty.cfg:1: the file holds no settings"
  [ -e ee ] && fail "an empty campaign flew"
  ;;
big_integers)
  # integers beyond 32 bits without L are refused, not wrapped
  printf 'name = "c";\nseeds = 4294967298;\nsweep = { key = "wind.gust.v_peak"; values = [1.0]; };\n' > seeds.cfg
  expect 2 "$QW" sweep seeds.cfg --out cs
  has "seeds.cfg:2: the integer 4294967298 is beyond 32 bits"
  [ -e cs ] && fail "a campaign with a wrapped seed count flew"
  printf 'wind = {\n  turbulence = {\n    poe_level = 4294967299;\n  };\n};\n' > poe.cfg
  expect 2 "$QW" check poe.cfg
  has "poe.cfg:3: the integer 4294967299 is beyond 32 bits"
  # written with L it is read exactly, and then out of range
  printf 'wind = {\n  turbulence = {\n    poe_level = 4294967299L;\n  };\n};\n' > poeL.cfg
  expect 2 "$QW" check poeL.cfg
  has "poeL.cfg:3: wind.turbulence.poe_level"; has "must be >= 1"
  printf 'wind = { turbulence = { poe_level = 99999999999999999999; }; };\n' > poe20.cfg
  expect 2 "$QW" check poe20.cfg
  has "poe20.cfg:1: the integer 99999999999999999999 is beyond"; lacks "= -1"
  printf 'wind = { turbulence = {\n poe_level = -99999999999999999999L; }; };\n' > poe20L.cfg
  expect 2 "$QW" check poe20L.cfg
  has "poe20L.cfg:2: the integer -99999999999999999999L is beyond 64 bits"
  # in an @include'd file, under its name
  printf '@include "poe.cfg"\n' > inc_poe.cfg
  expect 2 "$QW" check inc_poe.cfg
  has "poe.cfg:3: the integer 4294967299"; lacks "inc_poe.cfg"
  # not numbers: digits in names, strings, comments; small integers and reals pass
  printf '# 99999999999999999999\n/* 4294967296 */ // 4294967296\nname = "4294967296";\n' > c2.cfg
  expect 2 "$QW" check c2.cfg
  has "c2.cfg:3: name: unknown key"; lacks "the integer"
  printf 'vehicle = { omega_max = 3000; mass = 2.5e10; };\nwind = { turbulence = { poe_level = 3L; }; };\n' > ok.cfg
  expect 2 "$QW" check ok.cfg
  lacks "the integer"
  has "vehicle.mass"
  printf 'wind = { turbulence = { poe_level = 0x5; }; };\n# 4294967296\n' > ok2.cfg
  expect 0 "$QW" check ok2.cfg
  ;;
range_nan)
  printf 'name = "r";\nseeds = 1;\nsweep = { key = "wind.gust.t_start"; from = -1e308; to = 1e308; count = 3; };\n' > r.cfg
  expect 2 "$QW" sweep r.cfg --out rr
  has "r.cfg:3: wind.gust.t_start: range from -1e+308 to 1e+308 spans more than"; lacks "nan"
  ;;
*) echo "unknown test $T"; exit 1 ;;
esac
[ "$fails" -eq 0 ] || exit 1
echo "ok $T"
