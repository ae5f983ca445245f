#!/usr/bin/env bash
# scripts/bench-satin.sh: the satin panel's speed-against-accuracy trade
# (issue 19): shc bench on the analytic satin (out/scenes/brdf_analytic.json,
# the reference) with the factored shaders beside it (--compare): the Figure
# 1 shader (material 0 parabolic maps, material 1 cube maps), both materials
# in parabolic maps, both in cube maps; each with its textures as u8, f16 and
# f32. Writes docs/bench/satin.{txt,csv,png}. Needs scripts/figure1.sh's
# out/ (the factors and scenes); builds examples/shaders/brdf_maps.cpp.
# SHC overrides the tool; SIZE (512x512) and RUNS (5) the measurement.
set -euo pipefail
cd "$(dirname "$0")/.."
shc=${SHC:-build/shc/shc}
size=${SIZE:-512x512}
runs=${RUNS:-5}
[ -f out/scenes/brdf_analytic.json ] || { echo "bench-satin.sh: run scripts/figure1.sh (./run.sh) first" >&2; exit 1; }
"$shc" build examples/shaders/brdf_maps.cpp -o out/shaders-maps >/dev/null
"$shc" bench out/scenes/brdf_analytic.json --size "$size" --runs "$runs" \
  --compare "factored=out/scenes/brdf_conditional.json" \
  --compare "parabolic=out/scenes/brdf_parabolic.json" \
  --compare "cube=out/scenes/brdf_cube.json" \
  --csv docs/bench/satin.csv --plot docs/bench/satin.png | tee docs/bench/satin.txt
