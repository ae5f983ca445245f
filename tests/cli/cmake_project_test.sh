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
export SMASH_NATIVE_CACHE=$work/native-cache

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
# sh_add_shaders compiled the artifact's native code with the installed shc
# (NATIVE defaults to ON): the installed shc finds it up to date.
check "sh_add_shaders wrote native code" bash -c "ls '$SMASH_NATIVE_CACHE'/*.so | grep -q ."
check "the native code is phong's" bash -c "'$prefix/bin/shc' native '$art/phong.smb' -v 2>&1 | grep -q 'up to date'"

# The installed shc build: same source, same parameter, same bytes.
check "installed shc build" "$prefix/bin/shc" build "$src/examples/cmake-project/shaders.cpp" -o "$work/shc-out" -p exp=64 -v
cp "$work/err.txt" "$work/build.err"
check "installed shc build uses the install" grep -q "libsh from the install at $prefix" "$work/build.err"
check "installed shc build writes what sh_add_shaders wrote" cmp "$work/shc-out/phong.smb" "$art/phong.smb"

# Provenance (formats/manifest.h): each manifest says how its artifact was
# built, and shc info shows it; the hash is sha256sum's, not the toolchain's.
version=$(cat "$src/VERSION")
source_sha=$(sha256sum "$src/examples/cmake-project/shaders.cpp" | cut -d' ' -f1)
"$prefix/bin/shc" info "$work/shc-out/phong.smb" >"$work/info.txt" 2>&1
for line in "source     $src/examples/cmake-project/shaders.cpp  sha256 $source_sha" "params     exp=64" \
            "target     (the default target)" "options    -O1" "built by   libsh $version, shc build $version, GNU "; do
  check "shc info shows: $line" grep -qF -- "$line" "$work/info.txt"
done
check "shc info shows the compile options" grep -q "^compiled   .*-std=c++20.*-I$prefix/include" "$work/info.txt"
check "the manifest with provenance still pairs" "$prefix/bin/shc" validate "$work/shc-out/phong.smb"
"$prefix/bin/shc" info "$art/phong.json" >"$work/info-cmake.txt" 2>&1
check "sh_add_shaders' manifest: the module's source" \
  grep -qF "sha256 $source_sha" "$work/info-cmake.txt"
check "sh_add_shaders' manifest: its parameter" grep -qF "params     exp=64" "$work/info-cmake.txt"
sed "s/$source_sha/not-a-hash/" "$work/shc-out/phong.json" >"$work/tampered.json"
fails_with "a malformed provenance is refused, by JSON path" "/provenance/sources/0/sha256 is .not-a-hash.; expected 64" \
  "$prefix/bin/shc" info "$work/tampered.json"

# sh_add_shaders OPTIMIZE: OFF gives the -O0 program; turning it ON again
# reruns the generator, whose sources did not change (the Makefile
# generator this uses sees the new command line); a value that is not a
# boolean stops the configure step with a message that says what to give.
check "installed shc build -O0" "$prefix/bin/shc" build "$src/examples/cmake-project/shaders.cpp" -o "$work/shc-o0" \
  -p exp=64 -O0
mkdir -p "$work/opt-project"
cat >"$work/opt-project/CMakeLists.txt" <<EOF
cmake_minimum_required(VERSION 3.25)
project(sh_optimize_check LANGUAGES CXX)
find_package(Sh 0.1 REQUIRED)
sh_add_shaders(TARGET shaders SOURCES $src/examples/cmake-project/shaders.cpp
               OUTPUT_DIR \${CMAKE_CURRENT_BINARY_DIR}/artifacts PARAMS exp=64 MODULES phong
               OPTIMIZE \${OPT})
EOF
cxx=$(grep '^CMAKE_CXX_COMPILER:' "$build/CMakeCache.txt" | cut -d= -f2)
opt() {  # opt BUILD VALUE: configure the project into BUILD with OPTIMIZE VALUE
  "$cmake" -S "$work/opt-project" -B "$1" -DCMAKE_PREFIX_PATH="$prefix" -DOPT="$2" -DCMAKE_CXX_COMPILER="$cxx"
}
refused() {  # refused VALUE PATTERN: configuring with OPTIMIZE VALUE fails, saying PATTERN
  # (CMake wraps a message's lines: matched as one line)
  ! opt "$work/opt-bad" "$1" && tr -s ' \n' '  ' <"$work/err.txt" | grep -q -- "$2"
}
check "configure with OPTIMIZE OFF" opt "$work/opt-build" OFF
check "build with OPTIMIZE OFF" "$cmake" --build "$work/opt-build"
check "OPTIMIZE OFF writes what shc build -O0 writes" cmp "$work/opt-build/artifacts/phong.smb" "$work/shc-o0/phong.smb"
check "OPTIMIZE OFF: not the optimized program" bash -c "! cmp -s '$work/opt-build/artifacts/phong.smb' '$art/phong.smb'"
check "configure with OPTIMIZE ON" opt "$work/opt-build" ON
"$cmake" --build "$work/opt-build" >"$work/opt-rebuild.txt" 2>&1
check "OPTIMIZE OFF -> ON reruns the generator" grep -q Generating "$work/opt-rebuild.txt"
check "OPTIMIZE ON writes the optimized program" cmp "$work/opt-build/artifacts/phong.smb" "$art/phong.smb"
check "then nothing to do" bash -c "! '$cmake' --build '$work/opt-build' | grep -q Generating"
for bad in fast 2; do
  check "OPTIMIZE $bad is refused" refused "$bad" \
    "sh_add_shaders(TARGET shaders): OPTIMIZE '$bad' is not a boolean; give OPTIMIZE ON (the default, the optimizer runs) or OPTIMIZE OFF (-O0)"
done
check "OPTIMIZE without a value is refused" refused "" "OPTIMIZE needs a value"

summary "cmake project"
