#!/usr/bin/env bash
# pick_test.sh SHC SOURCE_DIR PANELS_DIR WORK_DIR PYTHON
# shc bench --pick and shc render --precision auto on the Figure 1 scenes
# (PANELS_DIR/scenes, made by figure1_render) with the tolerances they
# declare (examples/scenes/figure1: PSNR >= 40 dB; the satin panel, whose
# scene scripts/brdf-scenes.py writes, gets the same here), at 32x32: the
# pick meets the tolerance and no faster variant does (tests/lib/pick_check.py),
# and --precision auto renders with it.
set -u
shc=$1 src=$2 panels=$3 work=$4 python=$5
rm -rf "$work" && mkdir -p "$work"
source "$src/tests/lib/cli_checks.sh"
export SHC_CACHE_DIR="$work/cache"
for name in phong marble wood julia brdf; do
  scene="$panels/scenes/$name.json"
  if [ ! -f "$scene" ]; then
    failed=$((failed + 1))
    echo "FAILED: $name: no scene $scene (the figure1_render test makes it)"
    continue
  fi
  "$python" - "$scene" "$work/$name.json" <<'PY'
import json, sys
scene = json.load(open(sys.argv[1]))
scene.setdefault("tolerance", {"psnr": 40})
scene.pop("output", None)
json.dump(scene, open(sys.argv[2], "w"), indent=2)
PY
  check "$name: the scene declares its tolerance" "$python" -c "import json; assert json.load(open('$work/$name.json'))['tolerance']"
  check "$name: --pick" "$shc" bench "$work/$name.json" --pick --size 32x32 --runs 1 --json "$work/$name.pick.json"
  check "$name: the pick is the fastest within the tolerance" "$python" "$src/tests/lib/pick_check.py" \
    "$work/$name.pick.json" "$work/$name.json"
  check "$name: --precision auto" "$shc" render "$work/$name.json" --precision auto --size 32x32 -o "$work/$name.png"
done
summary "Figure 1 picks"
