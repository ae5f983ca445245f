#!/usr/bin/env bash
# shc_cli_test.sh SHC SOURCE_DIR WORK_DIR PYTHON MANIFEST_TEST
# Runs shc as a user would and checks exit codes, outputs and messages.
set -u
shc=$1 src=$2 work=$3 python=$4 manifest_test=$5
rm -rf "$work" && mkdir -p "$work"
source "$src/tests/lib/cli_checks.sh"

check "help lists the subcommands" bash -c "'$shc' --help | grep -q asm && '$shc' --help | grep -q validate"
for sub in asm dis validate info trace; do
  check "$sub --help" "$shc" "$sub" --help
done
check "version" bash -c "'$shc' --version | grep -q '^shc [0-9]'"
fails_with "no subcommand" "subcommand" "$shc"
fails_with "trace without a pixel or vertex" "give --pixel X,Y or --vertex N" "$shc" trace scene.json

for name in phong julia; do
  check "asm $name" "$shc" asm "$src/examples/asm/$name.sasm" -o "$work/$name.smb"
  check "asm wrote the manifest" test -s "$work/$name.json"
  check "validate $name with its manifest" bash -c "'$shc' validate '$work/$name.smb' | grep -q 'manifest .* matches'"
  check "dis $name is the source text" bash -c "'$shc' dis '$work/$name.smb' | cmp - '$src/examples/asm/$name.sasm'"
  check "info $name" bash -c "'$shc' info '$work/$name.json' | grep -q 'level 1 (fragment)'"
done
check "info reads an .smb" bash -c "'$shc' info '$work/phong.smb' | grep -q phong_kd"

cp "$work/phong.smb" "$work/corrupt.smb"
printf '\x55' | dd of="$work/corrupt.smb" bs=1 seek=200 conv=notrunc 2>/dev/null
fails_with "corrupted byte: offset and rule" "corrupt.smb: byte 0x[0-9a-f]+ .*\[section-checksum\]" \
  "$shc" validate "$work/corrupt.smb"
head -c 100 "$work/phong.smb" >"$work/short.smb"
fails_with "truncated file" "short.smb: byte 0x[0-9a-f]+.*\[(truncated|header-size|section-overrun)\]" \
  "$shc" validate "$work/short.smb"
fails_with "not an artifact" "\[bad-magic\]" "$shc" validate "$src/examples/asm/phong.sasm"
fails_with "manifest of another artifact" "\[manifest-hash-mismatch\]" \
  "$shc" validate "$work/phong.smb" --manifest "$work/julia.json"

# Manifests that lie (issue 23): the right SHA-256, another content. Each
# edited field is named; shc info refuses to print it beside its artifact.
for edit in "attributes 0 name" "textures 0 unit" "artifact bytes" "capabilities"; do
  cp "$work/phong.smb" "$work/lie.smb"
  "$python" - "$work/phong.json" "$work/lie.json" $edit <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
path = sys.argv[3:]
if path == ["capabilities"]:
    m["capabilities"].append("noise")
else:
    node = m
    for k in path[:-1]:
        node = node[int(k)] if k.isdigit() else node[k]
    last = path[-1]
    node[last] = node[last] + 7 if isinstance(node[last], int) else node[last] + "x"
json.dump(m, open(sys.argv[2], "w"), indent=2)
PY
  pointer="/$(echo "$edit" | tr ' ' '/')"
  fails_with "validate: a lying manifest ($pointer)" "lie.json: $pointer .*\[manifest-field-mismatch\]" "$shc" validate "$work/lie.smb"
  fails_with "info: a lying manifest ($pointer)" "lie.json: $pointer .*\[manifest-field-mismatch\]" "$shc" info "$work/lie.json"
done

# Names that are not text (issue 23, SPEC section 2): refused by the reader
# (and so by shc asm) with the rule; a manifest read alone is printed with
# its control characters escaped.
fails_with "asm: an ESC in a name" "attribute name is not printable text: byte 5 is the control character U\+001B.*\[string-text\]" \
  "$shc" asm "$src/tests/error/string-text-control.sasm" -o "$work/esc.smb"
fails_with "asm: a name that is not UTF-8" "texture name is not printable text: byte 3 \(0xe9\).*\[string-text\]" \
  "$shc" asm "$src/tests/error/string-text-not-utf8.sasm" -o "$work/latin1.smb"
mkdir -p "$work/alone"
sed 's|"light_color"|"light\\u001b[31m\\u0007color"|' "$work/phong.json" >"$work/alone/esc.json"
check "info escapes control characters" bash -c "'$shc' info '$work/alone/esc.json' >'$work/info.txt' &&
  grep -qF 'light\\x1b[31m\\x07color' '$work/info.txt' && ! grep -q \$'\\x1b' '$work/info.txt' && ! grep -q \$'\\x07' '$work/info.txt'"

# Files that are not files (issue 23): refused at once (timeout turns a hang
# into a failure).
# (In a folder of their own, removed after: later checks read every file of $work.)
fifos="$work/fifos"
mkdir -p "$fifos" && mkfifo "$fifos/fifo.smb" "$fifos/fifo.sasm" "$fifos/fifoman.json"
cp "$work/phong.smb" "$fifos/fifoman.smb"
fails_with "validate a FIFO" "fifo.smb: is a FIFO .*\[file-not-regular\]" timeout 20 "$shc" validate "$fifos/fifo.smb"
fails_with "asm a FIFO" "fifo.sasm: is a FIFO .*\[file-not-regular\]" timeout 20 "$shc" asm "$fifos/fifo.sasm" -o "$fifos/f.smb"
fails_with "validate /dev/zero" "/dev/zero: is a character device.*\[file-not-regular\]" timeout 20 "$shc" validate /dev/zero
fails_with "validate with a FIFO manifest" "fifoman.json: is a FIFO .*\[file-not-regular\]" timeout 20 "$shc" validate "$fifos/fifoman.smb"
rm -rf "$fifos"

printf '.smash 1.0\n.host temps 0\n  ADD r0, r1\n' >"$work/bad.sasm"
fails_with "asm error names file:line:col" "bad.sasm:3:[0-9]+: .*\[asm-syntax\]" \
  "$shc" asm "$work/bad.sasm" -o "$work/bad.smb"
check "a failed asm leaves no artifact" test ! -e "$work/bad.smb"
printf '.smash 1.0\n.level 0 temps 1\n.output "p" point f32x4\n  MOV o0, r5\n' >"$work/invalid.sasm"
fails_with "asm refuses an invalid module" "\[register-bound\]" "$shc" asm "$work/invalid.sasm" -o "$work/invalid.smb"
check "an invalid module leaves no artifact" test ! -e "$work/invalid.smb"
fails_with "unwritable output" "\[file-write\]" "$shc" asm "$src/examples/asm/phong.sasm" -o "$work/no/such/dir/x.smb"

# Nothing lost: with the file size limited below the artifact's size, the
# write fails, the good artifact written before stays intact, and no
# temporary file is left behind.
check "a good artifact first" "$shc" asm "$src/examples/asm/phong.sasm" -o "$work/keep.smb"
cp "$work/keep.smb" "$work/keep.before"
fails_with "a write past the file size limit" "\[file-write\]" \
  bash -c "ulimit -f 1; exec '$shc' asm '$src/examples/asm/phong.sasm' -o '$work/keep.smb'"
check "the earlier artifact is unchanged" cmp "$work/keep.smb" "$work/keep.before"
check "no temporary file is left" bash -c "! ls '$work'/keep.smb.tmp* 2>/dev/null | grep -q ."

# shc asm writes the .smb and its .json as one step: both are staged whole
# before either replaces its old version, so a manifest that cannot be
# written leaves the old pair as it was, and no temporary file behind.
no_temporaries() { ! find "$work" \( -name '*.tmp*' -o -name '*.staged*' \) | grep -q .; }
check "asm writes a pair" "$shc" asm "$src/examples/asm/phong.sasm" -o "$work/pair.smb"
check "the pair validates" bash -c "'$shc' validate '$work/pair.smb' | grep -q 'manifest .*pair.json matches'"
cp "$work/pair.smb" "$work/pair.smb.before"
cp "$work/pair.json" "$work/pair.json.before"
rm "$work/pair.json" && mkdir "$work/pair.json"
fails_with "asm where the manifest is a directory" "pair.json: is a directory; .*nothing was written.*\[file-write\]" \
  "$shc" asm "$src/examples/asm/julia.sasm" -o "$work/pair.smb"
check "the old .smb is unchanged" cmp "$work/pair.smb" "$work/pair.smb.before"
check "no temporary file is left (manifest a directory)" no_temporaries
rmdir "$work/pair.json" && cp "$work/pair.json.before" "$work/pair.json"
fails_with "asm with a manifest in a missing directory" "no/such/dir/pair.json: cannot create a file here.*\[file-write\]" \
  "$shc" asm "$src/examples/asm/julia.sasm" -o "$work/pair.smb" --manifest "$work/no/such/dir/pair.json"
check "the old .smb is unchanged again" cmp "$work/pair.smb" "$work/pair.smb.before"
check "the old pair still validates" bash -c "'$shc' validate '$work/pair.smb' | grep -q 'manifest .*pair.json matches'"
check "no temporary file is left (manifest unwritable)" no_temporaries
if [ "$(id -u)" != 0 ]; then  # root writes into a read-only directory anyway
  mkdir -p "$work/ro" && chmod 555 "$work/ro"
  fails_with "asm with a manifest in a read-only directory" "ro/pair.json: cannot create a file here.*\[file-write\]" \
    "$shc" asm "$src/examples/asm/julia.sasm" -o "$work/pair.smb" --manifest "$work/ro/pair.json"
  check "the old .smb is unchanged (read-only directory)" cmp "$work/pair.smb" "$work/pair.smb.before"
  chmod 755 "$work/ro"
fi
fails_with "asm with the manifest over the artifact" "is to be written twice.*\[file-write\]" \
  "$shc" asm "$src/examples/asm/julia.sasm" -o "$work/pair.smb" --manifest "$work/pair.smb"
check "the old .smb is unchanged (one path twice)" cmp "$work/pair.smb" "$work/pair.smb.before"
check "asm replaces the pair" "$shc" asm "$src/examples/asm/julia.sasm" -o "$work/pair.smb"
check "the new .smb replaced the old" bash -c "! cmp -s '$work/pair.smb' '$work/pair.smb.before'"
check "the new pair validates" bash -c "'$shc' validate '$work/pair.smb' | grep -q 'manifest .*pair.json matches'"
check "no temporary file is left (pair replaced)" no_temporaries

# Every manifest the project writes validates against the published schema.
mkdir -p "$work/manifests"
check "manifest_test writes its manifests" env SH_MANIFEST_OUT_DIR="$work/manifests" "$manifest_test"
check "manifests match formats/manifest.schema.json" "$python" "$src/tests/formats/check_manifests.py" \
  "$src/formats/manifest.schema.json" "$work" "$src/tests/golden"

# --limit changes the reader's limits (docs/limits.md).
"$shc" asm "$src/examples/asm/julia.sasm" -o "$work/limits.smb" >/dev/null
fails_with "--limit below the program's size" "instruction count is [0-9]+; the limit is 5 .*\[limit-exceeded\]" \
  "$shc" validate "$work/limits.smb" --limit max_instructions=5
check "--limit above it" "$shc" validate "$work/limits.smb" --limit max_instructions=500 --limit max_file_bytes=100000
fails_with "--limit file size" "limit" "$shc" info "$work/limits.smb" --limit max_file_bytes=16
fails_with "--limit unknown name" "unknown limit 'bogus'; the limits are max_file_bytes" \
  "$shc" dis "$work/limits.smb" --limit bogus=1
fails_with "--limit bad value" "must be a whole number" "$shc" validate "$work/limits.smb" --limit max_temps=x
sed 's|"artifact": "../../out/julia.smb"|"artifact": "limits.smb"|' "$src/examples/scenes/julia.json" > "$work/limits.json"
fails_with "render --limit" "/artifact: .*the limit is 5 .*\[limit-exceeded\]" \
  "$shc" render "$work/limits.json" -o "$work/limits.png" --size 8x8 --limit max_instructions=5
check "render --limit above the program" "$shc" render "$work/limits.json" -o "$work/limits.png" --size 8x8 \
  --limit max_instructions=500 --quiet

summary
