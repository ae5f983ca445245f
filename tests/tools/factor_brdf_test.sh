#!/usr/bin/env bash
# factor_brdf_test.sh FACTOR_BRDF SOURCE_DIR WORK_DIR PYTHON
# Runs the factor_brdf tool small and checks its files, its JSON, its
# measured errors against bounds measured when the test was written
# (docs/brdf-factorization.md), and its messages for bad arguments.
set -u
tool=$1 src=$2 work=$3 python=$4
rm -rf "$work" && mkdir -p "$work"
source "$src/tests/lib/cli_checks.sh"
# json_check DIR PYTHON-EXPRESSION: the expression over d (the parsed JSON) is true
json_check() {
  "$python" -c "import json, sys; d = json.load(open('$1/factorization.json')); sys.exit(0 if ($2) else 1)"
}

check "help" bash -c "'$tool' --help | grep -q -- --nv"

# The satin-like Ashikhmin-Shirley lobe (nu 10, nv 200), small. Measured at
# --size 16 --samples 4000 (seed 1): parabolic 0.863, cube (8 x 8 x 6) 0.813
# relative RMS error; the bounds leave a margin over those.
out=$work/as
check "factor ashikhmin-shirley" bash -c "'$tool' --brdf ashikhmin-shirley --nu 10 --nv 200 --size 16 --samples 4000 --test-samples 4000 -o '$out' >'$work/as.txt'"
for f in p_parabolic.exr q_parabolic.exr p_cube.exr q_cube.exr factorization.json; do
  check "wrote $f" test -s "$out/$f"
done
check "no temporary files left" bash -c "! ls -A '$out' | grep -q tmp"
check "stdout reports both errors" bash -c "grep -q '^parabolic .*relative RMS error' '$work/as.txt' && grep -q '^cube .*relative RMS error' '$work/as.txt'"
check "JSON parses" json_check "$out" "True"
check "JSON parameters" json_check "$out" "d['brdf']['name'] == 'ashikhmin-shirley' and d['brdf']['nu'] == 10 and d['brdf']['nv'] == 200 and d['parabolic']['size'] == 16 and d['cube']['size'] == 8 and d['parameters']['samples'] == 4000"
check "JSON alpha positive" json_check "$out" "all(a > 0 for k in ('parabolic', 'cube') for a in d[k]['alpha'])"
check "parabolic relative RMS error < 0.92" json_check "$out" "0 < d['parabolic']['relative_rms_error'] < 0.92"
check "cube relative RMS error < 0.90" json_check "$out" "0 < d['cube']['relative_rms_error'] < 0.90"
check "stdout and JSON agree" bash -c "grep '^parabolic' '$work/as.txt' | grep -q \"\$('$python' -c \"import json; print('%.4f' % json.load(open('$out/factorization.json'))['parabolic']['relative_rms_error'])\")\""
if command -v oiiotool >/dev/null; then
  check "parabolic map is 16 x 16 float" bash -c "oiiotool --info '$out/p_parabolic.exr' | grep -Eq ' 16 x +16, 3 channel, float'"
  check "cube map is a 8 x 48 strip" bash -c "oiiotool --info '$out/q_cube.exr' | grep -Eq ' 8 x +48, 3 channel, float'"
fi

# Without Fresnel (rs = 1) the broad isotropic lobe factors well. Measured:
# parabolic 0.211, cube 0.188 at --size 16 --samples 4000.
out=$work/broad
check "factor a broad lobe" "$tool" --nu 10 --nv 10 --rs 1 --size 16 --samples 4000 --test-samples 4000 -o "$out"
check "broad lobe: parabolic error < 0.25" json_check "$out" "d['parabolic']['relative_rms_error'] < 0.25"
check "broad lobe: cube error < 0.25" json_check "$out" "d['cube']['relative_rms_error'] < 0.25"

# --weighting radiance: recorded in the JSON; with --radiance-power 0 its
# weights are the cosine weights, so the fit is the same.
out=$work/radiance
check "factor with radiance weighting" "$tool" --nu 8 --nv 80 --rs 0.5 --rd 0.5 --size 16 --samples 2000 --test-samples 2000 \
  --weighting radiance -o "$out"
check "radiance weighting in the JSON" json_check "$out" "d['parameters']['weighting'] == 'radiance' and d['parameters']['radiance_power'] == 1 and d['parabolic']['relative_rms_error'] < 0.9"
check "radiance power 0" "$tool" --nu 8 --nv 80 --rs 0.5 --rd 0.5 --size 16 --samples 2000 --test-samples 2000 \
  --weighting radiance --radiance-power 0 -o "$work/radiance0"
check "cosine weighting" "$tool" --nu 8 --nv 80 --rs 0.5 --rd 0.5 --size 16 --samples 2000 --test-samples 2000 \
  -o "$work/cosine"
check "radiance power 0 is the cosine fit" "$python" -c "
import json
a = json.load(open('$work/radiance0/factorization.json')); b = json.load(open('$work/cosine/factorization.json'))
assert a['parabolic']['alpha'] == b['parabolic']['alpha'] and a['cube']['alpha'] == b['cube']['alpha'], (a, b)
"

# An exactly separable BRDF is recovered. Measured: parabolic 0.0074, cube 0.0122.
out=$work/sep
check "factor the separable BRDF" "$tool" --brdf separable --size 16 --samples 4000 --test-samples 4000 -o "$out"
check "separable: parabolic error < 0.015" json_check "$out" "d['parabolic']['relative_rms_error'] < 0.015"
check "separable: cube error < 0.025" json_check "$out" "d['cube']['relative_rms_error'] < 0.025"
check "ward runs" "$tool" --brdf ward --alpha-x 0.3 --alpha-y 0.1 --size 8 --samples 1000 --test-samples 1000 -o "$work/ward"

fails_with "unknown BRDF" "brdf" "$tool" --brdf phong -o "$work/x"
fails_with "size too small" "size" "$tool" --size 3 -o "$work/x"
fails_with "negative exponent" "nu" "$tool" --nu -5 -o "$work/x"
fails_with "two colour values" "--rs takes one value .* or three" "$tool" --rs 0.1 0.2 -o "$work/x"
fails_with "no output" "output" "$tool" --size 8
touch "$work/afile"
fails_with "output is a file" "not a folder" "$tool" --size 8 --samples 100 -o "$work/afile"
fails_with "output under a file" "cannot create the output folder" "$tool" --size 8 --samples 100 -o "$work/afile/sub"
if [ "$(id -u)" != 0 ]; then
  mkdir -p "$work/ro" && chmod 555 "$work/ro"
  fails_with "unwritable output" "not writable" "$tool" --size 8 --samples 100 -o "$work/ro"
  chmod 755 "$work/ro"
fi

summary factor_brdf
