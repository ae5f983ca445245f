#!/usr/bin/env bash
# Regenerates tests/golden/sh/*.sasm, the disassembly of the paper's
# listings as libsh compiles them, with the built golden test. Tests never
# do this: a change to a golden file is made here, on purpose, and explained
# in its commit.
set -euo pipefail
cd "$(dirname "$0")/.."
test_bin=${SH_GOLDEN_TEST:-build/tests/sh/listings/sh_listings_golden_test}
[ -x "$test_bin" ] || { echo "build it first: cmake --build build --target sh_listings_golden_test"; exit 1; }
mkdir -p tests/golden/sh
SH_REGENERATE_GOLDEN=1 "$test_bin" --gtest_brief=1
