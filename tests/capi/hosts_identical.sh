#!/usr/bin/env bash
# hosts_identical.sh SHC PHONG_SPHERE RENDER_PHONG_C PYTHON SOURCE_DIR WORK_DIR
#
# Renders the Phong sphere of examples/asm/phong.sasm at 512x512 with the
# three hosts -- the C++ example (sm* API), the C host (C ABI) and the Python
# package (ctypes over the C ABI) -- and requires the three PNGs to be the
# same bytes. The environment gives the Python host SMASH_LIBRARY and
# PYTHONPATH. All three write through OpenImageIO with the same settings,
# so equal pixels give equal files; if they differ, the decoded pixels are
# compared too, to tell an encoder difference from a rendering one.
set -euo pipefail
shc=$1 phong_sphere=$2 render_c=$3 python=$4 src=$5 work=$6
size=512

rm -rf "$work"
mkdir -p "$work"
"$shc" asm "$src/examples/asm/phong.sasm" -o "$work/phong.smb"
test -f "$work/phong.json" || { echo "shc asm wrote no phong.json beside phong.smb" >&2; exit 1; }

"$phong_sphere" "$work/phong.smb" "$work/cpp.png" $size 4
"$render_c" "$work/phong.smb" "$work/phong.json" "$work/c.png" $size 2
"$python" "$src/python/examples/render_phong.py" "$work/phong.smb" "$work/phong.json" "$work/python.png" \
  --size $size --threads 3

status=0
for host in c python; do
  if cmp "$work/cpp.png" "$work/$host.png"; then
    echo "cpp.png and $host.png are the same bytes"
  else
    status=1
    echo "FAIL: cpp.png and $host.png differ" >&2
    "$python" "$src/python/examples/png_pixels.py" "$work/cpp.png" "$work/$host.png" >&2 || true
  fi
done
exit $status
