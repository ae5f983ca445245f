#!/usr/bin/env bash
# cmake_project_test.sh BUILD_DIR SOURCE_DIR WORK_DIR [CMAKE]
# Installs the project from BUILD_DIR into a fresh prefix, configures and
# builds examples/cmake-project against it (find_package(Sh),
# sh_add_shaders), checks the artifacts with the installed shc, and runs
# the installed `shc build` (libsh found relative to the installed shc).
set -u
build=$(realpath "$1") src=$(realpath "$2") work=$3 cmake=${4:-cmake}
rm -rf "$work" && mkdir -p "$work" && work=$(realpath "$work")
source "$src/tests/lib/cli_checks.sh"
prefix=$work/prefix
export SHC_CACHE_DIR=$work/cache

check "cmake --install" "$cmake" --install "$build" --prefix "$prefix"
check "installed ShConfig.cmake" test -f "$prefix/lib/cmake/Sh/ShConfig.cmake"
check "installed ShShaders.cmake" test -f "$prefix/lib/cmake/Sh/ShShaders.cmake"
check "installed headers" test -f "$prefix/include/sh/sh.h" -a -f "$prefix/include/sh/stub.h" -a -f "$prefix/include/formats/isa.def"
check "installed libraries" test -f "$prefix/lib/libsh.a" -a -f "$prefix/lib/libsh_stub.a" -a -f "$prefix/lib/libformats.a"
check "installed shc" test -x "$prefix/bin/shc"

check "configure the example against the prefix" "$cmake" -S "$src/examples/cmake-project" -B "$work/example" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$(grep '^CMAKE_CXX_COMPILER:' "$build/CMakeCache.txt" | cut -d= -f2)"
check "build the example" "$cmake" --build "$work/example"
art=$work/example/artifacts
check "phong.smb written" test -s "$art/phong.smb"
check "phong.json written" test -s "$art/phong.json"
check "installed shc validates it" bash -c "'$prefix/bin/shc' validate '$art/phong.smb' | grep -q 'manifest .* matches'"
check "installed shc info reads it" bash -c "'$prefix/bin/shc' info '$art/phong.json' | grep -q light_position"
check "a second build does nothing" bash -c "! '$cmake' --build '$work/example' | grep -q Generating"

# The installed shc build: same source, same parameter, same bytes.
check "installed shc build" "$prefix/bin/shc" build "$src/examples/cmake-project/shaders.cpp" -o "$work/shc-out" -p exp=64 -v
cp "$work/err.txt" "$work/build.err"
check "installed shc build uses the install" grep -q "libsh from the install at $prefix" "$work/build.err"
check "installed shc build writes what sh_add_shaders wrote" cmp "$work/shc-out/phong.smb" "$art/phong.smb"

summary "cmake project"
