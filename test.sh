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
  run_suite build-asan -DSH_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug -DSH_BUILD_BENCH=OFF \
    -DCMAKE_CXX_FLAGS_DEBUG=-g1 -DCMAKE_C_FLAGS_DEBUG=-g1  # line tables: what a sanitizer report needs, 10% less compiler time than -g
echo "== build-tsan/ (ThreadSanitizer: the threaded pipeline and two contexts on two threads)"
# build/'s shc assembles the tests' artifacts, so shc, libsh and the stubs
# are not compiled again under TSan.
SH_TARGETS="smash_render_test capi_test" sh_build build-tsan -DSH_TSAN=ON -DSH_WERROR=ON -DSH_BUILD_SHC="$PWD/build/shc/shc"
tsan_tests=0
for t in "build-tsan/tests/smash/smash_render_test --gtest_filter=*ThreadCount*" \
         "build-tsan/tests/capi/capi_test --gtest_filter=*Thread*"; do
  if ! TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 $t >build-tsan/tsan.log 2>&1; then
    tail -60 build-tsan/tsan.log
    echo "ThreadSanitizer run failed: $t"
    exit 1
  fi
  tsan_tests=$((tsan_tests + $(grep -Eo '\[  PASSED  \] [0-9]+' build-tsan/tsan.log | awk '{print $NF}')))
done
echo "$tsan_tests threaded tests passed under ThreadSanitizer"

echo "== fuzzing (${fuzz_seconds} s per target)"
fuzz_failed=0
scripts/fuzz.sh "$fuzz_seconds" || fuzz_failed=$?

# One closing line over both suites and the fuzz runs.
total=0
for log in build/ctest.log build-asan/ctest.log; do
  n=$(grep -Eo 'tests failed out of [0-9]+' "$log" | awk '{print $NF}')
  total=$((total + ${n:-0}))
done
fuzz_targets=$(ls tests/fuzz/*.cpp | wc -l)
if [ "$fuzz_failed" -eq 0 ]; then
  echo "total: $((total + tsan_tests + fuzz_targets)) passed, 0 failed"
else
  echo "total: $((total + tsan_tests + fuzz_targets - fuzz_failed)) passed, $fuzz_failed failed (fuzzing found a crash; see above)"
  exit 1
fi
