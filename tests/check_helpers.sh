# Shared by the shell tests (source it): a scratch directory $work removed on exit, the
# counters $passed and $failed, check NAME COMMAND... (PASS when the command succeeds) and
# refused NAME EXIT-CODE EXPECTED-TEXT STDERR-FILE [FILE...] (PASS when a run of bad input
# failed naming the problem and wrote none of the finished-looking FILEs) and finish LABEL
# (prints the counts; fails the test if anything failed). INTERLOCK_KEEP_TEST_OUTPUT=1 keeps
# $work (its path is printed) to look at what a test wrote.
work=$(mktemp -d)
if [[ -n ${INTERLOCK_KEEP_TEST_OUTPUT:-} ]]; then
  echo "test outputs kept in $work"
else
  trap 'rm -rf "$work"' EXIT
fi
passed=0
failed=0
check() { # NAME CONDITION-COMMAND...
  local name=$1; shift
  if "$@"; then passed=$((passed + 1)); echo "PASS $name"; else failed=$((failed + 1)); echo "FAIL $name"; fi
}
refused() { # NAME EXIT-CODE EXPECTED-TEXT STDERR-FILE [FINISHED-LOOKING-FILE...]
  local name=$1 rc=$2 expect=$3 stderr=$4
  shift 4
  local msg why="" f
  msg=$(tr -s ' \n' '  ' < "$stderr")
  [[ $rc -ne 0 ]] || why="exit code 0"
  [[ "$msg" == *"$expect"* ]] || why="$why; message lacks '$expect'"
  for f in "$@"; do
    [[ ! -e $f ]] || why="$why; finished-looking output written ($(basename "$f"))"
  done
  if [[ -z $why ]]; then
    passed=$((passed + 1)); echo "PASS $name (exit $rc): ${msg:0:200}"
  else
    failed=$((failed + 1)); echo "FAIL $name: ${why#; }"; echo "  stderr: $msg"
  fi
}
finish() { # LABEL
  echo "$1: $passed passed, $failed failed"
  [[ $failed -eq 0 ]]
}
