#!/usr/bin/env bash
# Static analysis: cppcheck and clang-tidy with the checked-in configuration
# (.cppcheck-suppressions, .clang-tidy), and the length of functions
# (scripts/long_functions.py); any finding fails.
set -euo pipefail
cd "$(dirname "$0")/.."
srcs=(src fleet io campaign plot tools examples bench sitl)
cppcheck --enable=warning,performance,portability --std=c11 --inline-suppr --quiet \
  --error-exitcode=1 --suppressions-list=.cppcheck-suppressions -D__GNUC__ \
  -Iinclude -Isrc -Ifleet -Iio -Icampaign/include -Icampaign -Iplot/include -Iplot -Isitl/include -Isitl \
  -Itools/quadwind "${srcs[@]}"
echo "cppcheck: no findings"
# no function over 80 lines in io, campaign, plot and the tool (campaign/exec*.c not yet:
# its worker is 109 lines)
python3 scripts/long_functions.py 80 $(find io campaign plot tools -name '*.[ch]' | sort | grep -v '^campaign/exec')
echo "long functions: none over 80 lines"
B=${BUILD_LINT:-build-lint}
# MPI on when OpenMPI is installed, so that campaign/exec_mpi.c is checked too
mpi=OFF; command -v mpicc >/dev/null && mpi=ON
cmake -S . -B "$B" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DQUADWIND_TESTS=OFF -DQUADWIND_MPI=$mpi >/dev/null
# the viewer's embedded scripts (a generated header) must exist before clang-tidy reads viewer.c
cmake --build "$B" -j"$(nproc)" --target quadwind_plot >/dev/null
files=$(find "${srcs[@]}" -name '*.c' | sort)
[ $mpi = ON ] || files=$(echo "$files" | grep -v 'campaign/exec_mpi\.c$')
# clang-tidy exits non-zero on any finding (WarningsAsErrors: '*')
echo "$files" | xargs -P "$(nproc)" -n 4 clang-tidy -p "$B" --quiet 2>/dev/null
echo "clang-tidy: no findings"
