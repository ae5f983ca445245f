#!/usr/bin/env bash
# pip_install_test.sh PYTHON SOURCE_DIR WORK_DIR LIBSMASH ARTIFACTS
# `pip install SOURCE_DIR/python` into a fresh virtual environment (offline,
# with the system's setuptools and wheel, through the in-tree backend
# python/build_backend), the runtime given as --config-settings; then, with
# no SMASH_* variable, the installed package loads the libsmash.so its wheel
# carries and renders a scene; and the install left nothing in the tree.
set -eu
python=$1 src=$2 work=$3 lib=$4 artifacts=$5
rm -rf "$work" && mkdir -p "$work"
listing() { (cd "$src/python" && find . | LC_ALL=C sort); }
listing >"$work/tree-before.txt"
"$python" -m venv --without-pip --system-site-packages "$work/venv"  # pip: the system's
"$work/venv/bin/python" -m pip install -q --no-build-isolation --no-index "$src/python" \
  --config-settings "smash-library=$lib" >"$work/pip.log" 2>&1 || { cat "$work/pip.log"; exit 1; }
listing >"$work/tree-after.txt"
diff "$work/tree-before.txt" "$work/tree-after.txt" || { echo "FAIL: pip install left files in python/"; exit 1; }
grep -qx "Tag: py3-none-linux_x86_64" "$work"/venv/lib/python3*/site-packages/sh_smash-*.dist-info/WHEEL ||
  { echo "FAIL: the wheel is not a platform wheel (py3-none-linux_x86_64)"; exit 1; }

# A 64x64 scene of the Phong pair: a sphere and a torus.
cat >"$work/scene.json" <<JSON
{"artifact": "$artifacts/phong.smb",
 "attributes": {"modelview": {"translate": [0, 0, -3]},
                "perspective": {"perspective": {"fovy": 45, "near": 0.5, "far": 10}},
                "light_position": [3, 3, 0], "light_color": [18, 18, 18], "phong_exp": 32},
 "textures": {"phong_kd": {"checkerboard": {"size": 16, "squares": 4}}, "phong_ks": {"constant": [0.5, 0.5, 0.5]}},
 "geometry": [{"sphere": {"slices": 16, "stacks": 8}}, {"torus": {"major": 1.2, "minor": 0.2}}],
 "resolution": [64, 64], "clear": [0.1, 0.1, 0.15, 1]}
JSON
cd "$work"  # not the source tree: the installed copy must be the one imported
# Under sanitizers the test sets SH_TEST_PRELOAD (the ASan runtime).
env -u SMASH_LIBRARY -u PYTHONPATH -u PKG_CONFIG_PATH ${SH_TEST_PRELOAD:+LD_PRELOAD=$SH_TEST_PRELOAD} \
  "$work/venv/bin/python" - "$work" "$src" <<'PY'
import os, sys
import numpy as np
import smash
work, src = (os.path.realpath(p) for p in sys.argv[1:3])
venv = os.path.join(work, "venv")
assert os.path.realpath(smash.__file__).startswith(venv), smash.__file__
assert os.path.realpath(smash.library_path()).startswith(venv), smash.library_path()  # the wheel's runtime
version = open(os.path.join(src, "VERSION")).read().strip()
assert smash.version() == smash.__version__ == version, (smash.version(), smash.__version__, version)
assert os.path.isfile(os.path.join(os.path.dirname(smash.__file__), "py.typed"))
with smash.Context() as ctx:
    image = ctx.render_scene(os.path.join(work, "scene.json"))
clear = np.array([26, 26, 38, 255], np.uint8)  # round(0.1 * 255), round(0.15 * 255)
drawn = int((image != clear).any(axis=2).sum())
assert 500 < drawn < 64 * 64, drawn
print("installed sh-smash", smash.__version__, "rendered", drawn, "pixels with", smash.library_path())
PY
