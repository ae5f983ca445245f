#!/usr/bin/env bash
# shc_native_test.sh SHC SOURCE_DIR WORK_DIR IMAGE_BITS_EQUAL
# Native code end to end (docs/native.md): shc build writes each artifact's
# native code into the per-user cache, shc native does it for assembled
# artifacts, and every example scene renders the same bits with the native
# engine as with the interpreter, at one thread and at two; the engine that
# ran is reported; native code beside an artifact is never used.
set -u
shc=$(realpath "$1") src=$(realpath "$2") work=$3 bits_equal=$(realpath "$4")
rm -rf "$work" && mkdir -p "$work" && work=$(realpath "$work")
source "$src/tests/lib/cli_checks.sh"
export SHC_CACHE_DIR=$work/shc-cache
export SMASH_NATIVE_CACHE=$work/native-cache


# The Figure 1 artifacts, where the scenes' relative paths find them
# (scenes copied to $work/s/f/g/ read ../../../out/shaders/).
mkdir -p "$work/out/shaders" "$work/s/f/g" "$work/asm/x"
check "shc build writes native code" "$shc" build "$src"/examples/shaders/{phong,modular_phong,noise,julia}.cpp \
  -o "$work/out/shaders" --native-isa host
check "the cache folder is private" test "$(stat -c %a "$SMASH_NATIVE_CACHE")" = 700
check "one object per artifact" test "$(ls "$SMASH_NATIVE_CACHE"/*.so | wc -l)" -ge 3
# The precompiled header (one per instruction set built), only its owner
# may write it: it is compiler input (docs/native.md, "Build cost").
check "one precompiled header" test "$(ls "$SMASH_NATIVE_CACHE"/*.pch.h.gch | wc -l)" -eq 1
check "the precompiled header is private" test "$(stat -c %a "$SMASH_NATIVE_CACHE"/*.pch.h.gch)" = 600
# The hand-assembled examples, through shc native.
for name in julia phong; do
  "$shc" asm "$src/examples/asm/$name.sasm" -o "$work/out/$name.smb" >/dev/null
done
check "shc native" "$shc" native "$work/out/julia.smb" "$work/out/phong.smb" --isa host
# The default is this CPU's instruction set: what --isa host built is there.
check "shc native again is up to date" "$shc" native "$work/out/julia.smb" -v
cp "$work/err.txt" "$work/log.txt"
check "up to date means nothing compiled" grep -q "up to date" "$work/log.txt"
check "nothing compiled means no compiler ran" bash -c "! grep -q '^+ ' '$work/log.txt'"
# --isa all adds the instruction set this CPU did not need (the baseline,
# on a CPU with AVX2), for a cache that other CPUs read.
check "shc native --isa all" "$shc" native "$work/out/julia.smb" --isa all
cp "$work/out.txt" "$work/log.txt"
check "--isa all built the other one" grep -q "julia.smb (x86-64" "$work/log.txt"
# -o without a cache folder: compiled without a precompiled header.
check "shc native -o without a cache" env SMASH_NATIVE_CACHE="$work/no-cache" "$shc" native "$work/out/julia.smb" \
  --isa host -o "$work/julia-named.so"
check "the named object is there" test -s "$work/julia-named.so"

scenes=()
for s in phong marble wood julia; do
  cp "$src/examples/scenes/figure1/$s.json" "$work/s/f/g/$s.json"
  scenes+=("$work/s/f/g/$s.json")
done
for s in julia phong; do  # ../../out/NAME.smb from $work/asm/x/
  cp "$src/examples/scenes/$s.json" "$work/asm/x/$s.json"
  scenes+=("$work/asm/x/$s.json")
done
mkdir -p "$work/img"
for scene in "${scenes[@]}"; do
  name=$(basename "$(dirname "$scene")")-$(basename "$scene" .json)
  for threads in 1 2; do
    for engine in interpreter native; do
      check "$name $engine $threads" "$shc" render "$scene" --engine "$engine" --threads "$threads" --size 160x120 \
        --stats -o "$work/img/$name-$engine-$threads.exr"
      cp "$work/out.txt" "$work/log.txt"
      check "$name $engine ran" grep -Eq "engine, level 1 +$engine" "$work/log.txt"
    done
    check "$name: native = interpreter at $threads threads" "$bits_equal" \
      "$work/img/$name-interpreter-$threads.exr" "$work/img/$name-native-$threads.exr"
  done
  check "$name: auto runs native" "$shc" render "$scene" --size 160x120 --stats -o "$work/img/$name-auto.exr"
  cp "$work/out.txt" "$work/log.txt"
  check "$name: auto's engine" grep -Eq "engine, level 1 +native" "$work/log.txt"
done
# Every precision mode of one scene.
for p in reference fast half; do
  for engine in interpreter native; do
    check "julia $p $engine" "$shc" render "$work/s/f/g/julia.json" --engine "$engine" --precision "$p" \
      --size 160x120 -o "$work/img/julia-$p-$engine.exr"
  done
  check "julia $p: native = interpreter" "$bits_equal" "$work/img/julia-$p-interpreter.exr" "$work/img/julia-$p-native.exr"
done

# Native code beside an artifact is never loaded: with an empty cache the
# native engine is refused even though the object lies next to the .smb.
"$shc" native "$work/out/julia.smb" --isa host -o "$work/out/julia.so" >/dev/null
SMASH_NATIVE_CACHE=$work/no-cache fails_with "no cache folder" "no trusted native code.*does not exist" \
  "$shc" render "$work/asm/x/julia.json" --engine native --size 32x32 -o "$work/img/x.png"
mkdir -m 700 "$work/empty-cache"
SMASH_NATIVE_CACHE=$work/empty-cache fails_with "no object in the cache" "no trusted native code.*no native object" \
  "$shc" render "$work/asm/x/julia.json" --engine native --size 32x32 -o "$work/img/x.png"
SMASH_NATIVE_CACHE=$work/empty-cache check "a named object is used" "$shc" render "$work/asm/x/julia.json" \
  --engine native --native-object "$work/out/julia.so" --size 32x32 -o "$work/img/x.png"
fails_with "another program's object" "holds the native code of another program" \
  "$shc" render "$work/asm/x/phong.json" --engine native --native-object "$work/out/julia.so" --size 32x32 \
  -o "$work/img/x.png"
chmod 0777 "$SMASH_NATIVE_CACHE"
fails_with "a cache others may write" "others may write it" \
  "$shc" render "$work/asm/x/julia.json" --engine native --size 32x32 -o "$work/img/x.png"
fails_with "shc native refuses it too" "others may write it" "$shc" native "$work/out/julia.smb"
chmod 0700 "$SMASH_NATIVE_CACHE"
fails_with "a bad --isa" "not an instruction set" "$shc" native "$work/out/julia.smb" --isa arm64
fails_with "-o with two artifacts" "-o names one object" "$shc" native "$work/out/julia.smb" "$work/out/phong.smb" \
  -o "$work/x.so"
check "no work folders left" bash -c "! ls -d '$SMASH_NATIVE_CACHE'/native.tmp.* 2>/dev/null | grep -q ."

summary shc_native
