/* The binary interface between libsmash and the native code `shc native`
 * makes for a SMASH artifact (docs/native.md).
 *
 * A native object is a shared object with one exported symbol,
 * smash_native_program_v<ABI>. The runtime calls it once with its runtime
 * table and gets the program description back: which artifact the code was
 * made from (the SHA-256 of the module's bytes), the emitter version, the
 * instruction set it was compiled for, and one run function per level and
 * precision mode.
 *
 * Everything the code needs from the machine comes through the runtime
 * table: the transcendental functions, noise and fp16 rounding of
 * formats/semantics/math.h (the runtime's own, so native and interpreted
 * code compute them with the same machine code) and texture lookups. The
 * object therefore links against nothing but libc and libm.
 *
 * Plain C layout: the object may be compiled by another compiler than the
 * runtime. */
#ifndef FORMATS_NATIVE_ABI_H
#define FORMATS_NATIVE_ABI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped whenever any structure below or the meaning of a field changes. */
#define SMASH_NATIVE_ABI_VERSION 1u
#define SMASH_NATIVE_ENTRY "smash_native_program_v1"

/* The status a run function returns. */
enum {
  SMASH_NATIVE_OK = 0,
  /* A gang ran more instructions than run->budget; run->fault_pc says where. */
  SMASH_NATIVE_BUDGET_EXCEEDED = 1,
  /* The runtime's sample function failed; the runtime knows why. */
  SMASH_NATIVE_SAMPLE_FAILED = 2
};

/* One lookup over a gang: smash::LookupArgs's fields (texture_units.h). */
typedef struct smash_native_lookup {
  uint32_t lanes;
  uint32_t explicit_derivatives; /* TXD */
  const float* coord[4];
  const float* ddx[4]; /* NULL where the lookup has no derivatives */
  const float* ddy[4];
  const float* bias;     /* TXB's bias per lane, else NULL */
  const uint32_t* active; /* 1 where the lane's result is used */
  float* out[4];
} smash_native_lookup;

typedef struct smash_native_runtime {
  uint32_t abi_version; /* SMASH_NATIVE_ABI_VERSION */
  uint32_t size;        /* sizeof(smash_native_runtime) */
  /* formats::math (semantics/math.h), the runtime's definitions. */
  float (*rcp_accurate)(float);
  float (*rsqrt_accurate)(float);
  float (*sqrt_accurate)(float);
  float (*exp2_accurate)(float);
  float (*log2_accurate)(float);
  float (*pow_accurate)(float, float);
  float (*sin_accurate)(float);
  float (*cos_accurate)(float);
  void (*exp2_accurate_n)(const float*, float*, size_t);
  void (*log2_accurate_n)(const float*, float*, size_t);
  void (*pow_accurate_n)(const float*, const float*, float*, size_t);
  void (*sin_accurate_n)(const float*, float*, size_t);
  void (*cos_accurate_n)(const float*, float*, size_t);
  float (*exp2_fast)(float);
  float (*log2_fast)(float);
  float (*pow_fast)(float, float);
  float (*sin_fast)(float);
  float (*cos_fast)(float);
  float (*round_to_half)(float);
  float (*perlin_noise_f)(float, float, float);
  double (*perlin_noise_d)(double, double, double);
  void (*perlin_noise_fn)(const float*, const float*, const float*, float*, size_t);
  void (*perlin_noise_dn)(const double*, const double*, const double*, double*, size_t);
  /* A lookup on texture unit `unit` of `target` (formats::TextureTarget);
   * returns 0, or nonzero when it failed (the runtime keeps the reason). */
  int (*sample)(void* textures, uint32_t unit, uint32_t target, const smash_native_lookup* lookup);
} smash_native_runtime;

/* One run of a level over `count` lanes, in the layout of smash::Batch
 * (shader_unit.h): inputs and outputs structure-of-arrays, row r = 4 *
 * register + component holding `count` floats. */
typedef struct smash_native_run {
  const float* inputs;
  float* outputs;
  const uint8_t* live; /* NULL: every lane live */
  uint8_t* killed;     /* count entries, written */
  uint32_t count;
  uint32_t fault_pc;        /* out: SMASH_NATIVE_BUDGET_EXCEEDED's instruction */
  const float* constants;   /* 4 floats per constant register of the module */
  void* textures;           /* passed to runtime->sample */
  uint64_t budget;          /* instructions one gang may dispatch */
  /* Counters the run adds to (smash::Stats). */
  uint64_t gangs;
  uint64_t instructions;
  uint64_t lane_instructions;
  uint64_t lanes_killed;
  uint64_t texture_lookups;
} smash_native_run;

typedef int (*smash_native_run_fn)(const smash_native_runtime* runtime, smash_native_run* run);

typedef struct smash_native_level {
  uint32_t level;
  uint32_t inputs, outputs; /* registers */
  uint32_t constants;       /* constant registers of the module */
  /* By precision mode, in the order of formats::modes::Mode (reference,
   * accurate, fast, half); NULL for a mode the object was built without. */
  smash_native_run_fn run[4];
} smash_native_level;

typedef struct smash_native_program {
  uint32_t abi_version;        /* SMASH_NATIVE_ABI_VERSION */
  uint32_t gang;               /* lanes per gang */
  const char* emitter_version; /* the emitter that wrote the code */
  const char* program_sha256;  /* hex SHA-256 of formats::write_smb(module) */
  const char* isa;             /* "x86-64" or "x86-64-avx2" */
  uint32_t level_count;
  const smash_native_level* levels;
} smash_native_program;

/* The object's one export (SMASH_NATIVE_ENTRY). The runtime table must
 * outlive every call of the object's functions. */
typedef const smash_native_program* (*smash_native_entry_fn)(const smash_native_runtime* runtime);

#ifdef __cplusplus
}
#endif

#endif /* FORMATS_NATIVE_ABI_H */
