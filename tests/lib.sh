# Shared by the shell tests (tests/cli, tests/campaign): sourced after T, QW, SRC and
# W are set. Starts in a fresh work folder W and gives fail and expect; each test
# ends with `exit $((fails > 0))` or its own summary.
rm -rf "$W" && mkdir -p "$W" && cd "$W" || exit 1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
# expect CODE CMD...: run, keep stdout/stderr in out.txt/err.txt, check the exit code
expect() {
  local want=$1; shift
  "$@" >out.txt 2>err.txt; local got=$?
  [ "$got" -eq "$want" ] || fail "'$*' exited $got, expected $want; stderr: $(head -c 600 err.txt)"
}
