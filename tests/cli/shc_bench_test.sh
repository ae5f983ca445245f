#!/usr/bin/env bash
# shc_bench_test.sh SHC SOURCE_DIR WORK_DIR PYTHON BITS_EQUAL
# shc bench on the hand-assembled Julia set (a tiny render): the table has
# a row per mode and storage variant, the reference row is exact, half is
# not, and the CSV, JSON and plot are written; bad options fail clearly.
set -u
shc=$1 src=$2 work=$3 python=$4 bits_equal=$5
rm -rf "$work" && mkdir -p "$work"
source "$src/tests/lib/cli_checks.sh"

"$shc" asm "$src/examples/asm/julia.sasm" -o "$work/julia.smb" >/dev/null
sed -e 's|"artifact": "../../out/julia.smb"|"artifact": "julia.smb"|' -e 's|"julia_max_iter": 256|"julia_max_iter": 64|' \
  "$src/examples/scenes/julia.json" > "$work/julia.json"

check "bench runs" "$shc" bench "$work/julia.json" --size 32x32 --runs 1 --csv "$work/t.csv" --json "$work/t.json" \
  --plot "$work/t.png"
cp "$work/out.txt" "$work/table.txt"
check "the table has every mode" bash -c "for m in reference accurate fast half; do grep -q \"^\$m \" '$work/table.txt' || exit 1; done"
check "texture storage variants" grep -q "accurate, textures f16" "$work/table.txt"
check "the reference row is exact" bash -c "grep '^reference ' '$work/table.txt' | grep -q ' inf '"
check "csv: header and 10 rows" bash -c "[ \$(wc -l < '$work/t.csv') -eq 11 ] && head -1 '$work/t.csv' | grep -q '^variant,median_ms'"
check "json: half differs from reference" "$python" -c "
import json, sys
rows = {r['variant']: r for r in json.load(open('$work/t.json'))}
assert rows['reference']['psnr_db'] is None and rows['reference']['speedup'] == 1.0
assert rows['half']['rmse'] > 0, rows['half']
assert rows['accurate']['bytes_per_vertex_packet'] > 0
assert all(r['engines'] == ['interpreter', 'interpreter'] for r in rows.values()), rows
"
check "the header names the engine" grep -q "engine auto (ran: level 0 interpreter, level 1 interpreter)" "$work/table.txt"
check "the plot is a PNG" bash -c "head -c 8 '$work/t.png' | od -An -c | grep -q 'P   N   G'"
check "no temporary files left" bash -c "! ls '$work' | grep -q tmp"

"$shc" bench "$work/julia.json" --modes accurate,turbo --runs 1 >"$work/out.txt" 2>"$work/err.txt"
if [ $? -ne 0 ] && grep -q "'turbo' is not a precision mode" "$work/err.txt"; then passed=$((passed + 1)); else
  failed=$((failed + 1)); echo "FAILED: an unknown mode is refused"; cat "$work/err.txt"; fi
"$shc" bench "$work/julia.json" --size 32by32 >"$work/out.txt" 2>"$work/err.txt"
if [ $? -ne 0 ] && grep -q "expected WIDTHxHEIGHT" "$work/err.txt"; then passed=$((passed + 1)); else
  failed=$((failed + 1)); echo "FAILED: a bad size is refused"; cat "$work/err.txt"; fi
"$shc" bench "$work/julia.json" --engine jit --runs 1 >"$work/out.txt" 2>"$work/err.txt"
if [ $? -ne 0 ] && grep -q -- "--engine 'jit' is not an engine; use auto, interpreter or native" "$work/err.txt"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: an unknown engine is refused"; cat "$work/err.txt"; fi
"$shc" bench "$work/julia.json" --engine native --size 8x8 --runs 1 --no-storage >"$work/out.txt" 2>"$work/err.txt"
if [ $? -ne 0 ] && grep -q "no trusted native code for program .* level 0" "$work/err.txt"; then
  passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: --engine native says it is unavailable"; cat "$work/err.txt"; fi
check "--engine interpreter runs" bash -c "'$shc' bench '$work/julia.json' --engine interpreter --size 16x16 --runs 1 --no-storage --modes accurate | grep -q 'engine interpreter (ran: level 0 interpreter'"
# --compare: another shader of the same picture, against this scene's reference
# (here the same scene under another name: its row equals the accurate row).
check "--compare runs" "$shc" bench "$work/julia.json" --size 16x16 --runs 1 --modes accurate --no-storage \
  --compare "again=$work/julia.json" --json "$work/c.json"
check "--compare: a row per compared scene, the same error as accurate, counts per fragment" "$python" -c "
import json
rows = {r['variant']: r for r in json.load(open('$work/c.json'))}
assert set(rows) == {'reference', 'accurate', 'again'}, rows
assert rows['again']['rmse'] == rows['accurate']['rmse'], rows
assert rows['again']['lookups_per_fragment'] == rows['accurate']['lookups_per_fragment'] > 0, rows
assert rows['again']['instructions_per_fragment'] > 0, rows
"
"$shc" bench "$work/julia.json" --size 16x16 --runs 1 --no-storage --modes accurate --compare "$work/julia.json" \
  >"$work/compare.txt" 2>&1
check "--compare SCENE names the row after the file" grep -q "^julia " "$work/compare.txt"
mkdir -p "$work/small"
"$shc" asm "$src/examples/asm/julia.sasm" -o "$work/small/j.smb" >/dev/null
sed -e 's|"artifact": "julia.smb"|"artifact": "j.smb"|' -e 's|"resolution": \[[0-9]*, *[0-9]*\]|"resolution": [8, 8]|' \
  "$work/julia.json" > "$work/small/small.json"
"$shc" bench "$work/julia.json" --runs 1 --no-storage --modes accurate --compare "$work/small/small.json" \
  >"$work/out.txt" 2>"$work/err.txt"
if [ $? -ne 0 ] && grep -q -- "--compare '.*small.json': 8x8, not the" "$work/err.txt"; then passed=$((passed + 1)); else
  failed=$((failed + 1)); echo "FAILED: --compare refuses another size"; cat "$work/err.txt"; fi
# --pick: the fastest variant within the scene's tolerance, cached for
# shc render --precision auto (docs/precision.md, "Picking a variant").
export SHC_CACHE_DIR="$work/cache"
fails_with "--pick needs a tolerance" 'julia.json: --pick needs the scene.s "tolerance"' \
  "$shc" bench "$work/julia.json" --pick --size 16x16 --runs 1
fails_with "--precision auto needs a tolerance" 'needs the scene.s "tolerance"' \
  "$shc" render "$work/julia.json" --precision auto --size 16x16 -o "$work/auto.png"
"$shc" asm "$src/examples/asm/julia.sasm" -o "$work/jp.smb" >/dev/null  # no manifest beside it
"$python" -c "
import json; p = '$work/julia.json'; j = json.load(open(p)); j['tolerance'] = {'psnr': 45, 'max_abs': 0.1}
j['artifact'] = 'jp.smb'
j['textures']['julia_map']['format'] = 'f32'  # so that textures u8 changes them
j.pop('output', None); json.dump(j, open('$work/tol.json', 'w'))
j['tolerance'] = {'psnr': -3}; json.dump(j, open('$work/badtol.json', 'w'))"
fails_with "a negative tolerance is refused" 'badtol.json: /tolerance/psnr: expected a number >= 0' \
  "$shc" bench "$work/badtol.json" --pick --size 16x16 --runs 1
fails_with "--precision auto before any pick" 'no pick for --precision auto: the cache folder .* does not exist; run .shc bench --pick' \
  "$shc" render "$work/tol.json" --precision auto --size 16x16 -o "$work/auto.png"
check "--pick runs" "$shc" bench "$work/tol.json" --pick --size 16x16 --runs 1 --json "$work/pick.json"
cp "$work/out.txt" "$work/pick.txt"
check "--pick says what it picked and where it cached it" grep -q "^pick: .* the fastest within the tolerance .*cached in $work/cache/picks/" "$work/pick.txt"
check "--pick measures the storage variants in every mode" bash -c "grep -q '^half, textures u8 ' '$work/pick.txt' && grep -q '^fast, parameters u16 ' '$work/pick.txt'"
check "the pick meets the tolerance and is the fastest that does" "$python" "$src/tests/lib/pick_check.py" "$work/pick.json" "$work/tol.json"
check "the pick cache folder is 0700" bash -c "[ \$(stat -c %a '$work/cache/picks') = 700 ]"
check "--precision auto renders with the pick" "$shc" render "$work/tol.json" --precision auto --size 16x16 -o "$work/auto.png"
cp "$work/out.txt" "$work/auto.txt"
check "--precision auto names the pick" grep -q "(16x16, picked: " "$work/auto.txt"
picked=$("$python" -c "import json; p = json.load(open('$work/pick.json'))['pick']; print(p['variant'] if p['variant'] in ('reference', 'accurate', 'fast', 'half') else '')")
if [ -n "$picked" ]; then
  check "the auto render is the picked mode's render" bash -c "'$shc' render '$work/tol.json' --precision $picked --size 16x16 -o '$work/mode.png' >/dev/null && cmp '$work/auto.png' '$work/mode.png'"
fi
check "--pick measures mode, texture and parameter storage together" \
  grep -q '^half, textures u8, parameters u8 ' "$work/pick.txt"
check "the pick names its storage" "$python" -c "
import json; p = json.load(open('$work/pick.json'))['pick']
assert p['textures'] in (None, 'u8', 'f16', 'f32') and p['parameters'] in (None, 'u8', 'u16', 'f32'), p"
# --precision auto renders with the whole choice: a cached pick of half mode,
# u8 textures and u8 parameters (rewritten here as bench writes one) gives
# the bits of the same scene built that way by hand (the texture declared u8,
# the interpolated texture coordinate u8 in the assembly), not those of
# either storage change alone.
"$python" -c "
import glob, json
[path] = glob.glob('$work/cache/picks/*.json')
j = json.load(open(path))
j.update(variant='half, textures u8, parameters u8', precision='half', textures='u8', parameters='u8',
         engine='interpreter')
open(path, 'w').write(json.dumps(j))"
check "--precision auto renders a pick of mode and both storages" \
  "$shc" render "$work/tol.json" --precision auto --size 16x16 -o "$work/auto.exr"
cp "$work/out.txt" "$work/auto2.txt"
check "--precision auto names the combined pick" grep -q "picked: half, textures u8, parameters u8" "$work/auto2.txt"
sed -e 's|^.output "uo" texcoord f32x2|.output "uo" texcoord u8x2|' -e 's|^.input "u" texcoord f32x2|.input "u" texcoord u8x2|' \
  "$src/examples/asm/julia.sasm" > "$work/jp8.sasm"
"$shc" asm "$work/jp8.sasm" -o "$work/jp8.smb" >/dev/null
"$python" -c "
import json; j = json.load(open('$work/tol.json'))
j['textures']['julia_map']['format'] = 'u8'; j['artifact'] = 'jp8.smb'; json.dump(j, open('$work/by_hand.json', 'w'))
j['textures']['julia_map']['format'] = 'f32'; json.dump(j, open('$work/params_only.json', 'w'))"
"$shc" render "$work/by_hand.json" --precision half --size 16x16 -o "$work/by_hand.exr" >/dev/null
"$shc" render "$work/params_only.json" --precision half --size 16x16 -o "$work/params_only.exr" >/dev/null
"$shc" render "$work/tol.json" --precision half --size 16x16 -o "$work/half.exr" >/dev/null
check "the auto render is the scene with both storages" "$bits_equal" "$work/auto.exr" "$work/by_hand.exr"
check "both storage changes count" bash -c "! '$bits_equal' '$work/auto.exr' '$work/params_only.exr' && ! '$bits_equal' '$work/auto.exr' '$work/half.exr'"
fails_with "a pick is per resolution" 'no pick for --precision auto at 8x8' \
  "$shc" render "$work/tol.json" --precision auto --size 8x8 -o "$work/auto.png"
chmod 0777 "$work/cache/picks"
fails_with "an untrusted pick folder is refused" 'the cache folder .*picks is not trusted: others may write it' \
  "$shc" render "$work/tol.json" --precision auto --size 16x16 -o "$work/auto.png"
chmod 0700 "$work/cache/picks"
chmod g+w "$work"/cache/picks/*.json
fails_with "a pick others may write is refused" 'the pick may not be trusted .*; delete it and run .shc bench --pick' \
  "$shc" render "$work/tol.json" --precision auto --size 16x16 -o "$work/auto.png"
unset SHC_CACHE_DIR
summary "shc bench"
