#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS]: builds the libFuzzer targets (build-fuzz/, clang)
# and runs each for SECONDS (default 60), two at a time ($SH_FUZZ_JOBS),
# from a seed corpus of the golden, error and regression files. Prints executions and coverage per target;
# exits with the number of targets that found a crash, leaving the input in
# build-fuzz/findings/ (minimize it with -minimize_crash=1 and add it to
# tests/regression/).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh
seconds=${1:-60}
# -O1 and line tables: libFuzzer's usual flags, and a third less compiler
# time than -O2 -g (the whole fuzz build from scratch: 269 s of CPU at -O1
# against 396 s at -O2, clang 14, both with the sanitizers). The
# difference once seen at -O1 (the interpreter gave +0 for a subnormal the
# native code kept, in fast mode) was a stale object, not the optimization
# level: interpreter.cpp was being compiled as the merge that redefined
# fast changed its headers, so ninja kept an interpreter of the old fast
# mode (which flushed subnormals); sh_build now builds such sources again.
CC=clang CXX=clang++ sh_build build-fuzz -DSH_FUZZ=ON \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"

shopt -s nullglob
corpus_of() {  # the seed files for one target
  local files=()
  case $1 in
    fuzz_smb | fuzz_execute) files=(tests/golden/*.smb tests/regression/*.smb) ;;
    fuzz_asm) files=(tests/golden/*.sasm examples/asm/*.sasm tests/error/*.sasm tests/regression/*.sasm) ;;
    fuzz_manifest) files=(tests/golden/*.json tests/regression/*.json) ;;
    fuzz_scene) files=(tests/fuzz/scene_seeds/*.json) ;;
    fuzz_native) files=(tests/fuzz/scene_seeds/*.json) ;;  # any bytes: they seed the program generator
    fuzz_obj) files=(tests/fuzz/obj_seeds/*.obj) ;;
    fuzz_image) files=(tests/golden/figure1/*.png tests/fuzz/image_seeds/*) ;;
  esac
  printf '%s\n' "${files[@]}"
}

# run_target TARGET: fuzzes one target; writes its one-line result to
# build-fuzz/TARGET.result and exits non-zero on a finding.
run_target() {
  local target=$1
  local corpus=build-fuzz/corpus/$target
  mkdir -p "$corpus"
  corpus_of "$target" | xargs -r cp -t "$corpus"
  local log=build-fuzz/$target.log result=build-fuzz/$target.result
  local timeout=10
  [ "$target" = fuzz_native ] && timeout=120  # each input runs the C++ compiler
  # Leaks inside libraries we do not build are suppressed by name
  # (tests/fuzz/lsan.supp); matching a name inside OpenImageIO needs the
  # full stack of the allocation, so the targets that read images unwind
  # it slowly.
  local unwind=1
  case $target in fuzz_image | fuzz_scene) unwind=0 ;; esac
  if ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}fast_unwind_on_malloc=$unwind \
     LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan.supp \
     build-fuzz/tests/fuzz/$target -max_total_time="$seconds" -print_final_stats=1 -timeout="$timeout" -rss_limit_mb=2048 \
       -artifact_prefix=build-fuzz/findings/$target- "$corpus" >"$log" 2>&1; then
    local execs cov
    execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | awk '{print $2}')
    cov=$(grep -Eo 'cov: [0-9]+' "$log" | tail -1 | awk '{print $2}')
    echo "$target: ${execs:-?} executions in ${seconds}s, coverage ${cov:-?} edges, no finding" >"$result"
  else
    { echo "$target: FINDING (see $log and build-fuzz/findings/)"
      grep -E 'ERROR|runtime error|what\(\)' "$log" | head -5; } >"$result"
    return 1
  fi
}

# The targets run two at a time (one per core of the CI machine: each
# target is one process), each for the full SECONDS; results print in the
# list's order.
targets=(fuzz_smb fuzz_asm fuzz_manifest fuzz_execute fuzz_scene fuzz_obj fuzz_image fuzz_native)
jobs=${SH_FUZZ_JOBS:-2}
mkdir -p build-fuzz/findings
rm -f build-fuzz/*.result
running=0
for target in "${targets[@]}"; do
  run_target "$target" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true
status=0
for target in "${targets[@]}"; do
  cat "build-fuzz/$target.result" 2>/dev/null || echo "$target: no result (the fuzzer did not finish)"
  grep -q FINDING "build-fuzz/$target.result" 2>/dev/null && status=$((status + 1))
  [ -f "build-fuzz/$target.result" ] || status=$((status + 1))
done
exit $status
