#!/usr/bin/env bash
# shc_render_test.sh SHC SOURCE_DIR WORK_DIR
# Runs shc render as a user would: the image is written, the statistics are
# printed, and every bad input ends with one message, exit status 1 and no
# output file.
set -u
shc=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
source "$src/tests/lib/cli_checks.sh"
# fails_with NAME PATTERN COMMAND...: exit status 1, stderr matching PATTERN,
# and no image left at $work/bad.png.
fails_with() {
  local name=$1 pattern=$2
  shift 2
  rm -f "$work/bad.png"
  "$@" >"$work/out.txt" 2>"$work/err.txt"
  local rc=$?
  if [ $rc -eq 1 ] && grep -Eq -- "$pattern" "$work/err.txt" && [ ! -e "$work/bad.png" ] &&
    [ -z "$(ls -A "$work" | grep -E '^bad\.png.|\.tmp-' || true)" ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAILED: $name (exit $rc, wanted 1, stderr matching '$pattern' and no output file)"
    sed 's/^/  | /' "$work/err.txt"
  fi
}

"$shc" asm "$src/examples/asm/phong.sasm" -o "$work/phong.smb" >/dev/null || { echo "cannot assemble phong.sasm"; exit 1; }
"$shc" asm "$src/examples/asm/julia.sasm" -o "$work/julia.smb" >/dev/null || { echo "cannot assemble julia.sasm"; exit 1; }

# The example scenes, with their artifact pointed at the ones built here.
sed 's|"../../out/phong.smb"|"phong.smb"|; s|"../../out/phong_scene.png"|"phong_scene.png"|' \
  "$src/examples/scenes/phong.json" >"$work/scene.json"
sed 's|"../../out/julia.smb"|"julia.smb"|; s|"../../out/julia.png"|"julia_scene.png"|' \
  "$src/examples/scenes/julia.json" >"$work/julia_scene.json"

check "render --help" "$shc" render --help
check "help lists render" bash -c "'$shc' --help | grep -q render"
check "render writes the scene's output" bash -c "'$shc' render '$work/scene.json' | grep -q 'wrote .*phong_scene.png (512x512, accurate'"
check "the image exists" test -s "$work/phong_scene.png"
check "-o and --size" bash -c "mkdir -p '$work/sub/dir' && '$shc' render '$work/scene.json' -o '$work/sub/dir/small.png' --size 64x48 --precision fast --threads 2 | grep -q '64x48, fast'"
check "the -o image exists" test -s "$work/sub/dir/small.png"
check "--quiet prints nothing" bash -c "[ -z \"\$('$shc' render '$work/scene.json' -o '$work/q.png' --quiet)\" ] && test -s '$work/q.png'"
# The scene's 64x32 sphere: 3968 triangles reference 11904 indices into its
# 65x33 vertices, of which 2143 are used (one at each pole is not);
# draw_elements shades each of those once and sends it once (2143 vertex
# packets and the begin/end pair host -> vertex).
check "--stats prints the table" bash -c "'$shc' render '$work/scene.json' -o '$work/s.png' --size 128x128 --stats >'$work/stats.txt' &&
  grep -q 'render statistics' '$work/stats.txt' && grep -Eq 'vertices shaded +2143\$' '$work/stats.txt' &&
  grep -Eq 'indices referenced +11904 +5.6 per vertex shaded' '$work/stats.txt' &&
  grep -Eq 'instructions, level 0 +55718 +26.0 per vertex' '$work/stats.txt' &&
  grep -Eq 'instructions, level 1 +[1-9][0-9]* +[0-9.]+ per lane' '$work/stats.txt' &&
  grep -Eq 'culled +[1-9]' '$work/stats.txt' && grep -Eq 'fragments shaded +[1-9]' '$work/stats.txt' &&
  grep -Eq 'texture lookups +[1-9]' '$work/stats.txt' && grep -Eq 'host -> vertex +2145 +[0-9]+ +36' '$work/stats.txt' &&
  grep -q 'bytes/packet' '$work/stats.txt'"
check "--stats names the engine of each level" bash -c "'$shc' render '$work/scene.json' -o '$work/e.png' --size 32x32 --stats |
  grep -Eq 'engine, level 0 +interpreter' && '$shc' render '$work/scene.json' -o '$work/e.png' --size 32x32 --stats |
  grep -Eq 'engine, level 1 +interpreter'"
check "--engine interpreter gives auto's image" bash -c "'$shc' render '$work/scene.json' -o '$work/ei.png' --size 64x64 --engine interpreter --quiet &&
  '$shc' render '$work/scene.json' -o '$work/ea.png' --size 64x64 --engine auto --quiet && cmp '$work/ei.png' '$work/ea.png'"
check "--help lists --engine" bash -c "'$shc' render --help | grep -q -- '--engine'"
check "the julia scene renders" bash -c "'$shc' render '$work/julia_scene.json' --size 64x64 | grep -q julia_scene.png"
check "a scene without output writes SCENE.png" bash -c "grep -v '\"output\"' '$work/scene.json' | sed 's/\"cull\": \"back\",/\"cull\": \"back\"/' >'$work/noout.json' &&
  '$shc' render '$work/noout.json' --size 32x32 --quiet && test -s '$work/noout.png'"
check "the same image whatever the thread count" bash -c "'$shc' render '$work/scene.json' -o '$work/t1.png' --threads 1 --quiet &&
  '$shc' render '$work/scene.json' -o '$work/t2.png' --threads 2 --quiet && cmp '$work/t1.png' '$work/t2.png' &&
  cmp '$work/t1.png' '$work/phong_scene.png'"

# Bad input: one message, exit status 1, no image.
fails_with "missing scene" "nope.json: cannot read" "$shc" render "$work/nope.json" -o "$work/bad.png"
printf '{\n  "artifact": "phong.smb",\n  "geometry": [}\n' >"$work/malformed.json"
fails_with "malformed JSON" "malformed.json: malformed JSON: .*line 3, column 16" "$shc" render "$work/malformed.json" -o "$work/bad.png"
sed 's|"cull": "back"|"cul": "back"|' "$work/scene.json" >"$work/typo.json"
fails_with "unknown key" "typo.json: /cul: unknown key 'cul'" "$shc" render "$work/typo.json" -o "$work/bad.png"
sed 's|"phong_exp"|"phong_expo"|' "$work/scene.json" >"$work/attr.json"
fails_with "unknown attribute" "/attributes/phong_expo: the program has no attribute named 'phong_expo'" \
  "$shc" render "$work/attr.json" -o "$work/bad.png"
sed 's|"phong_ks"|"phong_kz"|' "$work/scene.json" >"$work/tex.json"
fails_with "unknown texture" "/textures/phong_kz: the program has no texture named 'phong_kz'" \
  "$shc" render "$work/tex.json" -o "$work/bad.png"
sed 's|"light_position": \[3, 3, 0\]|"light_position": [3, 3]|' "$work/scene.json" >"$work/count.json"
fails_with "wrong value count" "/attributes/light_position: 'light_position' has 3 components, 2 values given" \
  "$shc" render "$work/count.json" -o "$work/bad.png"
echo "not an image" >"$work/junk.png"
sed 's|"phong_kd": {"checkerboard": {[^}]*}}|"phong_kd": {"file": "junk.png"}|' "$work/scene.json" >"$work/image.json"
fails_with "unreadable image" "/textures/phong_kd/file: .*junk.png" "$shc" render "$work/image.json" -o "$work/bad.png"
mkdir -p "$work/mismatch" && cp "$work/phong.smb" "$work/mismatch/phong.smb" && cp "$work/julia.json" "$work/mismatch/phong.json"
sed 's|"phong.smb"|"mismatch/phong.smb"|' "$work/scene.json" >"$work/pair.json"
fails_with "mismatched manifest" "/artifact: .*manifest-hash-mismatch" "$shc" render "$work/pair.json" -o "$work/bad.png"
sed 's|"phong.smb"|"absent.smb"|' "$work/scene.json" >"$work/absent.json"
fails_with "missing artifact" "/artifact: the artifact .*absent.smb' does not exist" "$shc" render "$work/absent.json" -o "$work/bad.png"
fails_with "bad --size" "--size '12': expected WIDTHxHEIGHT" "$shc" render "$work/scene.json" -o "$work/bad.png" --size 12
fails_with "bad --precision" "--precision 'double' is not a precision mode" "$shc" render "$work/scene.json" -o "$work/bad.png" --precision double
fails_with "bad --engine" "--engine 'gpu' is not an engine; use auto, interpreter or native" \
  "$shc" render "$work/scene.json" -o "$work/bad.png" --engine gpu
fails_with "--engine native: no native code, no image" \
  "no trusted native code for program .* level 0: .*choose the engine 'auto' or 'interpreter'" \
  "$shc" render "$work/scene.json" -o "$work/bad.png" --size 8x8 --engine native
fails_with "unwritable output" "junk.png" "$shc" render "$work/scene.json" -o "$work/junk.png/bad.png" --size 8x8
fails_with "unknown image format" "bad.png.xyz|xyz" "$shc" render "$work/scene.json" -o "$work/bad.png.xyz" --size 8x8

# Files that are not regular files (issue 23): refused at once with the rule,
# never read (timeout turns a hang into a failure).
mkfifo "$work/fifo.json" "$work/fifo.png" "$work/fifo.obj"
fails_with "a FIFO as the scene" "fifo.json: .*FIFO.*\[file-not-regular\]" timeout 20 "$shc" render "$work/fifo.json" -o "$work/bad.png"
fails_with "/dev/zero as the scene" "/dev/zero: .*character device.*\[file-not-regular\]" timeout 20 "$shc" render /dev/zero -o "$work/bad.png"
sed 's|"phong_kd": {"checkerboard": {[^}]*}}|"phong_kd": {"file": "fifo.png"}|' "$work/scene.json" >"$work/fifotex.json"
fails_with "a FIFO as a texture" "/textures/phong_kd/file: .*\[file-not-regular\]" timeout 20 "$shc" render "$work/fifotex.json" -o "$work/bad.png"
sed 's|"phong_kd": {"checkerboard": {[^}]*}}|"phong_kd": {"file": "/dev/zero"}|' "$work/scene.json" >"$work/zerotex.json"
fails_with "/dev/zero as a texture" "/textures/phong_kd/file: .*\[file-not-regular\]" timeout 20 "$shc" render "$work/zerotex.json" -o "$work/bad.png"
sed 's|"geometry": \[[^]]*\]|"geometry": [{"obj": "/dev/zero"}]|' "$work/scene.json" >"$work/zeroobj.json"
fails_with "/dev/zero as an OBJ mesh" "/geometry/0/obj: .*\[file-not-regular\]" timeout 20 "$shc" render "$work/zeroobj.json" -o "$work/bad.png"
sed 's|"geometry": \[[^]]*\]|"geometry": [{"obj": "fifo.obj"}]|' "$work/scene.json" >"$work/fifoobj.json"
fails_with "a FIFO as an OBJ mesh" "/geometry/0/obj: .*\[file-not-regular\]" timeout 20 "$shc" render "$work/fifoobj.json" -o "$work/bad.png"

# Where a scene writes (issue 23, docs/scene.md): only inside its own folder,
# after resolving .. and symbolic links, unless -o or --allow-output-outside;
# no folder is created.
mkdir -p "$work/scenes" "$work/victim"
echo "important" >"$work/victim/important.png"
ln -sfn "$work/victim" "$work/scenes/link"
outside() {  # outside NAME OUTPUT: a scene in scenes/ writing OUTPUT is refused, the victim unchanged
  sed "s|\"phong.smb\"|\"../phong.smb\"|; s|\"output\": \"[^\"]*\"|\"output\": \"$2\"|" "$work/scene.json" >"$work/scenes/out.json"
  fails_with "$1" "/output: .* is outside the scene's folder .*--allow-output-outside" \
    "$shc" render "$work/scenes/out.json" --size 8x8
  check "$1: the file outside is unchanged" grep -qx important "$work/victim/important.png"
}
outside "output with .." "../victim/important.png"
outside "an absolute output" "$work/victim/important.png"
outside "output through a symbolic link" "link/important.png"
check "--allow-output-outside writes outside" bash -c "'$shc' render '$work/scenes/out.json' --size 8x8 --quiet --allow-output-outside &&
  ! grep -qx important '$work/victim/important.png'"
check "-o writes where it says" bash -c "'$shc' render '$work/scenes/out.json' --size 8x8 --quiet -o '$work/victim/o.png' && test -s '$work/victim/o.png'"
sed "s|\"phong.smb\"|\"../phong.smb\"|; s|\"output\": \"[^\"]*\"|\"output\": \"sub/in.png\"|" "$work/scene.json" >"$work/scenes/in.json"
fails_with "no folder is created" "sub/in.png: the folder .*sub' does not exist; create it first" \
  "$shc" render "$work/scenes/in.json" --size 8x8
check "the folder was not created" test ! -e "$work/scenes/sub"
check "inside its folder is fine" bash -c "mkdir -p '$work/scenes/sub' && '$shc' render '$work/scenes/in.json' --size 8x8 --quiet && test -s '$work/scenes/sub/in.png'"
fails_with "-o into a missing folder" "the folder .*nowhere' does not exist" "$shc" render "$work/scene.json" -o "$work/nowhere/bad.png" --size 8x8
fails_with "--size over the scene budget" "/resolution: 16384x16384 is 268435456, 201326592 over the limit of 67108864 pixels" \
  "$shc" render "$work/scene.json" -o "$work/bad.png" --size 16384x16384
# --set: typed and checked like the scene's own values (issue 22, item 5).
check "--set changes an attribute" bash -c "'$shc' render '$work/scene.json' -o '$work/set0.png' --size 32x32 --quiet &&
  '$shc' render '$work/scene.json' -o '$work/set1.png' --size 32x32 --quiet --set phong_exp=4 --set light_color=9,9,9 &&
  '$shc' render '$work/scene.json' -o '$work/set2.png' --size 32x32 --quiet --set 'light_color=[18,18,18]' &&
  ! cmp -s '$work/set0.png' '$work/set1.png' && cmp '$work/set0.png' '$work/set2.png'"
fails_with "--set with a wrong count" "--set light_color: 'light_color' has 3 components, 2 values given" \
  "$shc" render "$work/scene.json" -o "$work/bad.png" --size 8x8 --set 'light_color=[1,2]'
fails_with "--set of an unknown attribute" "--set nosuch: the program has no attribute named 'nosuch'" \
  "$shc" render "$work/scene.json" -o "$work/bad.png" --size 8x8 --set nosuch=1
fails_with "--set without a value" "--set phong_exp: expected NAME=VALUE" \
  "$shc" render "$work/scene.json" -o "$work/bad.png" --size 8x8 --set phong_exp
fails_with "--set of text" "'abc' is neither JSON nor numbers" \
  "$shc" render "$work/scene.json" -o "$work/bad.png" --size 8x8 --set phong_exp=abc
# --budget (issue 23, item 3; docs/limits.md "Budgets"): each names its limit.
fails_with "--budget memory_bytes" "set_framebuffer: 64x64 .* over the memory budget of 1000 bytes \(memory_bytes" \
  "$shc" render "$work/scene.json" -o "$work/bad.png" --size 64x64 --budget memory_bytes=1000
fails_with "--budget of an unknown name" "'nosuch' is not a budget; the budgets are memory_bytes, draw_instructions, scene_vertices" \
  "$shc" render "$work/scene.json" -o "$work/bad.png" --size 8x8 --budget nosuch=1
fails_with "--budget scene_pixels" "/resolution: 1024x1024 is 1048576, 748576 over the limit of 300000 pixels \(the scene budget scene_pixels" \
  "$shc" render "$work/scene.json" -o "$work/bad.png" --size 1024x1024 --budget scene_pixels=300000
fails_with "16384x16384 past the scene budget meets the memory budget" \
  "set_framebuffer: 16384x16384 .* needs 5.0 GiB .* over the memory budget of 4.0 GiB" \
  "$shc" render "$work/scene.json" -o "$work/bad.png" --size 16384x16384 --budget scene_pixels=268435456
# Issue 23's Julia scene near the instruction budget (c = -1 has an interior,
# whose pixels run every iteration): the draw's work budget stops it with a
# clear error, and Ctrl-C ends it with status 130 and no image.
fails_with "--budget draw_instructions" "ran more lane-instructions than the draw's budget of 100000000 \(draw_instructions" \
  "$shc" render "$work/julia_scene.json" -o "$work/bad.png" --size 256x256 --set julia_c=-1,0 --set julia_max_iter=60000 \
  --budget draw_instructions=100000000
rm -f "$work/bad.png"
"$shc" render "$work/julia_scene.json" -o "$work/bad.png" --size 2048x2048 \
  --set julia_c=-1,0 --set julia_max_iter=60000 >"$work/out.txt" 2>"$work/err.txt" &
pid=$!
# The signal goes once shc has installed its SIGINT handler (bit 2 of
# SigCgt in /proc/PID/status), not after a fixed time: under load, start-up
# (the dynamic loader) can outlast any fixed delay, and the default action
# would end the process with 130 but no message.
for _ in $(seq 1200); do
  mask=$(awk '/^SigCgt:/ {print $2}' "/proc/$pid/status" 2>/dev/null) || break
  [ -z "$mask" ] && break
  (( (16#$mask >> 1) & 1 )) && break
  sleep 0.05
done
kill -INT "$pid" 2>/dev/null
wait "$pid"
rc=$?
if [ $rc -eq 130 ] && grep -q "interrupted (Ctrl-C); no image written" "$work/err.txt" && [ ! -e "$work/bad.png" ]; then
  passed=$((passed + 1))
else
  failed=$((failed + 1))
  echo "FAILED: Ctrl-C (exit $rc, wanted 130, the message and no image)"
  sed 's/^/  | /' "$work/err.txt"
fi
check "no temporaries left anywhere" bash -c "[ -z \"\$(find '$work' -name '*.tmp-*')\" ]"

summary "shc render"
