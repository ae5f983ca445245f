#!/usr/bin/env bash
# pip_install_test.sh PYTHON SOURCE_DIR WORK_DIR LIBSMASH
# `pip install ./python` into a fresh virtual environment (offline, with
# the system's setuptools and wheel), then the installed package loads the
# built library and reports its version.
set -eu
python=$1 src=$2 work=$3 lib=$4
rm -rf "$work" && mkdir -p "$work"
"$python" -m venv --system-site-packages "$work/venv"
# From a copy: setuptools writes build/ and *.egg-info beside the sources.
mkdir -p "$work/pkg" && cp -r "$src/python/pyproject.toml" "$src/python/README.md" "$src/python/src" "$work/pkg/"
"$work/venv/bin/pip" install -q --no-build-isolation --no-index "$work/pkg"
cd "$work"  # not the source tree: the installed copy must be the one imported
# Under sanitizers the test sets SH_TEST_PRELOAD (the ASan runtime).
env ${SH_TEST_PRELOAD:+LD_PRELOAD=$SH_TEST_PRELOAD} SMASH_LIBRARY="$lib" "$work/venv/bin/python" - <<PY
import smash, os
assert os.path.realpath(smash.__file__).startswith(os.path.realpath("$work/venv")), smash.__file__
v = smash.version()
assert v.count(".") == 2, v
print("installed smash", v, "from", smash.__file__)
PY
