# Shared by the command-line test scripts: counters, check, and the summary.
# Source it after setting $work (a scratch directory).
passed=0 failed=0

check() {  # check NAME COMMAND...: the command must succeed
  local name=$1
  shift
  if "$@" >"$work/out.txt" 2>"$work/err.txt"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAILED: $name"
    sed 's/^/  | /' "$work/out.txt" "$work/err.txt"
  fi
}

fails_with() {  # fails_with NAME PATTERN COMMAND...: non-zero exit and stderr matching PATTERN
  local name=$1 pattern=$2
  shift 2
  "$@" >"$work/out.txt" 2>"$work/err.txt"
  local rc=$?
  if [ $rc -ne 0 ] && grep -Eq -- "$pattern" "$work/err.txt"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAILED: $name (exit $rc, wanted non-zero and stderr matching '$pattern')"
    sed 's/^/  | /' "$work/out.txt" "$work/err.txt"
  fi
}

# Prints the closing line and returns non-zero if any check failed.
summary() {
  echo "${1:+$1: }$passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
