#!/usr/bin/env bash
# shc_build_test.sh SHC SOURCE_DIR WORK_DIR IMAGE_BITS_EQUAL
# shc build end to end (docs/shc-build.md): C++ shader sources in, valid
# artifacts out; parameters, the generator cache, the optimization level,
# the user's compiler diagnostics, definition errors, bad input, and no
# partial artifacts.
set -u
shc=$(realpath "$1") src=$(realpath "$2") work=$3 bits_equal=$(realpath "$4")
mkdir -p "$work" && work=$(realpath "$work")
rm -rf "$work" && mkdir -p "$work"
source "$src/tests/lib/cli_checks.sh"
inputs=$src/tests/cli/build_inputs
export SHC_CACHE_DIR=$work/cache
export SMASH_NATIVE_CACHE=$work/native-cache
# Every build here is --no-native: native code (two compiler runs per
# program, about 8 s of compiler time per build of good.cpp) is
# shc_native_test.sh's subject, and this test's artifacts would pay for it
# in each of ./test.sh's builds.

no_partial() {  # no_partial DIR: no temporary or staged file left
  ! find "$1" \( -name '*.tmp*' -o -name '*.staged*' \) | grep -q .
}

check "build --help" bash -c "'$shc' build --help | grep -q -- --keep-generator"

# A good file with two modules and parameters. The sources are given as
# relative paths, from their directory, as a user would.
cd "$inputs"
check "build good.cpp" "$shc" build --no-native good.cpp -o "$work/out" -v
cp "$work/err.txt" "$work/first.err"
check "the first build compiled the generator" grep -q "compiling the generator" "$work/first.err"
cxx=$(grep -m1 '^+ ' "$work/first.err" | awk '{print $2}')  # the compiler shc runs (-v)
check "one line per artifact" bash -c "'$shc' build good.cpp -o '$work/out' | grep -c '^wrote ' | grep -x 2"
for m in phong flat; do
  check "$m.smb written" test -s "$work/out/$m.smb"
  check "$m.json written" test -s "$work/out/$m.json"
  check "$m validates with its manifest" bash -c "'$shc' validate '$work/out/$m.smb' | grep -q 'manifest .* matches'"
done
check "info reads the manifest" bash -c "'$shc' info '$work/out/phong.json' | grep -q light_position"

# The cache: nothing changed, the compiler is not invoked.
"$shc" build --no-native good.cpp -o "$work/out2" -v >"$work/cached.out" 2>"$work/cached.err"
check "second build succeeds" test -s "$work/out2/phong.smb"
check "second build: generator up to date (cached)" grep -q "generator up to date (cached)" "$work/cached.err"
check "second build: the compiler is not invoked" bash -c "! grep -q -- ' -c good.cpp' '$work/cached.err'"
check "same sources, same artifact" cmp "$work/out/phong.smb" "$work/out2/phong.smb"

# Parameters change the program.
check "-p exp=64" "$shc" build --no-native good.cpp -o "$work/exp64" -p exp=64
check "-p exp=64 changes phong.smb" bash -c "! cmp -s '$work/out/phong.smb' '$work/exp64/phong.smb'"
check "options before the files" "$shc" build --no-native -p exp=64 -I "$inputs" good.cpp -o "$work/exp64b"
check "options before the files: the same program" cmp "$work/exp64/phong.smb" "$work/exp64b/phong.smb"
check "-p exp=64 leaves flat.smb as it was" cmp "$work/out/flat.smb" "$work/exp64/flat.smb"
check "-p exp=64 validates" "$shc" validate "$work/exp64/phong.smb"
check "bool and int parameters" "$shc" build --no-native good.cpp -o "$work/red" -p red=true -p steps=3 --only flat
check "--only builds one module" bash -c "test -s '$work/red/flat.smb' && test ! -e '$work/red/phong.smb'"
check "bool/int change flat.smb" bash -c "! cmp -s '$work/out/flat.smb' '$work/red/flat.smb'"
fails_with "unknown -p name" "-p bogus: no module declares a parameter 'bogus'.*exp \(double\)" \
  "$shc" build --no-native good.cpp -o "$work/bogus" -p bogus=1
check "unknown -p: nothing written" bash -c "! ls '$work/bogus'/*.smb 2>/dev/null | grep -q ."
fails_with "malformed value" "-p exp=abc: parameter 'exp' \(declared at good.cpp:[0-9]+\) wants a finite number" \
  "$shc" build --no-native good.cpp -o "$work/bad" -p exp=abc
fails_with "wrong type" "-p steps=1.5: .* wants an integer" "$shc" build --no-native good.cpp -o "$work/bad" -p steps=1.5
fails_with "-p without =" "NAME=VALUE" "$shc" build --no-native good.cpp -o "$work/bad" -p exp
check "bad values: nothing written" bash -c "! ls '$work/bad'/* 2>/dev/null | grep -q ."

# -O0 and -O1. redundant.cpp is full of work the optimizer removes: -O0
# must keep it (a longer program), and both must render the same pixels,
# bit for bit, in every precision mode but fast (redundant.json, 64x64,
# float EXR): fast's MAD is fused, so the optimizer's fusing of a MUL into
# its ADD changes fast's bits, which is what fast trades for speed (SPEC 7.9).
check "build --help documents -O" bash -c "'$shc' build --help | grep -q -- '-O0 compiles without it'"
check "-O0" "$shc" build --no-native redundant.cpp -o "$work/o0" -O0 -v
cp "$work/err.txt" "$work/o0.err"
check "-O0: the generator is run with -O0" grep -q -- "generator -o $work/o0 -O0 --provenance " "$work/o0.err"
check "-O 1" "$shc" build --no-native redundant.cpp -o "$work/o1" -O 1 -v
cp "$work/err.txt" "$work/o1.err"
check "-O1 runs the generator -O0 compiled (the level is not in its key)" grep -q "up to date (cached)" "$work/o1.err"
check "the default is -O1" "$shc" build --no-native redundant.cpp -o "$work/odefault"
check "the default: the same program as -O1" cmp "$work/o1/redundant.smb" "$work/odefault/redundant.smb"
check "-O0 validates" "$shc" validate "$work/o0/redundant.smb"
count_instructions() { "$shc" dis "$1" | grep -cE '^ +[A-Z][A-Z0-9]*(\.[A-Za-z0-9]+)* '; }
n0=$(count_instructions "$work/o0/redundant.smb") n1=$(count_instructions "$work/o1/redundant.smb")
check "-O0 keeps the redundant work ($n0 instructions against $n1)" test "$n0" -gt "$((n1 + 10))"
check "-O0 keeps POW x, 1 (and -O1 must too)" bash -c \
  "test \$('$shc' dis '$work/o1/redundant.smb' | grep -c '^ *POW') -eq \$('$shc' dis '$work/o0/redundant.smb' | grep -c '^ *POW')"
for level in o0 o1; do cp "$inputs/redundant.json" "$work/$level/"; done
for mode in reference accurate half; do
  for level in o0 o1; do
    check "render $level $mode" "$shc" render "$work/$level/redundant.json" --precision $mode \
      -o "$work/$level/$mode.exr" --quiet
  done
  check "-O0 and -O1: the same image in $mode" "$bits_equal" "$work/o0/$mode.exr" "$work/o1/$mode.exr"
done
check "the checker sees a difference" bash -c "! '$bits_equal' '$work/o1/accurate.exr' '$work/o1/half.exr'"
for bad in 2 foo -1; do
  fails_with "-O$bad is refused" "^shc build: -O$bad: unknown optimization level '$bad'; the levels are 0 \(optimizer off\) and 1 .*give -O0 or -O1" \
    "$shc" build --no-native redundant.cpp -o "$work/obad" "-O$bad"
done
check "a bad level: nothing compiled or written" test ! -e "$work/obad/redundant.smb"

# The generator itself: --help lists modules and parameters with their
# defaults and descriptions, --list the modules.
check "--keep-generator" "$shc" build --no-native good.cpp -o "$work/kept" --keep-generator
check "kept generator --help lists parameters" bash -c \
  "'$work/kept/good-generator' --help | grep -- '-p exp=32  (double, module phong)  Phong exponent'"
check "kept generator --help lists -O" bash -c "'$work/kept/good-generator' --help | grep -q -- '-O0, -O1'"
check "kept generator --list" bash -c "'$work/kept/good-generator' --list | tr '\n' ' ' | grep -qx 'phong flat '"

# Changing an included header rebuilds the generator; -I reaches the sources.
mkdir -p "$work/inc" "$work/src"
printf '#pragma once\nconstexpr double kDefaultExp = 16.0;\n' >"$work/inc/exp_default.h"
sed -e 's|#include <sh/stub.h>|#include <sh/stub.h>\n#include "exp_default.h"|' \
    -e 's|"exp", 32.0,|"exp", kDefaultExp,|' good.cpp >"$work/src/with_header.cpp"
check "-I DIR" "$shc" build --no-native "$work/src/with_header.cpp" -I "$work/inc" -o "$work/hdr1" -v
check "with_header again" "$shc" build --no-native "$work/src/with_header.cpp" -I "$work/inc" -o "$work/hdr1" -v
cp "$work/err.txt" "$work/hdr.err"
check "with_header: cached" grep -q 'up to date (cached)' "$work/hdr.err"
sleep 1
printf '#pragma once\nconstexpr double kDefaultExp = 8.0;\n' >"$work/inc/exp_default.h"
check "a changed header" "$shc" build --no-native "$work/src/with_header.cpp" -I "$work/inc" -o "$work/hdr2" -v
cp "$work/err.txt" "$work/hdr.err"
check "a changed header recompiles" grep -q 'compiling the generator' "$work/hdr.err"
check "the changed header changes the program" bash -c "test -s '$work/hdr2/phong.smb' && ! cmp -s '$work/hdr1/phong.smb' '$work/hdr2/phong.smb'"

# --target: a target without NOISE; the compiler generates the hash
# texture and the generator writes it as a float PFM beside the artifact.
check "--target without noise" "$shc" build --no-native noise.cpp -o "$work/noise" --target no_noise.json
cp "$work/out.txt" "$work/noise.out"
check "the generated texture is written" bash -c "head -c 3 '$work/noise/marble.sh_noise_hash.pfm' | grep -qx Pf"
check "the report names it" grep -q "marble.sh_noise_hash.pfm" "$work/noise.out"
check "noise artifact validates" "$shc" validate "$work/noise/marble.smb"
check "with the default target: no texture" "$shc" build --no-native noise.cpp -o "$work/noise2"
check "default target: no generated texture" test ! -e "$work/noise2/marble.sh_noise_hash.pfm"

# A C++ error: the compiler's diagnostic reaches the user unchanged,
# pointing into their file, then one line from shc.
fails_with "C++ error passes through" "^syntax_error.cpp:7:[0-9]+: error: " \
  "$shc" build --no-native syntax_error.cpp -o "$work/syntax"
cp "$work/err.txt" "$work/syntax.err"
check "C++ error: shc names the file and exit status" \
  grep -q "shc build: the C++ compiler failed on syntax_error.cpp (exit 1)" "$work/syntax.err"
check "C++ error: the diagnostic is the compiler's, unchanged" \
  bash -c "'$cxx' -std=c++20 -fsyntax-only -I'$src/libsh/include' -I'$src/formats/include' -I'$src/stubs/include' syntax_error.cpp 2>&1 | diff - <(grep -v '^shc build:' '$work/syntax.err')"
check "C++ error: no artifact" bash -c "! ls '$work/syntax'/* 2>/dev/null | grep -q ."
check "C++ error: no generator cached" bash -c "! ls '$SHC_CACHE_DIR' | grep -q tmp"

# A definition error names the user's file and line; the failing module
# writes nothing, the good one in the same build is still written.
fails_with "definition error names file:line" "^definition_error.cpp:13: error: attribute 'tint' is assigned inside a shader definition" \
  "$shc" build --no-native definition_error.cpp good.cpp -o "$work/deferr"
check "definition error: nothing for that module" test ! -e "$work/deferr/assigns_attribute.smb"
check "definition error: no manifest for it" test ! -e "$work/deferr/assigns_attribute.json"
check "definition error: the good module is written" "$shc" validate "$work/deferr/phong.smb"

# Bad input around the build.
touch "$work/afile"
fails_with "unwritable -o" "cannot create the output directory '$work/afile/sub'" \
  "$shc" build --no-native good.cpp -o "$work/afile/sub"
fails_with "-o names a file" "is not a directory" "$shc" build --no-native good.cpp -o "$work/afile"
fails_with "missing source" "good_missing.cpp" "$shc" build --no-native good_missing.cpp -o "$work/x"
fails_with "the generator refuses a missing -o" "no output directory" "$work/kept/good-generator"
fails_with "the generator: unknown --only" "--only nosuch: no such module \(the modules are: phong, flat\)" \
  "$work/kept/good-generator" -o "$work/x" --only nosuch
fails_with "the generator refuses -O2 too" "-O2: unknown optimization level '2'" \
  "$work/kept/good-generator" -o "$work/x" -O2
fails_with "unreadable target" "--target" "$shc" build --no-native good.cpp -o "$work/x" --target "$inputs/good.cpp"

printf '#include <sh/stub.h>\nint unrelated() { return 1; }\n' >"$work/src/empty.cpp"
fails_with "sources without SH_MODULE" "define no module; define one with SH_MODULE" \
  "$shc" build --no-native "$work/src/empty.cpp" -o "$work/empty"

# A write that fails (file size limit) leaves nothing of the module: no
# partial artifact and no temporary file; the earlier artifact stays.
mkdir -p "$work/limited"
fails_with "a write past the file size limit" "file-write" \
  bash -c "ulimit -f 1; exec '$shc' build good.cpp -o '$work/limited'"
check "limited: no phong artifact" bash -c "test ! -e '$work/limited/phong.smb' && test ! -e '$work/limited/phong.json'"
check "no temporary files anywhere" bash -c "! find '$work' -path '$SHC_CACHE_DIR' -prune -o \( -name '*.tmp*' -o -name '*.staged*' \) -print | grep -q ."

summary "shc build"
