#!/usr/bin/env bash
# ./test.sh: install what is missing, build, and run every test; exits
# non-zero on any failure. Runs the suite twice: a warnings-as-errors build
# (build/) and an AddressSanitizer + UndefinedBehaviorSanitizer build
# (build-asan/), then runs each libFuzzer target for a bounded time
# (60 s; ./test.sh --long for 10 minutes each).
set -euo pipefail
cd "$(dirname "$0")"
source scripts/common.sh

fuzz_seconds=60
[ "${1:-}" = "--long" ] && fuzz_seconds=600

sh_ensure_packages

run_suite() {
  local dir=$1
  shift
  sh_build "$dir" -DSH_WERROR=ON "$@"
  if ! ctest --test-dir "$dir" --output-on-failure -j2 >"$dir/ctest.log" 2>&1; then
    grep -E -v '^ *[0-9]+/[0-9]+ Test +#[0-9]+: .* Passed' "$dir/ctest.log" | tail -80
    return 1
  fi
  grep -E 'tests passed|Total Test time' "$dir/ctest.log" || true
}

echo "== build/ (warnings as errors)"
run_suite build
echo "== build-asan/ (AddressSanitizer, UndefinedBehaviorSanitizer)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  run_suite build-asan -DSH_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug
echo "== fuzzing (${fuzz_seconds} s per target)"
scripts/fuzz.sh "$fuzz_seconds"
