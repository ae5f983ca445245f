#!/usr/bin/env bash
# figure1_test.sh render SHC FACTOR_BRDF SOURCE_DIR WORK_DIR
# figure1_test.sh golden SOURCE_DIR WORK_DIR
#
# The Figure 1 panels as a test (docs/figure1-tests.md):
#   render  builds the artifacts with the shc under test (the five sources of
#           scripts/figure1.sh, so the generator cache is shared with ./run.sh),
#           factors the satin BRDF small and fast (same BRDF parameters as
#           scripts/figure1.sh), writes the scenes into WORK_DIR with every
#           path pointing at WORK_DIR, and renders the five panels at 128x128
#           into WORK_DIR/{phong,brdf,marble,wood,julia}.png.
#   golden  compares each panel with tests/golden/figure1/NAME.png (idiff with
#           the thresholds below, and a PSNR floor).
# scripts/regen-figure1-golden.sh runs "render" and copies the panels over the
# goldens: the only way they change.
set -euo pipefail
mode=${1:-}
panels=(phong brdf marble wood julia)
size=128x128

# The thresholds (measured values and reasons in docs/figure1-tests.md).
# Channel values are in [0, 1]; 1/255 = 0.0039 is one step of an 8-bit PNG.
# On one machine the render is deterministic: identical is expected (and
# reported when not). Another CPU or compiler may round a few values
# differently (libm, FMA contraction), which can flip the coverage of a
# silhouette pixel or the iteration count of a Julia pixel near the set.
fail=0.008         # a pixel "fails" beyond 2/255 ...
failpercent=0.5    # ... and at most 0.5% of the pixels (81 of 128x128) may fail
hardfail=0.5       # no pixel may be off by more than 0.5
warn=0.000001      # any difference at all is reported as a warning
min_psnr=40        # dB, over the whole image (one Julia pixel wrong by 0.8 in R, G and B: 44 dB)

case "$mode" in
render)
  [ $# -eq 5 ] || { echo "usage: $0 render SHC FACTOR_BRDF SOURCE_DIR WORK_DIR" >&2; exit 2; }
  shc=$2 factor=$3 src=$4 work=$5
  python=$(command -v python3)
  [ -x /usr/bin/python3 ] && python=/usr/bin/python3
  abs() { case $1 in /*) echo "$1" ;; *) echo "$PWD/$1" ;; esac; }
  shc=$(abs "$shc") factor=$(abs "$factor") work=$(abs "$work")
  rm -rf "$work" && mkdir -p "$work/scenes"
  cd "$src"
  start=$SECONDS
  # 1. The artifacts.
  "$shc" build examples/shaders/{phong,modular_phong,brdf,noise,julia}.cpp -o "$work/shaders" >"$work/build.log"
  # 2. The satin BRDF factors (scripts/figure1.sh's BRDFs, smaller maps, fewer samples).
  "$factor" --brdf ashikhmin-shirley --nu 8 --nv 120 --rs 0.9 0.55 0.65 --rd 0.15 0.05 0.08 --size 16 --samples 4000 \
    -o "$work/brdf/satin_u" >"$work/factor.log"
  "$factor" --brdf ashikhmin-shirley --nu 120 --nv 8 --rs 0.6 0.7 0.9 --rd 0.05 0.08 0.15 --size 16 --samples 4000 \
    -o "$work/brdf/satin_v" >>"$work/factor.log"
  "$python" scripts/brdf-scenes.py "$work/brdf/satin_u" "$work/brdf/satin_v" "$work/scenes"
  # 3. The scenes with their artifacts (and outputs) in WORK_DIR: the figure1
  #    scenes name ../../../out/shaders/..., brdf-scenes.py names out/shaders/.
  "$python" - "$src/examples/scenes/figure1" "$work" <<'EOF'
import json, os, sys
figdir, work = sys.argv[1:]
sources = {name: os.path.join(figdir, name + ".json") for name in ("phong", "marble", "wood", "julia")}
sources["brdf"] = os.path.join(work, "scenes", "brdf_conditional.json")
for name, path in sources.items():
    with open(path) as f:
        scene = json.load(f)
    scene["artifact"] = os.path.join(work, "shaders", os.path.basename(scene["artifact"]))
    scene["output"] = os.path.join(work, name + ".png")
    with open(os.path.join(work, "scenes", name + ".json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")
EOF
  # 4. The panels.
  for name in "${panels[@]}"; do
    "$shc" render "$work/scenes/$name.json" --size "$size" -o "$work/$name.png" --quiet
  done
  echo "rendered ${panels[*]} ($size) into $work in $((SECONDS - start)) s"
  ;;
golden)
  [ $# -eq 3 ] || { echo "usage: $0 golden SOURCE_DIR WORK_DIR" >&2; exit 2; }
  src=$2 work=$3
  failed=0
  for name in "${panels[@]}"; do
    golden=$src/tests/golden/figure1/$name.png
    if [ ! -s "$work/$name.png" ]; then
      echo "FAILED: $name: no render $work/$name.png (the figure1_render test makes it)"
      failed=$((failed + 1))
      continue
    fi
    set +e
    idiff -fail $fail -failpercent $failpercent -hardfail $hardfail -warn $warn \
      -abs -od -o "$work/$name.diff.png" "$golden" "$work/$name.png" >"$work/$name.idiff.txt" 2>&1
    rc=$?
    set -e
    # idiff: 0 identical/pass, 1 warning (within the thresholds), 2 failure, 3+ error.
    psnr=$(sed -n 's/.*Peak SNR *[=:] *\([0-9.inf]*\).*/\1/p' "$work/$name.idiff.txt" | head -1)
    psnr_ok=1
    if [ -n "$psnr" ] && [ "$psnr" != "inf" ]; then
      psnr_ok=$(awk -v p="$psnr" -v m=$min_psnr 'BEGIN { print (p >= m) ? 1 : 0 }')
    fi
    if [ $rc -eq 0 ] && [ "$psnr_ok" = 1 ]; then
      echo "ok: $name (identical to the golden image)"
    elif [ $rc -eq 1 ] && [ "$psnr_ok" = 1 ]; then
      echo "ok: $name (within the thresholds, not identical: PSNR $psnr dB)"
      grep -E "Mean error|Max error|pixels" "$work/$name.idiff.txt" | sed 's/^/  | /'
    else
      echo "FAILED: $name: idiff status $rc, PSNR ${psnr:-?} dB (thresholds: -fail $fail -failpercent $failpercent" \
        "-hardfail $hardfail, PSNR >= $min_psnr dB); difference image $work/$name.diff.png"
      sed 's/^/  | /' "$work/$name.idiff.txt"
      failed=$((failed + 1))
    fi
  done
  if [ $failed -ne 0 ]; then
    echo "$failed of ${#panels[@]} panels differ from tests/golden/figure1/ (a wanted change: scripts/regen-figure1-golden.sh)"
    exit 1
  fi
  echo "all ${#panels[@]} panels match tests/golden/figure1/"
  ;;
*)
  echo "usage: $0 render SHC FACTOR_BRDF SOURCE_DIR WORK_DIR | golden SOURCE_DIR WORK_DIR" >&2
  exit 2
  ;;
esac
