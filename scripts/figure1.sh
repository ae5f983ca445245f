#!/usr/bin/env bash
# Figure 1 of "Shader Metaprogramming", made by the whole toolchain: the
# paper's shaders as C++ (examples/shaders/) -> shc build -> artifacts ->
# shc render, into out/:
#   out/figure1/{phong,brdf,marble,wood,julia}.png   the five panels, 512x512
#   out/figure1.png                                   side by side, labelled
#   out/julia/julia_{reference,accurate,fast,half}.png  the Julia set in every precision mode
#   out/noise/                                        marble with 8 octaves, and without a NOISE opcode
#   out/brdf/analytic.png                             the satin panel's ground truth (the analytic BRDF per fragment)
#   out/figure1-report.txt                            the differences measured (idiff, image_psnr)
# Run by ./run.sh after the build; SHC, FACTOR_BRDF and IMAGE_PSNR override the tools.
set -euo pipefail
cd "$(dirname "$0")/.."
shc=${SHC:-build/shc/shc}
factor=${FACTOR_BRDF:-build/examples/tools/factor_brdf}
psnr=${IMAGE_PSNR:-build/examples/tools/image_psnr}
sources=(examples/shaders/phong.cpp examples/shaders/modular_phong.cpp examples/shaders/brdf.cpp
         examples/shaders/noise.cpp examples/shaders/julia.cpp)
mkdir -p out/shaders out/shaders-noise8 out/shaders-nonoise out/figure1 out/julia out/noise out/brdf out/scenes
report=out/figure1-report.txt
: > "$report.tmp"

# 1. The artifacts: one generator for all the examples (cached by shc).
"$shc" build "${sources[@]}" -o out/shaders
"$shc" build "${sources[@]}" -o out/shaders-noise8 --only noise -p octaves=8
"$shc" build "${sources[@]}" -o out/shaders-nonoise --only noise --target examples/targets/no-noise.json

# 2. The satin BRDF factored into p(v) q(h) p(l): material 0 anisotropic
#    along the tangent (parabolic maps), material 1 along the bitangent
#    (cube maps). The fit weights each pair by the radiance it reflects and
#    refines on the shader's model (docs/brdf-factorization.md, "The satin
#    of Figure 1"); the same BRDFs, evaluated per fragment, are the ground
#    truth out/brdf/analytic.png.
satin_fit=(--size 32 --samples 20000 --weighting radiance --refine 3)
echo "== factor_brdf: material 0 (satin along the tangent), material 1 (along the bitangent)" >> "$report.tmp"
"$factor" --brdf ashikhmin-shirley --nu 8 --nv 80 --rs 0.5 0.3 0.35 --rd 0.8 0.25 0.3 "${satin_fit[@]}" \
  -o out/brdf/satin_u >> "$report.tmp"
"$factor" --brdf ashikhmin-shirley --nu 80 --nv 8 --rs 0.35 0.4 0.5 --rd 0.2 0.35 0.7 "${satin_fit[@]}" \
  -o out/brdf/satin_v >> "$report.tmp"
python3 scripts/brdf-scenes.py out/brdf/satin_u out/brdf/satin_v out/scenes

# 3. The five panels. The scenes write into out/, outside their own folders:
# --allow-output-outside (docs/scene.md, "Where a scene writes").
for scene in examples/scenes/figure1/{phong,marble,wood,julia}.json out/scenes/brdf_conditional.json; do
  "$shc" render "$scene" --quiet --allow-output-outside
done
"$shc" render out/scenes/brdf_unrolled.json -o out/brdf/unrolled.png --stats > out/brdf/unrolled_stats.txt
"$shc" render out/scenes/brdf_conditional.json -o out/brdf/conditional.png --stats > out/brdf/conditional_stats.txt
# The ground truth: the analytic BRDF per fragment (out/brdf/analytic.png),
# and each material alone, analytic and factored.
"$shc" render out/scenes/brdf_analytic.json --stats --allow-output-outside > out/brdf/analytic_stats.txt
for m in 0 1; do
  "$shc" render out/scenes/brdf_analytic_mat$m.json --quiet --allow-output-outside
  "$shc" render out/scenes/brdf_conditional_mat$m.json --quiet --allow-output-outside
done

oiiotool out/figure1/phong.png out/figure1/brdf.png out/figure1/marble.png out/figure1/wood.png out/figure1/julia.png \
  --mosaic:pad=8 5x1 -o out/figure1.tmp.png
# Labels under the panels, in a strip appended below.
oiiotool --pattern constant:color=0.08,0.08,0.1 2592x48 3 \
  --text:x=20:y=34:size=26:color=1,1,1:font=DejaVuSans "Phong (5.1)" \
  --text:x=540:y=34:size=26:color=1,1,1:font=DejaVuSans "satin BRDF, factored (5.2)" \
  --text:x=1060:y=34:size=26:color=1,1,1:font=DejaVuSans "marble (5.3)" \
  --text:x=1580:y=34:size=26:color=1,1,1:font=DejaVuSans "wood (5.3)" \
  --text:x=2100:y=34:size=26:color=1,1,1:font=DejaVuSans "Julia set (5.4)" \
  -o out/labels.tmp.png
# (--paste puts the first image named onto the second.)
oiiotool out/figure1.tmp.png --pattern constant:color=0.08,0.08,0.1 2592x560 3 --paste +0+0 -o out/canvas.tmp.png
oiiotool out/labels.tmp.png out/canvas.tmp.png --paste +0+512 -o out/figure1.png
rm -f out/canvas.tmp.png
rm -f out/figure1.tmp.png out/labels.tmp.png

# 4. What the variants change, measured.
compare() {  # compare NAME A B
  echo "== $1" >> "$report.tmp"
  local out
  out=$(idiff "$2" "$3" 2>&1 || true)  # idiff exits non-zero when the images differ
  if grep -qE "Mean error" <<<"$out"; then
    grep -E "Mean error|RMS error|Peak SNR|Max error|pixels" <<<"$out" | sed -n 1,5p >> "$report.tmp"
  else
    echo "  identical" >> "$report.tmp"
  fi
}
for mode in reference accurate fast half; do
  "$shc" render examples/scenes/figure1/julia.json --precision "$mode" -o "out/julia/julia_$mode.png" --quiet
done
for mode in accurate fast half; do compare "julia: $mode against reference" out/julia/julia_reference.png "out/julia/julia_$mode.png"; done
"$shc" render examples/scenes/figure1/marble_8.json --quiet --allow-output-outside
"$shc" render examples/scenes/figure1/marble_nonoise.json --quiet --allow-output-outside
compare "marble: noise from the hash texture (no NOISE opcode) against NOISE" out/figure1/marble.png out/noise/marble_nonoise.png
compare "marble: 8 octaves against 4" out/figure1/marble.png out/noise/marble_8.png
compare "brdf: SH_IF (5.2.3) against unrolled (5.2.2)" out/brdf/conditional.png out/brdf/unrolled.png
{
  echo "== brdf texture lookups (shc render --stats)"
  echo "unrolled (5.2.2):    $(grep 'texture lookups' out/brdf/unrolled_stats.txt)"
  echo "conditional (5.2.3): $(grep 'texture lookups' out/brdf/conditional_stats.txt)"
  echo "analytic:            $(grep 'texture lookups' out/brdf/analytic_stats.txt)"
  # Over the sphere's pixels (not the background); one material alone over
  # its own pixels (those black in both images, the other material's and the
  # unlit ones, left out). Issue 19 asks for at least 30 dB.
  echo "== brdf: factored (out/figure1/brdf.png) against the analytic BRDF (out/brdf/analytic.png), 512x512"
  "$psnr" out/brdf/analytic.png out/figure1/brdf.png --label "both materials"
  "$psnr" out/brdf/analytic_mat0.png out/brdf/factored_mat0.png --skip-black --label "material 0 (parabolic maps)"
  "$psnr" out/brdf/analytic_mat1.png out/brdf/factored_mat1.png --skip-black --label "material 1 (cube maps)"
} >> "$report.tmp"
mv "$report.tmp" "$report"
echo "out/figure1.png (and out/figure1/, out/julia/, out/noise/, out/brdf/; measurements in $report)"
