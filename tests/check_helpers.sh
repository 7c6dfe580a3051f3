# Shared by the shell tests (source it): a scratch directory $work removed on exit, the
# counters $passed and $failed, check NAME COMMAND... (PASS when the command succeeds) and
# finish LABEL (prints the counts; fails the test if anything failed).
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
check() { # NAME CONDITION-COMMAND...
  local name=$1; shift
  if "$@"; then passed=$((passed + 1)); echo "PASS $name"; else failed=$((failed + 1)); echo "FAIL $name"; fi
}
finish() { # LABEL
  echo "$1: $passed passed, $failed failed"
  [[ $failed -eq 0 ]]
}
