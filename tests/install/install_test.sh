#!/usr/bin/env bash
# Installs quadwind from BUILD to a temporary prefix, moves the prefix (the
# package must not depend on where it was installed), then builds and runs
# examples/embed_hover.c against it: pkg-config and find_package; gcc,
# gcc -fno-lto and clang (skipped with a message if absent); static and shared.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$(cd "$1" && pwd); src=$(cd "$2" && pwd); work=$3
example=$src/examples/embed_hover.c
rm -rf "$work"; mkdir -p "$work"; work=$(cd "$work" && pwd)
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/staged" >"$work/install.log" || fail "cmake --install (see $work/install.log)"
mv "$work/staged" "$work/prefix"
prefix=$work/prefix
pcdir=$(dirname "$(find "$prefix" -name quadwind.pc | head -1)")
[ -f "$pcdir/quadwind.pc" ] || fail "no quadwind.pc under $prefix"
export PKG_CONFIG_PATH=$pcdir
grep -q '/usr/local\|staged' "$pcdir/quadwind.pc" && fail "quadwind.pc names a fixed prefix: $(head -1 "$pcdir/quadwind.pc")"
libdir=$(pkg-config --variable=libdir quadwind)
incdir=$(pkg-config --variable=includedir quadwind)
[ -f "$incdir/quadwind/quadwind.h" ] || fail "pkg-config includedir $incdir has no quadwind/quadwind.h"
[ -f "$libdir/libquadwind.a" ] || fail "pkg-config libdir $libdir has no libquadwind.a"

# run EXE NAME LINKAGE: it must fly every case, and be linked as asked
check_run() {
  local exe=$1 name=$2 linkage=$3 needed
  needed=$(readelf -d "$exe" | grep -c 'NEEDED.*libquadwind' || true)
  if [ "$linkage" = shared ] && [ "$needed" = 0 ]; then fail "$name: not linked to libquadwind.so"; fi
  if [ "$linkage" = static ] && [ "$needed" != 0 ]; then fail "$name: needs libquadwind.so, static asked"; fi
  "$exe" >"$work/$name.out" 2>&1 || fail "$name: exit $? ($(tail -1 "$work/$name.out"))"
  grep -q 'both     seed 2: ok' "$work/$name.out" || fail "$name: unexpected output: $(cat "$work/$name.out")"
  grep -q diverged "$work/$name.out" && fail "$name: a run diverged"
  echo "ok   $name"
}

# pkg-config: shared with an rpath to the libdir; static with -l:libquadwind.a
via_pkgconfig() {
  local tag=$1; shift
  local cc=("$@")
  local d=$work/pc-$tag
  mkdir -p "$d"
  # shellcheck disable=SC2046
  "${cc[@]}" -o "$d/embed_shared" "$example" $(pkg-config --cflags --libs quadwind) \
    -Wl,-rpath,"$libdir" -pthread 2>"$d/shared.log" || fail "pkg-config $tag shared: $(cat "$d/shared.log")"
  check_run "$d/embed_shared" "pkg-config-$tag-shared" shared
  local libs
  libs=$(pkg-config --static --libs quadwind | sed 's/-lquadwind\b/-l:libquadwind.a/')
  # shellcheck disable=SC2046,SC2086
  "${cc[@]}" -o "$d/embed_static" "$example" $(pkg-config --cflags quadwind) $libs \
    -pthread 2>"$d/static.log" || fail "pkg-config $tag static: $(cat "$d/static.log")"
  check_run "$d/embed_static" "pkg-config-$tag-static" static
}

# find_package: the consumer project builds both linkages
via_cmake() {
  local tag=$1 compiler=$2 flags=$3
  local d=$work/cmake-$tag
  cmake -S "$src/tests/install/consumer" -B "$d" -DCMAKE_C_COMPILER="$compiler" -DCMAKE_C_FLAGS="$flags" \
    -DCMAKE_PREFIX_PATH="$prefix" -DQW_EXAMPLE="$example" >"$d.log" 2>&1 \
    || fail "find_package $tag: configure: $(tail -5 "$d.log")"
  cmake --build "$d" >>"$d.log" 2>&1 || fail "find_package $tag: build: $(tail -5 "$d.log")"
  check_run "$d/embed_shared" "find_package-$tag-shared" shared
  check_run "$d/embed_static" "find_package-$tag-static" static
}

command -v gcc >/dev/null || fail "gcc not found"
via_pkgconfig gcc gcc
via_pkgconfig gcc-nolto gcc -fno-lto
via_cmake gcc gcc ""
via_cmake gcc-nolto gcc -fno-lto
if command -v clang >/dev/null; then
  via_pkgconfig clang clang
  via_cmake clang clang ""
else
  echo "skip clang: not installed"
fi

# the version file: 0.x versions are not compatible with each other
if cmake -S "$src/tests/install/consumer" -B "$work/cmake-want" -DCMAKE_PREFIX_PATH="$prefix" \
     -DQW_EXAMPLE="$example" -DQW_WANT=0.99 >"$work/cmake-want.log" 2>&1; then
  fail "find_package(quadwind 0.99) accepted an installed $(pkg-config --modversion quadwind)"
fi
grep -q 'compatible with requested version' "$work/cmake-want.log" || fail "find_package(quadwind 0.99): $(tail -5 "$work/cmake-want.log")"
echo "ok   find_package(quadwind 0.99) refused"
echo "install_test: all passed"
