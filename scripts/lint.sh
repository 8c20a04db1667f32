#!/usr/bin/env bash
# Static analysis: cppcheck and clang-tidy with the checked-in configuration
# (.cppcheck-suppressions, .clang-tidy); any finding fails.
set -euo pipefail
cd "$(dirname "$0")/.."
srcs=(src tools/cli examples bench)
cppcheck --enable=warning,performance,portability --std=c11 --inline-suppr --quiet \
  --error-exitcode=1 --suppressions-list=.cppcheck-suppressions -D__GNUC__ \
  -Iinclude -Isrc -Itools/cli "${srcs[@]}"
echo "cppcheck: no findings"
B=${BUILD_LINT:-build-lint}
cmake -S . -B "$B" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DQUADWIND_TESTS=OFF >/dev/null
files=$(find "${srcs[@]}" -name '*.c' | sort)
# clang-tidy exits non-zero on any finding (WarningsAsErrors: '*')
echo "$files" | xargs -P "$(nproc)" -n 4 clang-tidy -p "$B" --quiet 2>/dev/null
echo "clang-tidy: no findings"
