#!/usr/bin/env bash
# figure1_test.sh render SHC FACTOR_BRDF SOURCE_DIR WORK_DIR
# figure1_test.sh golden SOURCE_DIR WORK_DIR
# figure1_test.sh optimizer SHC FACTOR_BRDF IMAGE_BITS_EQUAL SOURCE_DIR WORK_DIR
#
# The Figure 1 panels as a test (docs/figure1-tests.md):
#   render  builds the artifacts with the shc under test (the five sources of
#           scripts/figure1.sh, so the generator cache is shared with ./run.sh),
#           factors the satin BRDF small and fast (same BRDF parameters as
#           scripts/figure1.sh), writes the scenes into WORK_DIR with every
#           path pointing at WORK_DIR, and renders the five panels at 128x128
#           into WORK_DIR/{phong,brdf,marble,wood,julia}.png, and the satin
#           panel's ground truth (the analytic BRDF) into WORK_DIR/brdf_analytic.png.
#   golden  compares each panel with tests/golden/figure1/NAME.png (idiff with
#           the thresholds below, and a PSNR floor).
#   optimizer  builds the same artifacts with `shc build -O0` and with the
#           optimizer (-O1), and marble without a NOISE opcode both ways too
#           (the most code for the optimizer); renders every Figure 1 scene
#           in each precision mode at 64x64 from both builds as float EXR;
#           the two images of each scene and mode must be the same bytes:
#           the optimizer must change no image in reference, accurate and
#           half (formats/SPEC.md 7.9). Not fast: there the optimizer's
#           fusing of MUL into ADD (a fused MAD, one rounding) is the change
#           of bits fast trades for speed; every other pass is checked in
#           fast too by sh_optimize_test. docs/figure1-tests.md.
# scripts/regen-figure1-golden.sh runs "render" and copies the panels over the
# goldens: the only way they change.
set -euo pipefail
mode=${1:-}
panels=(phong brdf marble wood julia)
size=128x128
sources=(examples/shaders/{phong,modular_phong,brdf,noise,julia}.cpp)

abs() { case $1 in /*) echo "$1" ;; *) echo "$PWD/$1" ;; esac; }
find_python() {
  python=$(command -v python3)
  [ -x /usr/bin/python3 ] && python=/usr/bin/python3
  return 0
}

# factor_brdfs FACTOR_BRDF WORK: the satin BRDF factors (scripts/figure1.sh's
# BRDFs, smaller maps, fewer samples) in WORK/brdf and their scenes
# (brdf_conditional.json, brdf_unrolled.json, brdf_analytic.json) in
# WORK/scenes. Run in SOURCE_DIR.
factor_brdfs() {
  local factor=$1 work=$2
  local fit=(--size 16 --samples 4000 --weighting radiance --refine 3)
  "$factor" --brdf ashikhmin-shirley --nu 8 --nv 80 --rs 0.5 0.3 0.35 --rd 0.8 0.25 0.3 "${fit[@]}" \
    -o "$work/brdf/satin_u" >"$work/factor.log"
  "$factor" --brdf ashikhmin-shirley --nu 80 --nv 8 --rs 0.35 0.4 0.5 --rd 0.2 0.35 0.7 "${fit[@]}" \
    -o "$work/brdf/satin_v" >>"$work/factor.log"
  mkdir -p "$work/scenes"
  "$python" scripts/brdf-scenes.py "$work/brdf/satin_u" "$work/brdf/satin_v" "$work/scenes"
}

# retarget_scenes ARTIFACTS OUT_DIR NAME=SCENE...: writes OUT_DIR/NAME.json,
# SCENE with what it takes from the shaders' build (the artifact, and a
# texture the compiler generated: .../out/shaders/X or .../out/shaders-nonoise/X)
# taken from the same folder name under ARTIFACTS, its other texture files
# made absolute, and its output OUT_DIR/NAME.png.
retarget_scenes() {
  "$python" - "$@" <<'EOF'
import json, os, sys
artifacts, out_dir, pairs = sys.argv[1], sys.argv[2], sys.argv[3:]
os.makedirs(out_dir, exist_ok=True)
for pair in pairs:
    name, path = pair.split("=", 1)
    with open(path) as f:
        scene = json.load(f)
    def moved(p):
        folder = os.path.basename(os.path.dirname(p))
        if folder.startswith("shaders"):
            return os.path.join(artifacts, folder, os.path.basename(p))
        return os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), p))
    scene["artifact"] = moved(scene["artifact"])
    for texture in scene.get("textures", {}).values():
        if "file" in texture:
            texture["file"] = moved(texture["file"])
    scene["output"] = os.path.join(out_dir, name + ".png")
    with open(os.path.join(out_dir, name + ".json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")
EOF
}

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
  find_python
  shc=$(abs "$shc") factor=$(abs "$factor") work=$(abs "$work")
  rm -rf "$work" && mkdir -p "$work/scenes"
  cd "$src"
  start=$SECONDS
  # 1. The artifacts.
  "$shc" build "${sources[@]}" -o "$work/shaders" >"$work/build.log"
  # 2. The satin BRDF factors.
  factor_brdfs "$factor" "$work"
  # 3. The scenes with their artifacts in WORK_DIR.
  fig=$src/examples/scenes/figure1
  retarget_scenes "$work" "$work/scenes" phong="$fig/phong.json" marble="$fig/marble.json" \
    wood="$fig/wood.json" julia="$fig/julia.json" brdf="$work/scenes/brdf_conditional.json" \
    brdf_analytic="$work/scenes/brdf_analytic.json"
  # 4. The panels, and the satin panel's ground truth (the analytic BRDF per
  #    fragment) for figure1_independent.
  for name in "${panels[@]}" brdf_analytic; do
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
optimizer)
  [ $# -eq 6 ] || { echo "usage: $0 optimizer SHC FACTOR_BRDF IMAGE_BITS_EQUAL SOURCE_DIR WORK_DIR" >&2; exit 2; }
  shc=$2 factor=$3 bits_equal=$4 src=$5 work=$6
  find_python
  shc=$(abs "$shc") factor=$(abs "$factor") bits_equal=$(abs "$bits_equal") work=$(abs "$work")
  rm -rf "$work" && mkdir -p "$work"
  cd "$src"
  start=$SECONDS
  opt_size=64x64
  modes=(reference accurate half)  # not fast: see the top
  # Every module of the five sources, and the scenes of run.sh's figure
  # (scripts/figure1.sh) that render them.
  modules=(phong phong_class phong_class_dull brdf_unrolled brdf_conditional brdf_analytic noise julia)
  fig=$src/examples/scenes/figure1
  factor_brdfs "$factor" "$work"
  scenes=(phong="$fig/phong.json" marble="$fig/marble.json" wood="$fig/wood.json" julia="$fig/julia.json"
          marble_nonoise="$fig/marble_nonoise.json" brdf="$work/scenes/brdf_conditional.json"
          brdf_unrolled="$work/scenes/brdf_unrolled.json" brdf_analytic="$work/scenes/brdf_analytic.json")
  failed=0
  for level in 0 1; do
    # One cached generator serves both levels (the level is an argument of its run).
    # No native code: this test is the optimizer's (the renders below run
    # the interpreter); both engines on every scene are shc_native's.
    "$shc" build "${sources[@]}" -o "$work/O$level/shaders" -O$level --no-native >"$work/build-O$level.log"
    "$shc" build "${sources[@]}" -o "$work/O$level/shaders-nonoise" --only noise \
      --target examples/targets/no-noise.json -O$level --no-native >>"$work/build-O$level.log"
    retarget_scenes "$work/O$level" "$work/O$level/scenes" "${scenes[@]}"
    # The modular Phong (5.1.3) has no scene of its own: the Phong panel's,
    # with its exponent compiled in, kd its texture and ks its attribute.
    for m in phong_class phong_class_dull; do
      "$python" - "$work/O$level/scenes/phong.json" "$work/O$level/scenes/$m.json" "$m" <<'EOF'
import json, os, sys
src, dst, module = sys.argv[1:]
with open(src) as f:
    scene = json.load(f)
scene["artifact"] = os.path.join(os.path.dirname(scene["artifact"]), module + ".smb")
del scene["attributes"]["phong_exp"]
scene["attributes"]["ks"] = scene["textures"].pop("phong_ks")["constant"]
scene["textures"]["kd"] = scene["textures"].pop("phong_kd")
with open(dst, "w") as f:
    json.dump(scene, f, indent=2)
EOF
    done
  done
  # Without this the comparison would prove nothing: -O0 must really be
  # unoptimized, every module longer than with the optimizer.
  count() { "$shc" dis "$1" | grep -cE '^ *[A-Z][A-Z0-9]*(\.[A-Za-z0-9]+)* ' || true; }
  for m in "${modules[@]}" shaders-nonoise/noise; do
    case $m in */*) rel=$m ;; *) rel=shaders/$m ;; esac
    n0=$(count "$work/O0/$rel.smb") n1=$(count "$work/O1/$rel.smb")
    if [ "$n0" -le "$n1" ]; then
      echo "FAILED: $rel: -O0 has $n0 instructions, -O1 $n1: -O0 is not the unoptimized program"
      failed=$((failed + 1))
    else
      echo "ok: $rel: $n0 instructions at -O0, $n1 at -O1"
    fi
  done
  pairs=()
  for name in "${scenes[@]%%=*}" phong_class phong_class_dull; do
    for m in "${modes[@]}"; do
      for level in 0 1; do
        "$shc" render "$work/O$level/scenes/$name.json" --size "$opt_size" --precision "$m" \
          --engine interpreter -o "$work/O$level/$name.$m.exr" --quiet
      done
      pairs+=("$work/O0/$name.$m.exr" "$work/O1/$name.$m.exr")
    done
  done
  compared=$((${#pairs[@]} / 2))
  # One run for all pairs: it prints a line for each pair that differs.
  set +e
  "$bits_equal" "${pairs[@]}" >"$work/diff.txt" 2>&1
  rc=$?
  set -e
  for ((i = 0; i < ${#pairs[@]}; i += 2)); do
    what=$(basename "${pairs[i]}" .exr)
    if grep -qF -- "${pairs[i]} and " "$work/diff.txt"; then
      echo "FAILED: ${what%.*} ${what##*.}: the optimizer changed the image:"
      grep -F -- "${pairs[i]} and " "$work/diff.txt" | sed 's/^/  | /'
      failed=$((failed + 1))
    else
      echo "ok: ${what%.*} ${what##*.}: -O0 and -O1 images identical"
    fi
  done
  if [ $rc -ne 0 ] && [ $failed -eq 0 ]; then
    echo "FAILED: image_bits_equal exit $rc:"
    sed 's/^/  | /' "$work/diff.txt"
    failed=1
  fi
  echo "compared $compared image pairs ($((compared / ${#modes[@]})) scenes x ${#modes[@]} modes, $opt_size) in $((SECONDS - start)) s"
  if [ $failed -ne 0 ]; then
    echo "$failed checks failed: the optimizer (libsh/src/passes/) must change no image in any precision mode"
    exit 1
  fi
  ;;
*)
  echo "usage: $0 render SHC FACTOR_BRDF SOURCE_DIR WORK_DIR | golden SOURCE_DIR WORK_DIR" \
    "| optimizer SHC FACTOR_BRDF IMAGE_BITS_EQUAL SOURCE_DIR WORK_DIR" >&2
  exit 2
  ;;
esac
