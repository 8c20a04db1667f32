#!/usr/bin/env bash
# The hardening checks CI runs after the test suite (each part can run alone:
# scripts/hardening.sh asan|clang|fuzz|tsan|lint|valgrind|arm64; no argument: all).
# Needs: clang libclang-rt-14-dev cppcheck clang-tidy valgrind gcc-aarch64-linux-gnu
# libc6-dev-arm64-cross qemu-user (see .ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
J=$(nproc)
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
step() { echo; echo "=== hardening: $*"; }

asan() {  # the whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (leaks too)
  step "ASan + UBSan, Debug, whole suite"
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DQUADWIND_SANITIZE=ON -DQUADWIND_WERROR=ON >/dev/null
  cmake --build build-asan -j"$J"
  ctest --test-dir build-asan --output-on-failure -j"$J"
}
clang_build() {  # warnings as errors under clang too, and the same golden bits
  step "clang, Release, -Werror; determinism against the golden hashes"
  CC=clang cmake -S . -B build-clang -DCMAKE_BUILD_TYPE=Release -DQUADWIND_WERROR=ON >/dev/null
  cmake --build build-clang -j"$J"
  ctest --test-dir build-clang --output-on-failure -R 'determinism|core_' -j"$J"
}
fuzz() {  # libFuzzer on the scenario loader and --set, the SITL parsers and the wind-field reader, bounded in time
  step "libFuzzer, ${FUZZ_SECONDS:-60} s"
  CC=clang cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Debug -DQUADWIND_FUZZ=ON -DQUADWIND_SANITIZE=ON >/dev/null
  cmake --build build-fuzz -j"$J" --target fuzz_scenario
  rm -rf build-fuzz/corpus && mkdir -p build-fuzz/corpus build-fuzz/crashes
  cp tests/fuzz/corpus/* tests/fuzz/regressions/* build-fuzz/corpus/ 2>/dev/null || true
  build-fuzz/tests/fuzz/fuzz_scenario -max_total_time="${FUZZ_SECONDS:-60}" -max_len=4096 \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=build-fuzz/crashes/ \
    build-fuzz/corpus 2>&1 | tail -n 25
  # the SITL bridges' parsers (MAVLink stream, servo packet, --set sitl.*; tests/sitl/fuzz_sitl.c)
  cmake --build build-fuzz -j"$J" --target fuzz_sitl
  rm -rf build-fuzz/corpus-sitl && mkdir -p build-fuzz/corpus-sitl
  cp tests/sitl/corpus/* build-fuzz/corpus-sitl/
  build-fuzz/tests/sitl/fuzz_sitl -max_total_time="${FUZZ_SECONDS:-60}" -max_len=4096 \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=build-fuzz/crashes/ \
    build-fuzz/corpus-sitl 2>&1 | tail -n 25
  # the wind-field reader (NetCDF classic files through nc_open_mem; tests/fuzz/fuzz_field.c)
  cmake --build build-fuzz -j"$J" --target fuzz_field
  rm -rf build-fuzz/corpus-field && mkdir -p build-fuzz/corpus-field
  cp tests/fuzz/corpus_field/*.nc build-fuzz/corpus-field/
  build-fuzz/tests/fuzz/fuzz_field -max_total_time="${FUZZ_SECONDS:-60}" -max_len=4096 \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=build-fuzz/crashes/ \
    build-fuzz/corpus-field 2>&1 | tail -n 25
  if ls build-fuzz/crashes/* >/dev/null 2>&1; then
    echo "fuzz: crash, leak or hang found; inputs kept in build-fuzz/crashes/"; exit 1
  fi
}
tsan() {  # the campaign runner's threads under ThreadSanitizer
  step "ThreadSanitizer, campaign tests"
  cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=Debug -DQUADWIND_TSAN=ON >/dev/null
  cmake --build build-tsan -j"$J"
  TSAN_OPTIONS="halt_on_error=1" ctest --test-dir build-tsan --output-on-failure -L "campaign|threads"
}
lint() {
  step "cppcheck + clang-tidy"
  BUILD_LINT=build-lint bash scripts/lint.sh
}
valgrind_run() {  # memcheck on the tool as a user runs it (the suite's leaks: ASan above)
  step "valgrind memcheck on quadwind run and quadwind paper"
  cmake -S . -B build-vg -DCMAKE_BUILD_TYPE=Debug >/dev/null
  cmake --build build-vg -j"$J" --target quadwind
  d=$(mktemp -d)
  valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite \
    build-vg/quadwind run --set scenario.duration=3 --set scenario.stats_t0=1 --out "$d/r" >/dev/null
  valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite \
    build-vg/quadwind paper --no-plots --set scenario.duration=2 --set scenario.stats_t0=1 --out "$d/p" >/dev/null
  rm -rf "$d"
  echo "valgrind: clean"
}

arm64() {  # the core built for AArch64 (NEON's width 2; no AVX) and run under qemu-user
  step "AArch64 cross build of the core, the batched step against qw_step under qemu"
  mkdir -p build-arm64
  # shellcheck disable=SC2046
  aarch64-linux-gnu-gcc -std=gnu11 -O2 -ffp-contract=off -fno-fast-math -fno-math-errno \
    -fno-tree-vectorize -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-format-truncation \
    -Werror -Iinclude -Isrc $(ls src/*.c src/*/*.c) tests/portable/batch_portable.c -lm \
    -o build-arm64/batch_portable
  qemu-aarch64 -L /usr/aarch64-linux-gnu build-arm64/batch_portable
}

case "${1:-all}" in
  asan) asan ;; clang) clang_build ;; fuzz) fuzz ;; tsan) tsan ;; lint) lint ;; valgrind) valgrind_run ;;
  arm64) arm64 ;;
  all) asan; clang_build; fuzz; tsan; lint; valgrind_run; arm64 ;;
  *) echo "usage: scripts/hardening.sh [asan|clang|fuzz|tsan|lint|valgrind]"; exit 2 ;;
esac
echo "hardening: ${1:-all} passed"
