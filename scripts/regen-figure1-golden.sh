#!/usr/bin/env bash
# scripts/regen-figure1-golden.sh: rewrites tests/golden/figure1/{phong,brdf,
# marble,wood,julia}.png, the 128x128 Figure 1 panels that the figure1_golden
# test compares renders with (docs/figure1-tests.md). It runs the same steps
# as the test (tests/figure1/figure1_test.sh render) with the built tools;
# SHC and FACTOR_BRDF override them. The only way those goldens change: look
# at the new images (and `git diff --stat`) before committing them.
set -euo pipefail
cd "$(dirname "$0")/.."
shc=${SHC:-build/shc/shc}
factor=${FACTOR_BRDF:-build/examples/tools/factor_brdf}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bash tests/figure1/figure1_test.sh render "$shc" "$factor" "$PWD" "$work"
mkdir -p tests/golden/figure1
for name in phong brdf marble wood julia; do
  cp "$work/$name.png" "tests/golden/figure1/$name.png"
done
echo "wrote tests/golden/figure1/{phong,brdf,marble,wood,julia}.png"
