#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS]: builds the libFuzzer targets (build-fuzz/, clang)
# and runs each for SECONDS (default 60) from a seed corpus of the golden,
# error and regression files. Prints executions and coverage per target;
# exits with the number of targets that found a crash, leaving the input in
# build-fuzz/findings/ (minimize it with -minimize_crash=1 and add it to
# tests/regression/).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh
seconds=${1:-60}
CC=clang CXX=clang++ sh_build build-fuzz -DSH_FUZZ=ON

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

status=0
mkdir -p build-fuzz/findings
for target in fuzz_smb fuzz_asm fuzz_manifest fuzz_execute fuzz_scene fuzz_obj fuzz_image fuzz_native; do
  corpus=build-fuzz/corpus/$target
  mkdir -p "$corpus"
  corpus_of "$target" | xargs -r cp -t "$corpus"
  log=build-fuzz/$target.log
  timeout=10
  [ "$target" = fuzz_native ] && timeout=120  # each input runs the C++ compiler
  # Leaks inside libraries we do not build are suppressed by name
  # (tests/fuzz/lsan.supp); matching a name inside OpenImageIO needs the
  # full stack of the allocation, so the targets that read images unwind
  # it slowly.
  unwind=1
  case $target in fuzz_image | fuzz_scene) unwind=0 ;; esac
  if ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}fast_unwind_on_malloc=$unwind \
     LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan.supp \
     build-fuzz/tests/fuzz/$target -max_total_time="$seconds" -print_final_stats=1 -timeout="$timeout" -rss_limit_mb=2048 \
       -artifact_prefix=build-fuzz/findings/$target- "$corpus" >"$log" 2>&1; then
    execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | awk '{print $2}')
    cov=$(grep -Eo 'cov: [0-9]+' "$log" | tail -1 | awk '{print $2}')
    echo "$target: ${execs:-?} executions in ${seconds}s, coverage ${cov:-?} edges, no finding"
  else
    echo "$target: FINDING (see $log and build-fuzz/findings/)"
    grep -E 'ERROR|runtime error|what\(\)' "$log" | head -5
    status=$((status + 1))
  fi
done
exit $status
