#!/usr/bin/env bash
# ./run.sh: install what is missing, build into build/, and do the main job:
# assemble, validate and disassemble the sample SMASH programs into out/,
# render the hand-assembled Phong pair through the sm* API, and make
# Figure 1 of the paper from its shaders (scripts/figure1.sh).
set -euo pipefail
cd "$(dirname "$0")"
source scripts/common.sh

sh_ensure_packages
# The options ./test.sh builds build/ with: sh_build reconfigures a folder
# whose options change, so the same ones here keep ./run.sh and ./test.sh
# from rebuilding everything for each other (Debian 12's compiler, which
# CI builds with, gives no warning).
sh_build build -DSH_WERROR=ON
if [ "${1:-}" = bench ]; then build/bench/bench_peers "${@:2}"; exit; fi

shc=build/shc/shc
mkdir -p out
for src in examples/asm/*.sasm; do
  name=$(basename "$src" .sasm)
  "$shc" asm "$src" -o "out/$name.smb" >/dev/null
  "$shc" validate "out/$name.smb" >/dev/null
  "$shc" dis "out/$name.smb" -o "out/$name.sasm"
  cmp -s "$src" "out/$name.sasm" || { echo "round trip of $src differs: diff $src out/$name.sasm"; exit 1; }
  echo "out/$name.smb  out/$name.json  out/$name.sasm  (assembled, validated, disassembled: identical text)"
done
build/examples/phong_sphere out/phong.smb out/phong_sphere.png 512 >/dev/null
"$shc" render examples/scenes/phong.json --quiet -o out/phong_scene.png
"$shc" render examples/scenes/julia.json --quiet -o out/julia.png
echo "out/phong_sphere.png out/phong_scene.png out/julia.png  (rendered)"

# Figure 1 of the paper from the paper's shaders, through shc build.
SHC="$shc" FACTOR_BRDF=build/examples/tools/factor_brdf scripts/figure1.sh
