#!/usr/bin/env bash
# Writes docs/precision.md: the precision modes and the error bounds of the
# machine's math, with the worst errors measured against MPFR by the dense
# sweeps of the built build/tests/smash_math/smash_math_test (SH_LONG_SWEEP=1):
# Sweep.* (the math library's functions, accurate and fast) and OpcodeSweep.*
# (every arithmetic and transcendental opcode through the shader unit, in
# every mode), joined here with the Vulkan and OpenCL bounds of the same
# operation (the table `reference_bounds` below, with the spec sections).
# Builds nothing: build the test first (ninja -C build smash_math_test), ideally
# in an optimized build (the long sweeps take a few minutes).
set -euo pipefail
cd "$(dirname "$0")/.."
test_bin=${SMASH_MATH_TEST:-build/tests/smash_math/smash_math_test}
[ -x "$test_bin" ] || { echo "build $test_bin first (ninja -C build smash_math_test)"; exit 1; }
table=$(mktemp)
optable=$(mktemp)
log=$(mktemp)
trap 'rm -f "$table" "$optable" "$log"' EXIT

# The bounds the graphics and compute APIs allow for the same operation, as
# the specifications word them (read in these files, not from memory):
# opcode <TAB> Vulkan fp32 <TAB> Vulkan fp16 <TAB> OpenCL fp32 <TAB> OpenCL fp16.
#  Vulkan: KhronosGroup/Vulkan-Docs appendices/spirvenv.adoc (Vulkan 1.3),
#    section "Precision and Operation of SPIR-V Instructions", subsection
#    "Precision of Individual Operations": table "Precision of core SPIR-V
#    Instructions" and table "Precision of GLSL.std.450 Instructions", the
#    "Single precision, unless decorated with RelaxedPrecision" and "Half
#    precision" columns. "inherited from F" = at least as accurate as F
#    evaluated with each operation's own precision.
#  OpenCL fp32: KhronosGroup/OpenCL-Docs OpenCL_C.txt (The OpenCL C 3.0
#    Specification), chapter "OpenCL Numerical Compliance", section
#    "Relative Error as ULPs", table "ULP values for single precision
#    built-in math functions" (full profile).
#  OpenCL fp16: KhronosGroup/OpenCL-Docs ext/cl_khr_fp16.asciidoc, section
#    "Relative Error as ULPs", table "ULP Values for Half Precision
#    Floating-Point Arithmetic Operations", column "Min Accuracy - Full
#    Profile".
#  "no entry": the table has no row for that operation (a copy, a select, a
#    comparison: exact by definition).
reference_bounds() {
  cat <<'REF'
ADD	OpFAdd: correctly rounded	OpFAdd: correctly rounded	x + y: correctly rounded	x + y: correctly rounded
MUL	OpFMul: correctly rounded	OpFMul: correctly rounded	x * y: correctly rounded	x * y: correctly rounded
MAD	fma: inherited from OpFMul followed by OpFAdd	fma: inherited from OpFMul followed by OpFAdd	mad: a correctly rounded fma, or a multiply and an add both correctly rounded	mad: implementation-defined
DP2	OpDot: inherited from sum of x_i * y_i	OpDot: inherited from sum of x_i * y_i	dot: absolute max * max * (2n - 1) * FLT_EPSILON (n = 2)	dot: absolute max * max * (2 (n - 1)) * HLF_EPSILON (n = 2)
DP3	OpDot: inherited from sum of x_i * y_i	OpDot: inherited from sum of x_i * y_i	dot: absolute max * max * (2n - 1) * FLT_EPSILON (n = 3)	dot: absolute max * max * (2 (n - 1)) * HLF_EPSILON (n = 3)
DP4	OpDot: inherited from sum of x_i * y_i	OpDot: inherited from sum of x_i * y_i	dot: absolute max * max * (2n - 1) * FLT_EPSILON (n = 4)	dot: absolute max * max * (2 (n - 1)) * HLF_EPSILON (n = 4)
DPH	no entry (as OpDot, then OpFAdd)	no entry (as OpDot, then OpFAdd)	no entry (as dot, then x + y)	no entry (as dot, then x + y)
XPD	cross: inherited from OpFSub(OpFMul, OpFMul)	cross: inherited from OpFSub(OpFMul, OpFMul)	cross: absolute max * max * (3 * FLT_EPSILON) per component	cross: absolute max * max * (3 * HLF_EPSILON)
LRP	fmix: inherited from x * (1.0 - a) + y * a	fmix: inherited from x * (1.0 - a) + y * a	mix: absolute 1e-3	mix: implementation-defined
FRC	fract: correctly rounded	fract: correctly rounded	fract: correctly rounded	fract: correctly rounded
NRM3	normalize: inherited from x * inversesqrt(dot(x, x))	normalize: inherited from x * inversesqrt(dot(x, x))	normalize: <= 2 + n ulp (n = 3: 5 ulp)	normalize: <= 1.5 + 0.5 n + 0.5 (n - 1) ulp (n = 3: 4 ulp)
RCP	OpFDiv: 2.5 ULP for \|y\| in [2^-126, 2^126]	OpFDiv: 2.5 ULP for \|y\| in [2^-14, 2^14]	1.0 / x: <= 2.5 ulp	1.0 / x: correctly rounded
RSQ	inversesqrt: 2 ULP	inversesqrt: 2 ULP	rsqrt: <= 2 ulp	rsqrt: <= 1 ulp
SQRT	sqrt: inherited from 1.0 / inversesqrt()	sqrt: inherited from 1.0 / inversesqrt()	sqrt: <= 3 ulp	sqrt: correctly rounded
EX2	exp2: 3 + 2 \|x\| ULP	exp2: 1 + 2 \|x\| ULP	exp2: <= 3 ulp	exp2: <= 2 ulp
LG2	log2: 3 ULP outside [0.5, 2.0], absolute < 2^-21 inside	log2: 3 ULP outside [0.5, 2.0], absolute < 2^-7 inside	log2: <= 3 ulp	log2: <= 2 ulp
POW	pow: inherited from exp2(y * log2(x))	pow: inherited from exp2(y * log2(x))	pow: <= 16 ulp	pow: <= 4 ulp
SIN	sin: absolute <= 2^-11 inside [-pi, pi]	sin: absolute <= 2^-7 inside [-pi, pi]	sin: <= 4 ulp	sin: <= 2 ulp
COS	cos: absolute <= 2^-11 inside [-pi, pi]	cos: absolute <= 2^-7 inside [-pi, pi]	cos: <= 4 ulp	cos: <= 2 ulp
MOV	no entry (a copy)	no entry (a copy)	no entry (an assignment)	no entry (an assignment)
MIN	fmin: correctly rounded	fmin: correctly rounded	fmin: 0 ulp	fmin: 0 ulp
MAX	fmax: correctly rounded	fmax: correctly rounded	fmax: 0 ulp	fmax: 0 ulp
ABS	fabs: correctly rounded	fabs: correctly rounded	fabs: 0 ulp	fabs: 0 ulp
FLR	floor: correctly rounded	floor: correctly rounded	floor: correctly rounded	floor: correctly rounded
CMP	no entry (OpSelect)	no entry (OpSelect)	no entry (select)	no entry (select)
SLT	OpFOrdLessThan: correct result	OpFOrdLessThan: correct result	no entry (isless)	no entry (isless)
SGE	OpFOrdGreaterThanEqual: correct result	OpFOrdGreaterThanEqual: correct result	no entry (isgreaterequal)	no entry (isgreaterequal)
SEQ	OpFOrdEqual: correct result	OpFOrdEqual: correct result	no entry (isequal)	no entry (isequal)
SNE	no entry (OpFUnordNotEqual)	no entry (OpFUnordNotEqual)	no entry (isnotequal)	no entry (isnotequal)
REF
}

if ! SH_LONG_SWEEP=1 SH_PRECISION_TABLE="$table" SH_OPCODE_TABLE="$optable" "$test_bin" \
    --gtest_filter='Sweep.*:OpcodeSweep.*:Noise.Range' >"$log" 2>&1; then
  cat "$log"
  echo "the sweep failed: docs/precision.md not written" >&2
  exit 1
fi
noise_max=$(sed -n 's/^max |noise| over \([0-9]*\) random points: double \([0-9.]*\) float \([0-9.]*\)$/\2 (double), \3 (float) over \1 random points/p' "$log")
samples=$(grep -o '([0-9]* samples)' "$log" | head -1 | tr -dc '0-9')
mkdir -p docs
{
cat <<'INTRO'
# Precision of the SMASH machine's math

Generated by `scripts/gen-precision-doc.sh`; do not edit by hand. The
implementation is `formats/src/math/` and the test that measures and
enforces these numbers is `tests/smash_math/`.

## Modes

- **reference**: every operation in fp64 with the host's libm (the ground
  truth; not bit-reproducible across hosts), results rounded to float once.
- **accurate**: fp32 registers. `rcp` (1/x) and `sqrt` are single correctly
  rounded IEEE operations; `rsqrt`, `exp2`, `log2`, `pow`, `sin`, `cos` are
  computed in IEEE double internally (no libm: polynomials, bit manipulation,
  and a Payne-Hanek reduction with 128 bits of 2/pi for sin/cos of
  |x| >= 2^23) and rounded once to float, so they are within 0.5 ULP plus a
  tiny amount over the whole float range. Denormals are kept.
- **fast**: accurate's fp32 registers and arithmetic (denormals kept), with
  what SIMD hardware does quickly and deterministically: MAD fused (one
  rounding, IEEE fusedMultiplyAdd: the FMA instruction in native code's
  AVX2 variant and in the interpreter where the CPU has it, the C library's
  correctly rounded `fmaf` otherwise), `rsqrt` and NRM3's reciprocal length
  as 1/sqrt in float, and short float polynomials, inline and branch-free
  so that both engines run them as vector code
  (`formats/include/formats/semantics/fast_math.h`): exp2 degree 6 (results
  below FLT_MIN rounded once to a denormal), log2 atanh series to s^9,
  sin/cos degree 7/8 on [-pi/4, pi/4] after a float Cody-Waite reduction up
  to |x| = 4096 (the accurate reduction beyond), `pow` as exp2(y * log2 x)
  in float (as GPUs do). A register may hold any NaN; NaNs are made
  canonical as they leave the machine (SPEC 7.1). The compiler turns a MUL
  whose result one ADD alone reads into a MAD (libsh's
  `fuse_multiply_add`, SPEC 7.9 "Fusing"), which gives the same bits in
  the other modes and is fused here: fast is the one mode whose images
  depend on the compiler's choices. Until 2026-12-24 fast flushed
  denormals to zero on every load and store and did not fuse MAD.
- **half**: models a unit that holds half-precision values and computes
  each instruction in single precision (what the `cl_khr_fp16` extension
  allows: "Implementations may perform floating-point operations on half
  scalar or vector data types by converting the half values to single
  precision floating-point values and performing the operation in single
  precision floating-point"). Every register holds a binary16 value:
  inputs (vertex attributes and the rasterizer's interpolated fragment
  parameters) and constants as they are loaded, and every result (a texture
  lookup's too) as it is stored, go through `round_to_half` (binary16,
  round to nearest even, subnormal halfs kept, |x| >= 65520 becomes inf,
  NaN stays NaN), exact; checked on all 65536 halfs, on every midpoint
  between adjacent halfs and its neighbours, on every float exponent and on
  a strided million floats against a reference in double and the CPU's
  F16C conversion (`Half.*`), on all 2^32 floats against F16C by
  `bench_half check`. It is inline and branch-free, so the half mode's
  loads and stores vectorize (its cost: docs/performance.md, "The half
  mode's rounding inline"). Inside one instruction the arithmetic is binary32
  with accurate's transcendentals, rounded to binary16 once as it is
  stored; MAD's product is also rounded to binary16, as a MUL's result is
  stored (SPEC 7.2, since 2026-12-25: before, to binary32 only), so that a
  MAD gives the bits of the MUL and the ADD it replaces. For one correctly rounded operation (add, multiply, divide,
  sqrt) that is exactly what binary16 hardware gives (binary32 then
  binary16 rounding is innocuous: 24 >= 2 * 11 + 2), and MAD is binary16
  step by step. Not modelled: a unit whose arithmetic is binary16 step by
  step in LRP, DP*, XPD or NRM3 (rounded to half after each product and
  sum, which can be off by up to one more half rounding per step), half-precision transcendental
  approximations (Vulkan's half column allows 1 + 2\|x\| ULP for exp2, the
  rows below measure 0.5), the rasterizer's interpolation and depth and the
  texture unit's filtering (binary32, the value rounded to half as it is
  loaded), and the host program's matrix operations (binary64, rounded to
  half once).

Every accurate, fast and half result is the same bits on every host: plain
IEEE binary32/binary64 arithmetic, no FMA contraction (`-ffp-contract=off`;
fast's MAD is an explicit, correctly rounded fma), no libm. Reference uses the host's libm and may differ between libms.

Texture lookups choose their level of detail by the mode (formats/SPEC.md
7.6): reference by the exact rule in binary64 with the host's log2;
accurate, fast and half by the binary32 rule (rho squared in binary32,
lambda = bias + log2(rho^2) / 2 with fast's LG2, the MIP level and blend
weight from that lambda), within 2^-20 (1 + |log2 rho|) + 2^-24 |lambda|
of the exact rule's lambda for 2^-63 <= rho < 2^63 (measured by
`tests/smash_texture/lod_binary32_test.cpp`: at most 0.19 of that bound).

What fast buys (measured, not generated: `bench/bench_peers --runs 7
--sizes 512 --threads 1 --no-softpipe`, 2026-12-24, 2-core VM at load
average 15.5 to 16.5, so times are about 2.5 times a quiet machine's;
ratios within one run; docs/native.md "Speed" discusses them), median ms
per frame at 512x512, one thread:

| scene | interpreter accurate | interpreter fast | native accurate | native fast | native fast / accurate |
| --- | ---: | ---: | ---: | ---: | ---: |
| Phong sphere | 310.9 | 296.0 | 231.9 | 205.1 | 1.13x faster |
| Julia set | 383.0 | 405.6 | 192.9 | 176.2 | 1.09x faster |
| marble, 8 octaves | 288.5 | 317.8 | 239.3 | 208.9 | 1.15x faster |

Since 2026-12-25 the compiler fuses a MUL into the ADD that alone reads it
(SPEC 7.9), so Julia's loop has two MADs and marble's noise one. Measured
the same day (`docs/performance.md`, "fast's MAD from the compiler"): the
fragment program's instructions in fast against accurate did not move
(callgrind, 512x512: Julia 0.99 before, 1.01 after; marble 0.88 both),
because fusing saves accurate about as much as fast; fast is still not
1.5x faster than accurate on Julia or marble.

## Folded, host-computed and run-time values

Every opcode has one definition, `formats/include/formats/semantics/`
(`ops.h` the operations, `modes.h` the four modes, `eval.h` one lane, the
machine's math in `formats/src/math/`): the shader units, the host program
and the compiler's folder all compute through it, so a value is the same
wherever it is computed (SPEC 7.9, 7.10):

- **run time** (a shader unit, per lane): the mode's registers, loads and
  stores as above.
- **host-computed** (an expression of attributes, a hidden attribute): the
  host program runs in the draw's mode with the same definitions, and reruns
  when the mode changes; its results are stored into the binary32 constant
  table. In accurate, fast and half this is bit for bit the run-time value;
  in reference each hidden attribute is rounded to binary32 once there, so a
  chain of operations through hidden attributes may differ from the
  per-lane binary64 chain by that rounding.
- **folded** (an expression of literals inside a shader): the compiler
  replaces it by a literal only where all four modes give the same bits
  (`SIN 1`, `0.1 + 0.2` or a product that underflows are not folded); what
  the modes compute differently is left to the machine, which computes it in
  the mode of the draw. So `shc build -O0` and the optimizer give the same
  images in every mode.
- **outside shader definitions** (C++ code on Sh values, the paper's
  "evaluated immediately"): accurate mode, once, when the statement runs.

## Picking a variant

A scene may declare the error it accepts against its reference render
(`"tolerance": {"psnr": 40}`, or `max_abs`, `max_rms`, `max_bad_pixels`;
docs/scene.md). `shc bench SCENE --pick` renders the reference (reference
mode) and every variant: each precision mode with every combination of the
scene's textures as written or stored as u8, f16 or f32 and the interpolated
parameters as written or packed as u8, u16 or f32 (16 variants per mode
where the scene has both, `half, textures u8, parameters u16` for example);
a variant whose levels ran native code is measured with the interpreter
too, since the engine changes the time but never the bits. (Without
`--pick`, bench changes one storage at a time, in accurate mode.) It prints
the table, then the fastest variant (by median time over `--runs`) whose error meets
every bound the tolerance gives; the reference render always does, so there
is always a pick. The pick is written to shc's per-user cache
(`$SHC_CACHE_DIR`, else `$XDG_CACHE_HOME/shc`, else `~/.cache/shc`, folder
`picks/`), keyed by the SHA-256 of the scene file, the artifact, every
texture's texels and the resolution: any change of these needs a new pick.
`shc render SCENE --precision auto` (at the same `--size`) renders with the
cached pick, all of it (mode, texture and parameter storage, engine), and
says so (`picked: fast, textures u8, parameters u16`); without a tolerance,
or without a pick for this scene, artifact and resolution, it fails and
says which `shc bench --pick` command to run. (`tests/cli/shc_bench_test.sh`
checks that an auto render of a pick of half mode, u8 textures and u8
parameters has the bits of the same scene built that way by hand.)

Why the per-user cache and not a file beside the output: a pick is a
measurement of this machine (its timings), so it should not travel with an
image or an artifact, and a file beside an output may come from anyone. The
folder follows the native code cache's trust rules (docs/native.md): shc
creates it with mode 0700 and uses a pick only when the folder is not a
symbolic link, belongs to the user and no one else may write it, and the
pick is a regular file of the user that no one else may write (opened
without following links). Timings on a loaded machine are noisy, so pick at
the size you render and with several `--runs`; the error columns are exact.

## What the numbers mean

Every number below comes from the long sweep, `SH_LONG_SWEEP=1` (this
script sets it): 2^19 random lanes per opcode row (2^17 for the
per-component opcodes, whose four components are independent samples); the
samples column counts the result components measured (three per lane for
XPD and NRM3). The default sweep that `./test.sh` runs is the same test with
16 times fewer random lanes and the same special inputs, so it enforces the
same bounds.

The error of a result is measured against MPFR. **ULP** errors are
|result - exact| divided by the float ULP of the exact value (2^(e-23) for
|exact| in [2^e, 2^(e+1)), 2^-149 below FLT_MIN); a correctly rounded result
has at most 0.5 ULP. A result of inf for a finite exact value below the
overflow threshold counts as 2^128; at or above it inf is the correctly
rounded result. **abs** rows give the absolute error.
Samples: random inputs of both signs over the domain (fixed seeds; the
function rows also evenly spaced bit patterns), every result component,
and the fixed special inputs: +-0, the smallest and the largest subnormal,
the smallest normal, +-1, +-2, the floats next to 1 and 2 (binade edges),
FLT_MAX, +-inf, NaN and binary16's edges (2^-24, 2^-14, 65504, 65520), in
every combination of operand x and mixed into the other components. A
special input must give the class SPEC 7.2/7.3 gives (NaN, +-inf, a zero of
the right sign) and, inside the row's domain kind, stay within its bound.

The one deliberate departure from correct rounding is normative (SPEC
7.3): exp2(x) for x < -149 is +0 in every mode (correct rounding would
give 2^-149 down to x = -150), hence the 1 ULP bound of accurate exp2 in
the function table.

## Special values (all modes)

rcp(+-0) = +-inf; rsqrt(+0) = +inf, rsqrt(-0) = -inf, rsqrt(x < 0) = NaN;
sqrt(-0) = -0, sqrt(x < 0) = NaN; log2(+-0) = -inf, log2(x < 0) = NaN,
log2(inf) = inf; exp2(-inf) = 0, exp2(x >= 128) = inf, exp2(x < -149) = 0;
pow follows ISO C Annex F: pow(x, +-0) = 1 for every x (NaN too),
pow(1, y) = 1 for every y, pow(+-0, y > 0) = +0 (-0 for odd integer y and -0),
pow(+-0, y < 0) = +inf (-inf for odd integer y and -0), pow(x < 0, non-integer
y) = NaN, pow(x < 0, integer y) = |x|^y negated for odd y, pow(-1, +-inf) = 1;
sin/cos(+-inf) = NaN; NaN in gives NaN out. FRC is one correctly rounded
subtraction: frc(+-0) = +0, frc(x) = +0 for |x| >= 2^23, and frc of a tiny
negative rounds to 1.0; NRM3 of a zero vector is NaN in x, y, z, and NRM3
does not rescale: where the squared length overflows (binary32 components
above about 1.8e19) the result is +-0. All of these are SPEC 7.2/7.3's
rules, and docs/extremes.md tests each in every mode.

## Noise

`perlin_noise` is Ken Perlin's Improved Noise (2002) reference algorithm in
float or double; it matches a transcription of his Java code (which gives
noise(3.14, 42, 7) = 0.13691995878400012). The cell index is floor(c) mod 256
computed exactly, so the noise has period 256 in each coordinate, is 0 at
integer lattice points, and is defined for every finite input (in float every
coordinate above 2^23 is an integer; huge coordinates are multiples of 256).
A NaN or infinite coordinate gives NaN. |noise| <= 1; the largest value seen
INTRO
echo "is ${noise_max}."
echo
echo "## Measured bounds"
echo
echo "Measured on $(date -u +%Y-%m-%d) on $(uname -m) ($(uname -sr))."
echo "The per-opcode rows have the samples given; the function rows about ${samples:-?} each."
echo "The test fails when a measured error exceeds the enforced bound."
echo
echo "### Per opcode and mode"
echo
echo "Every arithmetic and transcendental opcode, run through the shader unit"
echo "(\`OpcodeSweep.*\` in \`tests/smash_math/opcode_sweep_test.cpp\`) in each mode on"
echo "random inputs of both signs (fixed seeds) and the special inputs; the error of"
echo "every result component against MPFR at 256 bits of SPEC's formula on the inputs"
echo "the machine saw (rounded to binary16 in half). **ULP** is the"
echo "float ULP in reference, accurate and fast and the **half ULP** (2^(e-10),"
echo "2^-24 below 2^-14) in half, whose results are binary16; half rows take"
echo "domains whose results stay inside binary16's range (overflow to inf and the"
echo "other extremes: docs/extremes.md). For MAD, LRP, XPD and the dot products"
echo "the ULP is that of the sum of the terms' magnitudes (|a b| + |c|, ...): with"
echo "both signs a sum may cancel to anything, and this is what a sum of rounded"
echo "terms can promise. **abs** is the absolute error, used where results cross"
echo "zero and ULP means nothing (NRM3, LG2 near 1, SIN/COS). Reference is the"
echo "host's libm in fp64 rounded once to float (not bit-reproducible across"
echo "hosts). ADD, MUL, MAD, the dot products, XPD, LRP, FRC and NRM3 are also"
echo "checked bit for bit, on every lane, against SPEC 7.2's formula evaluated"
echo "operation by operation in the mode's arithmetic; the exact opcodes are"
echo "compared bit for bit."
echo
echo "The last four columns quote the bound the specifications give for the same"
echo "operation (**Vulkan**: Vulkan-Docs \`appendices/spirvenv.adoc\`, \"Precision and"
echo "Operation of SPIR-V Instructions\", tables \"Precision of core SPIR-V"
echo "Instructions\" and \"Precision of GLSL.std.450 Instructions\", the single"
echo "precision column for fp32 rows and the half precision column for half rows;"
echo "**OpenCL**: the OpenCL C 3.0 specification, \"Relative Error as ULPs\", table"
echo "\"ULP values for single precision built-in math functions\" (full profile) for"
echo "fp32 rows, and the \`cl_khr_fp16\` extension's \"Relative Error as ULPs\" table"
echo "\"ULP Values for Half Precision Floating-Point Arithmetic Operations\" (full"
echo "profile) for half rows). \"inherited from F\" means at least as accurate as F"
echo "evaluated with each operation's own bound; \"no entry\": the table has no row."
echo
echo "| opcode | mode | domain | measured worst | at input | enforced bound | Vulkan | OpenCL | samples |"
echo "|---|---|---|---|---|---|---|---|---|"
awk -F'\t' 'NR == FNR { v32[$1] = $2; v16[$1] = $3; cl32[$1] = $4; cl16[$1] = $5; next }
  { half = ($2 == "half");
    vk = half ? v16[$1] : v32[$1]; if (vk == "") vk = "?";
    c = half ? cl16[$1] : cl32[$1]; if (c == "") c = "?";
    printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $5, $6, vk, c, $7 }' \
  <(reference_bounds) "$optable"
echo
echo "### Math library functions (accurate and fast)"
echo
echo "The functions of \`formats/src/math/\` that the accurate, fast and half"
echo "modes call, swept densely including the extremes (\`Sweep.*\` in"
echo "\`tests/smash_math/sweep_test.cpp\`). The Vulkan and OpenCL columns quote the"
echo "same tables as above (spirvenv.adoc's single precision column; OpenCL C's"
echo "\"ULP values for single precision built-in math functions\", full profile):"
echo
cat "$table"
} > docs/precision.md
echo "wrote docs/precision.md"
