#!/usr/bin/env bash
# installed_runtime_test.sh BUILD_DIR SOURCE_DIR WORK_DIR ARTIFACTS PYTHON CC CMAKE
# The runtime as a user gets it from `cmake --install BUILD --prefix PREFIX`:
# libsmash.so with its versioned SONAME, smash.pc, Sh::smash. C hosts built
# with the exact lines of docs/c-host.md (pkg-config; CMake's
# find_package(Sh)) render; `pip install ./python` finds the runtime through
# pkg-config and the installed package renders with no SMASH_* variable.
set -u
build=$(realpath "$1") src=$(realpath "$2") work=$3 artifacts=$4 python=$5 cc=$6 cmake=$7
rm -rf "$work" && mkdir -p "$work" && work=$(realpath "$work")
source "$src/tests/lib/cli_checks.sh"
prefix=$work/prefix
version=$(cat "$src/VERSION")
abi=$(sed -n 's/^#define SMASH_ABI_VERSION \([0-9]*\)$/\1/p' "$src/libsmash/include/smash/smash.h")

check "cmake --install" "$cmake" --install "$build" --prefix "$prefix"
check "libsmash.so.$version installed" test -f "$prefix/lib/libsmash.so.$version"
check "libsmash.so.$abi -> libsmash.so.$version" test "$(readlink "$prefix/lib/libsmash.so.$abi")" = "libsmash.so.$version"
check "SONAME libsmash.so.$abi" bash -c "readelf -d '$prefix/lib/libsmash.so.$version' | grep -q 'SONAME.*\[libsmash.so.$abi\]'"
check "headers installed" test -f "$prefix/include/smash/smash.h" -a -f "$prefix/include/smash/version.h" \
  -a -f "$prefix/include/smash/scene.h"
export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
check "pkg-config --modversion smash" test "$(pkg-config --modversion smash)" = "$version"

# The scene the hosts render (64x64: the Phong pair on a cube).
cat >"$work/scene.json" <<JSON
{"artifact": "$artifacts/phong.smb",
 "attributes": {"modelview": [{"translate": [0, 0, -4]}, {"rotate": {"axis": [1, 1, 0], "degrees": 35}}],
                "perspective": {"perspective": {"fovy": 45, "near": 0.5, "far": 10}},
                "light_position": [3, 3, 0], "light_color": [18, 18, 18], "phong_exp": 32},
 "textures": {"phong_kd": {"constant": [0.8, 0.3, 0.2]}, "phong_ks": {"constant": [0.5, 0.5, 0.5]}},
 "geometry": [{"cube": {}}], "resolution": [64, 64], "cull": "back"}
JSON

# docs/c-host.md, "With pkg-config": the exact lines.
cd "$work"
check "compile render_scene.c with pkg-config" bash -c "$cc -std=c11 -O2 -o render_scene '$src/examples/hosts/c/render_scene.c' \
  \$(pkg-config --cflags --libs smash) -Wl,-rpath,\$(pkg-config --variable=libdir smash)"
check "compile render_phong.c with pkg-config" bash -c "$cc -std=c11 -O2 -ffp-contract=off -o render_phong \
  '$src/examples/hosts/c/render_phong.c' \$(pkg-config --cflags --libs smash) -lm -Wl,-rpath,\$(pkg-config --variable=libdir smash)"
check "the host links the installed libsmash.so.$abi" bash -c "ldd ./render_scene | grep -q '$prefix/lib/libsmash.so.$abi'"
check "render_scene renders" ./render_scene "$work/scene.json" "$work/c.png"
check "render_phong renders" ./render_phong "$artifacts/phong.smb" "$artifacts/phong.json" "$work/phong.png" 64 2

# docs/c-host.md, "With CMake": find_package(Sh) gives Sh::smash.
mkdir -p "$work/cmake-host"
cat >"$work/cmake-host/CMakeLists.txt" <<EOF2
cmake_minimum_required(VERSION 3.25)
project(smash_c_host LANGUAGES C)
find_package(Sh $version REQUIRED)
add_executable(render_scene $src/examples/hosts/c/render_scene.c)
target_link_libraries(render_scene PRIVATE Sh::smash)
EOF2
check "configure a CMake host against the prefix" "$cmake" -S "$work/cmake-host" -B "$work/cmake-host/build" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_C_COMPILER="$cc"
check "build it" "$cmake" --build "$work/cmake-host/build"
check "it renders the same image" bash -c "'$work/cmake-host/build/render_scene' '$work/scene.json' '$work/cmake.png' &&
  cmp '$work/c.png' '$work/cmake.png'"

# pip install through pkg-config (no --config-settings): the wheel carries the prefix's library.
check "fresh venv" "$python" -m venv --without-pip --system-site-packages "$work/venv"  # pip: the system's
check "pip install ./python (runtime from pkg-config)" "$work/venv/bin/python" -m pip install -q --no-build-isolation --no-index \
  "$src/python"
check "the wheel carries the prefix's library" bash -c "cmp '$prefix/lib/libsmash.so.$version' \
  $work/venv/lib/python3*/site-packages/smash/_runtime/libsmash.so*"
check "import smash renders the same image, no SMASH_* variable" env -u PKG_CONFIG_PATH -u SMASH_LIBRARY -u PYTHONPATH \
  ${SH_TEST_PRELOAD:+LD_PRELOAD=$SH_TEST_PRELOAD} "$work/venv/bin/python" -c "
import smash, sys
with smash.Context() as ctx:
    ctx.render_scene_to_file('$work/scene.json', '$work/python.png')
print(smash.library_path())"
check "Python's image is the C host's" cmp "$work/c.png" "$work/python.png"

summary "installed runtime"
