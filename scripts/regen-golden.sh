#!/usr/bin/env bash
# Regenerates the golden binaries tests/golden/NAME.smb (and NAME.json) from
# the canonical text tests/golden/*.sasm and examples/asm/*.sasm with the
# built shc. Tests never do this: a change
# to a golden file is made here, on purpose, and explained in its commit.
set -euo pipefail
cd "$(dirname "$0")/.."
shc=${SHC:-build/shc/shc}
[ -x "$shc" ] || { echo "build shc first (./run.sh or cmake --build build)"; exit 1; }
for src in tests/golden/*.sasm examples/asm/*.sasm; do
  name=$(basename "$src" .sasm)
  out=tests/golden/$name.smb
  "$shc" asm "$src" -o "$out" --manifest "tests/golden/$name.json" >/dev/null
  echo "regenerated $out"
done
