/*
 * smash.h: the C ABI of the SMASH machine (libsmash.so).
 *
 * A host written in C, or in any language with a C FFI (Python through
 * ctypes, ...), loads an artifact pair NAME.smb + NAME.json, sets attributes
 * and binds textures by the names the artifact declares, sends geometry and
 * reads back the framebuffer or writes it as an image.
 *
 * Rules of the ABI
 *  - Every function that can fail returns a smash_status. SMASH_OK is 0; any
 *    other value is an error, and a message naming what failed, where, and
 *    what to do is available from smash_last_global_error() (the last
 *    failure on the calling thread, whatever the call: always the message of
 *    the call that just failed on this thread) and smash_last_error(ctx) (the
 *    last failure on the context, whichever thread made it).
 *    smash_last_global_error's message stays valid until the thread's next
 *    failing call. smash_last_error(ctx) may be called from any thread, even
 *    while another thread is inside a call on ctx: it returns a copy owned by
 *    the calling thread, valid until that thread calls smash_last_error again.
 *  - No C++ exception ever crosses the ABI.
 *  - Handles are opaque tokens, never pointers the caller may dereference. A
 *    NULL handle gives SMASH_ERROR_INVALID_ARGUMENT; a handle that was
 *    destroyed (or never created, or of the other kind) gives
 *    SMASH_ERROR_INVALID_HANDLE. Handle values are never reused.
 *  - After any error the context is left usable, in the state it had before
 *    the failing call (a draw that fails half way may have written part of
 *    the framebuffer; one whose engine is unavailable writes nothing).
 *  - Contexts are independent: two contexts may be used from two threads at
 *    once. Calls on one context must not overlap: a call made while another
 *    thread is inside a call on the same context is refused at once with
 *    SMASH_ERROR_BUSY (nothing is changed; the message is the calling
 *    thread's, smash_last_global_error), never left to race or to wait.
 *    A context may move between threads between calls. A texture is an image shared by every context it is
 *    bound to: do not modify it (smash_texture_write) while another thread
 *    draws with it.
 *  - Arrays of values are float; matrices are 16 (4x4) or 12 (3x4 affine)
 *    values, row-major. Images are rows top to bottom.
 */
#ifndef SMASH_SMASH_H
#define SMASH_SMASH_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#ifdef SMASH_BUILDING_LIBRARY
#define SMASH_API __declspec(dllexport)
#else
#define SMASH_API __declspec(dllimport)
#endif
#elif defined(__GNUC__) || defined(__clang__)
#define SMASH_API __attribute__((visibility("default")))
#else
#define SMASH_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* SMASH_VERSION_MAJOR, _MINOR, _PATCH and SMASH_VERSION_STRING: generated
 * from the project's VERSION file (installed beside this header). */
#include "smash/version.h"
/* Incremented on every incompatible change of this header. */
#define SMASH_ABI_VERSION 1

/* Opaque handles. */
typedef struct smash_context smash_context;
typedef struct smash_texture smash_texture;

/* Status codes. The values are fixed: hosts may store and compare them.
 * Every enum has a *_MAX_ENUM member so that it is 32 bits wide; a value
 * outside an enum's listed members gives SMASH_ERROR_INVALID_ARGUMENT. */
typedef enum smash_status {
  SMASH_OK = 0,
  SMASH_ERROR_INVALID_HANDLE = 1,   /* destroyed, unknown or wrong-kind handle */
  SMASH_ERROR_INVALID_ARGUMENT = 2, /* NULL pointer, bad value, wrong count or size */
  SMASH_ERROR_IO = 3,               /* a file cannot be read or written */
  SMASH_ERROR_FORMAT = 4,           /* a malformed .smb, manifest or image */
  SMASH_ERROR_MISMATCH = 5,         /* a manifest that describes another .smb */
  SMASH_ERROR_UNKNOWN_NAME = 6,     /* no attribute, texture or limit of that name */
  SMASH_ERROR_STATE = 7,            /* e.g. a draw without a program or framebuffer */
  SMASH_ERROR_MACHINE = 8,          /* the program failed at run time (instruction budget...) */
  SMASH_ERROR_INTERNAL = 9,         /* a bug in libsmash (or out of memory): please report it */
  SMASH_ERROR_BUSY = 10,            /* another thread is inside a call on the same context */
  SMASH_ERROR_BUDGET = 11,          /* a budget of the context exceeded (smash_set_budget) */
  SMASH_ERROR_CANCELLED = 12,       /* a draw cancelled by its progress callback */
  SMASH_STATUS_MAX_ENUM = 0x7FFFFFFF
} smash_status;

typedef enum smash_precision {
  SMASH_PRECISION_REFERENCE = 0, /* every op in fp64: the ground truth */
  SMASH_PRECISION_ACCURATE = 1,  /* fp32, transcendentals within documented bounds */
  SMASH_PRECISION_FAST = 2,      /* fp32, cheap approximations, flush to zero */
  SMASH_PRECISION_HALF = 3,      /* fp16 storage of temporaries and outputs */
  SMASH_PRECISION_MAX_ENUM = 0x7FFFFFFF
} smash_precision;

/* Which engine runs the programs (smash_set_engine, docs/engine.md). */
typedef enum smash_engine {
  SMASH_ENGINE_AUTO = 0,        /* the fastest available for the program (today the interpreter) */
  SMASH_ENGINE_INTERPRETER = 1, /* always the interpreter */
  SMASH_ENGINE_NATIVE = 2,      /* native code built per program; a draw fails where there is none */
  SMASH_ENGINE_MAX_ENUM = 0x7FFFFFFF
} smash_engine;

typedef enum smash_primitive {
  SMASH_TRIANGLES = 0,
  SMASH_TRIANGLE_STRIP = 1,
  SMASH_TRIANGLE_FAN = 2,
  SMASH_PRIMITIVE_MAX_ENUM = 0x7FFFFFFF
} smash_primitive;

typedef enum smash_depth_test {
  SMASH_DEPTH_OFF = 0,
  SMASH_DEPTH_LESS = 1,
  SMASH_DEPTH_LESS_EQUAL = 2,
  SMASH_DEPTH_ALWAYS = 3,
  SMASH_DEPTH_TEST_MAX_ENUM = 0x7FFFFFFF
} smash_depth_test;

typedef enum smash_cull {
  SMASH_CULL_NONE = 0,
  SMASH_CULL_BACK = 1,
  SMASH_CULL_FRONT = 2,
  SMASH_CULL_MAX_ENUM = 0x7FFFFFFF
} smash_cull;

typedef enum smash_texture_target {
  SMASH_TEXTURE_1D = 0,
  SMASH_TEXTURE_2D = 1,
  SMASH_TEXTURE_3D = 2,
  SMASH_TEXTURE_CUBE = 3,
  SMASH_TEXTURE_TARGET_MAX_ENUM = 0x7FFFFFFF
} smash_texture_target;

/* Storage of texels; u8 and u16 read back as 0..1. */
typedef enum smash_texel_format {
  SMASH_TEXEL_U8 = 0,
  SMASH_TEXEL_U16 = 1,
  SMASH_TEXEL_F16 = 2,
  SMASH_TEXEL_F32 = 3,
  SMASH_TEXEL_FORMAT_MAX_ENUM = 0x7FFFFFFF
} smash_texel_format;

typedef enum smash_filter {
  SMASH_FILTER_NEAREST = 0,
  SMASH_FILTER_LINEAR = 1,
  SMASH_FILTER_MAX_ENUM = 0x7FFFFFFF
} smash_filter;
typedef enum smash_mip_filter {
  SMASH_MIP_NONE = 0,
  SMASH_MIP_NEAREST = 1,
  SMASH_MIP_LINEAR = 2,
  SMASH_MIP_FILTER_MAX_ENUM = 0x7FFFFFFF
} smash_mip_filter;
typedef enum smash_wrap {
  SMASH_WRAP_REPEAT = 0,
  SMASH_WRAP_CLAMP = 1,
  SMASH_WRAP_MIRROR = 2,
  SMASH_WRAP_MAX_ENUM = 0x7FFFFFFF
} smash_wrap;

/* Options of a new context; smash_options_init fills in the defaults. */
typedef struct smash_options {
  smash_precision precision;   /* default SMASH_PRECISION_ACCURATE */
  uint32_t threads;            /* default 1; 0 = every core */
  uint64_t instruction_budget; /* per lane and program run; default 2^20 */
  int32_t debug;               /* nonzero: check every vertex against the input layout */
  int32_t stats;               /* nonzero: gather statistics (smash_get_stats) */
} smash_options;

/* How a bound texture is sampled; smash_sampler_init fills in the defaults
 * (linear, linear, no MIP filtering, repeat on every axis). */
typedef struct smash_sampler {
  smash_filter mag;
  smash_filter min;
  smash_mip_filter mip;
  smash_wrap wrap[3]; /* s, t, r */
} smash_sampler;

/* Counters of the draws since the context was created (options.stats).
 * Its layout is fixed by SMASH_ABI_VERSION 1; what came later has calls of
 * its own: smash_get_level_stats (any number of levels) and
 * smash_get_indices_referenced. */
typedef struct smash_stats {
  uint64_t vertices;        /* vertices shaded: smash_draw_elements shades each distinct index once per draw */
  uint64_t triangles;
  uint64_t instructions[2]; /* lane-instructions of levels 0 and 1 (smash_get_level_stats: every level) */
  uint64_t fragments_shaded;
  uint64_t fragments_killed;
  uint64_t fragments_written;
  uint64_t helper_lanes;
  uint64_t texture_lookups;
} smash_stats;

/* Counters of one level of the programs drawn (smash_get_level_stats). */
typedef struct smash_level_stats {
  uint64_t invocations;     /* lanes run: vertices shaded at level 0, fragment lanes (helpers included) at 1 */
  uint64_t instructions;    /* lane-instructions */
  uint64_t texture_lookups; /* lanes active at a lookup, summed */
} smash_level_stats;

/* ---- library ------------------------------------------------------------ */

/* "MAJOR.MINOR.PATCH" of the library (static storage). */
SMASH_API const char* smash_version(void);
/* SMASH_ABI_VERSION the library was built with. */
SMASH_API uint32_t smash_abi_version(void);
/* "SMASH_OK", "SMASH_ERROR_IO", ... ("SMASH_ERROR_?" for other values). */
SMASH_API const char* smash_status_name(smash_status status);
/* The message of the last failing call on this thread ("" if none). */
SMASH_API const char* smash_last_global_error(void);

SMASH_API void smash_options_init(smash_options* options);
SMASH_API void smash_sampler_init(smash_sampler* sampler);

/* ---- contexts ----------------------------------------------------------- */

/* options may be NULL (defaults). */
SMASH_API smash_status smash_context_create(const smash_options* options, smash_context** out);
/* Destroys the context (NULL: no-op, SMASH_OK). Textures bound to it live on. */
SMASH_API smash_status smash_context_destroy(smash_context* ctx);
/* The message of the last failing call on ctx ("" if none). For a NULL or
 * dead handle: the thread's last error (smash_last_global_error). */
SMASH_API const char* smash_last_error(const smash_context* ctx);

/* Loads and binds an artifact. json_path may be NULL: then NAME.json beside
 * NAME.smb is checked against the .smb if it exists. A manifest that does not
 * describe the .smb gives SMASH_ERROR_MISMATCH; a missing file SMASH_ERROR_IO;
 * a malformed one SMASH_ERROR_FORMAT. Attributes are reset to the
 * artifact's defaults. On failure the previous program stays bound. */
SMASH_API smash_status smash_load(smash_context* ctx, const char* smb_path, const char* json_path);

/* The limits smash_load enforces on the .smb files it reads (docs/limits.md),
 * so a hostile file cannot make the library allocate without bound. They
 * belong to the context: each context starts with the defaults, and a
 * change applies to its later smash_load calls (the bound program stays).
 * `name` is a field of formats::Limits, as `shc --limit NAME=VALUE` names it:
 *   max_file_bytes     the whole .smb (default 64 MiB; 1 to 2^40)
 *   max_section_bytes  one section's payload (default 16 MiB)
 *   max_instructions   per program (default 65536)
 *   max_temps          temporaries per program (default 4096)
 *   max_constants      constant registers (default 16384)
 *   max_texture_units  (default 32)
 *   max_string_bytes   names, producer, file paths (default 4096)
 *   max_attributes     (default 16384)
 *   max_debug_entries  debug files and entries (default 2^20)
 * (the 32-bit ones take 1 to 2^32 - 1). An unknown name gives
 * SMASH_ERROR_UNKNOWN_NAME, a value out of range
 * SMASH_ERROR_INVALID_ARGUMENT; the message lists the names (resp. gives
 * the range) and the limits stay as they were. A file over a limit makes
 * smash_load fail with SMASH_ERROR_FORMAT and a message naming the rule
 * [limit-exceeded] (or [string-length]). */
SMASH_API smash_status smash_set_limit(smash_context* ctx, const char* name, uint64_t value);
/* The context's current value of the limit `name` (errors as above). */
SMASH_API smash_status smash_get_limit(smash_context* ctx, const char* name, uint64_t* value);
/* The name of limit `index`, 0, 1, ... (static storage); NULL past the last:
 * a host can enumerate the limits without knowing them. */
SMASH_API const char* smash_limit_name(uint32_t index);

/* The attributes the bound program declares, in declaration order. *name
 * stays valid until the next smash_load or smash_context_destroy. value_count
 * is the count smash_set_attribute expects (1..4, 12 or 16); hidden
 * attributes are computed by the program and cannot be set. Any out pointer
 * but name may be NULL. */
SMASH_API smash_status smash_attribute_count(smash_context* ctx, uint32_t* count);
SMASH_API smash_status smash_attribute_info(smash_context* ctx, uint32_t index, const char** name,
                                            uint32_t* value_count, int32_t* hidden);
/* The textures the bound program declares. */
SMASH_API smash_status smash_texture_binding_count(smash_context* ctx, uint32_t* count);
SMASH_API smash_status smash_texture_binding_info(smash_context* ctx, uint32_t index, const char** name,
                                                  smash_texture_target* target, uint32_t* channels);

/* Sets an attribute by name: `count` values (a tuple's components, or 16 /
 * 12 matrix values, row-major). Dependent attributes are recomputed. */
SMASH_API smash_status smash_set_attribute(smash_context* ctx, const char* name, const float* values, size_t count);
/* Reads an attribute: its value count goes to *count, its values to out
 * (capacity floats). out == NULL with capacity 0 only queries *count; a
 * capacity too small gives SMASH_ERROR_INVALID_ARGUMENT (and *count). */
SMASH_API smash_status smash_get_attribute(smash_context* ctx, const char* name, float* out, size_t capacity,
                                           size_t* count);

/* ---- textures ----------------------------------------------------------- */

/* A 2D texture of width x height texels of `channels` (1..4) components.
 * texels: width * height * channels floats, rows top to bottom (u8/u16
 * formats quantize 0..1), or NULL for zeros. */
SMASH_API smash_status smash_texture_create(uint32_t width, uint32_t height, uint32_t channels,
                                            smash_texel_format format, const float* texels, smash_texture** out);
/* Any target: 1D (height = depth = 1), 2D (depth 1), 3D, cube (width ==
 * height, depth 6: faces +x -x +y -y +z -z). texels: w * h * d * channels
 * floats or NULL. */
SMASH_API smash_status smash_texture_create_ex(smash_texture_target target, smash_texel_format format,
                                               uint32_t channels, uint32_t width, uint32_t height, uint32_t depth,
                                               const float* texels, smash_texture** out);
/* Loads an image file (PNG, EXR, TIFF, ... through OpenImageIO). */
SMASH_API smash_status smash_texture_load(const char* path, smash_texture_target target, smash_texture** out);
/* NULL: no-op, SMASH_OK. A texture bound to a context stays bound. */
SMASH_API smash_status smash_texture_destroy(smash_texture* tex);
/* Any out pointer may be NULL. */
SMASH_API smash_status smash_texture_info(smash_texture* tex, smash_texture_target* target,
                                          smash_texel_format* format, uint32_t* channels, uint32_t* width,
                                          uint32_t* height, uint32_t* depth);
/* Level-0 texels, w * h * d * channels floats (the exact count). */
SMASH_API smash_status smash_texture_write(smash_texture* tex, const float* texels, size_t count);
SMASH_API smash_status smash_texture_read(smash_texture* tex, float* out, size_t count);
/* Writes level 0 as an image file (format from the extension). */
SMASH_API smash_status smash_texture_save(smash_texture* tex, const char* path);

/* Binds tex to the program's texture `name`. sampler may be NULL (defaults). */
SMASH_API smash_status smash_bind_texture(smash_context* ctx, const char* name, smash_texture* tex,
                                          const smash_sampler* sampler);

/* ---- render state ------------------------------------------------------- */

SMASH_API smash_status smash_set_framebuffer(smash_context* ctx, uint32_t width, uint32_t height);
SMASH_API smash_status smash_framebuffer_size(smash_context* ctx, uint32_t* width, uint32_t* height);
/* Clears color to rgba (NULL: 0 0 0 1) and depth to 1. */
SMASH_API smash_status smash_clear(smash_context* ctx, const float rgba[4]);
SMASH_API smash_status smash_set_depth_test(smash_context* ctx, smash_depth_test test);
SMASH_API smash_status smash_set_cull(smash_context* ctx, smash_cull cull);
SMASH_API smash_status smash_set_precision(smash_context* ctx, smash_precision precision);
/* The engine of the later draws; default SMASH_ENGINE_AUTO. Any listed value
 * is accepted (SMASH_ENGINE_NATIVE too): native code belongs to a program,
 * so it is the draw that needs it which fails, with SMASH_ERROR_STATE and a
 * message naming the program and level ("no trusted native code for
 * program ..." and why: no object in the per-user cache, an untrusted
 * cache folder), before it writes any pixel. SMASH_ENGINE_AUTO runs native
 * code where the program has trusted native code (shc native / shc build
 * put it in the per-user cache, docs/native.md) and the interpreter
 * otherwise. A value outside the enum gives SMASH_ERROR_INVALID_ARGUMENT. */
SMASH_API smash_status smash_set_engine(smash_context* ctx, smash_engine engine);
SMASH_API smash_status smash_get_engine(smash_context* ctx, smash_engine* out);
/* The native object later draws take their native code from, instead of
 * the per-user cache (docs/native.md): a file `shc native -o` wrote, which
 * the host vouches for; it must hold the bound program's code. NULL or ""
 * goes back to the cache. Nothing is loaded until a draw needs it. */
SMASH_API smash_status smash_set_native_object(smash_context* ctx, const char* path);
/* The engine that ran level `level` (0 vertex, 1 fragment) in the last draw
 * that completed since smash_load: SMASH_ENGINE_INTERPRETER or
 * SMASH_ENGINE_NATIVE, never AUTO (AUTO reports what it picked). Before such
 * a draw: SMASH_ERROR_STATE; another level: SMASH_ERROR_INVALID_ARGUMENT. */
SMASH_API smash_status smash_last_engine(smash_context* ctx, uint32_t level, smash_engine* out);
/* 0 = every core. The image is the same bytes for every thread count. */
SMASH_API smash_status smash_set_threads(smash_context* ctx, uint32_t threads);
SMASH_API smash_status smash_set_instruction_budget(smash_context* ctx, uint64_t budget);

/* ---- drawing ------------------------------------------------------------ */

/* Vertex arrays: params[i] holds components[i] (1..4) floats per vertex for
 * input parameter i of the vertex program, in declaration order (the
 * position last). param_count must equal the program's input count.
 * draw_elements: vertex_count vertices in each array, read through
 * index_count indices (each < vertex_count).
 * draw_arrays: vertices first .. first + count - 1 of each array. */
SMASH_API smash_status smash_draw_elements(smash_context* ctx, smash_primitive primitive, uint32_t param_count,
                                           const float* const* params, const uint32_t* components,
                                           uint32_t vertex_count, const uint32_t* indices, size_t index_count);
SMASH_API smash_status smash_draw_arrays(smash_context* ctx, smash_primitive primitive, uint32_t param_count,
                                         const float* const* params, const uint32_t* components, uint32_t first,
                                         uint32_t count);

/* ---- results ------------------------------------------------------------ */

/* 8-bit RGBA, rows top to bottom: bytes must be exactly width * height * 4.
 * Each channel is round(clamp(v, 0, 1) * 255), the bytes a PNG holds. */
SMASH_API smash_status smash_read_framebuffer(smash_context* ctx, uint8_t* rgba8, size_t bytes);
/* Float RGBA: count must be exactly width * height * 4 (floats, not bytes). */
SMASH_API smash_status smash_read_framebuffer_float(smash_context* ctx, float* rgba, size_t count);
/* Writes the framebuffer as an image, RGB (format from the extension: 8-bit
 * PNG/TIFF/JPEG, float EXR/HDR); written to a temporary and renamed. */
SMASH_API smash_status smash_write_image(smash_context* ctx, const char* path);
/* The same with channels 3 (RGB) or 4 (RGBA). */
SMASH_API smash_status smash_write_image_channels(smash_context* ctx, const char* path, uint32_t channels);

/* Statistics (gathered only with options.stats, or after smash_set_stats). */
SMASH_API smash_status smash_set_stats(smash_context* ctx, int32_t enable);
SMASH_API smash_status smash_get_stats(smash_context* ctx, smash_stats* out);
/* The counters of every level: *count is the number of levels counted (the
 * most levels of any program drawn since the counters started), and level
 * l's are written to levels[l] for l < min(*count, capacity). levels may be
 * NULL when capacity is 0 (to ask for the count). */
SMASH_API smash_status smash_get_level_stats(smash_context* ctx, smash_level_stats* levels, uint32_t capacity,
                                             uint32_t* count);
/* The vertices the primitives referenced: every index of smash_draw_elements,
 * every vertex of smash_draw_arrays. Over smash_stats.vertices (vertices
 * shaded) it is the draws' vertex reuse. */
SMASH_API smash_status smash_get_indices_referenced(smash_context* ctx, uint64_t* out);

/* ---- budgets, progress and cancelling (docs/limits.md, "Budgets") -------- */

/* The context's budgets, by name: "memory_bytes" (the bytes it may hold:
 * framebuffer, depth, bound textures with their MIP chains, a draw's
 * vertices; default 4 GiB, checked before each allocation) and
 * "draw_instructions" (the lane-instructions one draw may run, vertex and
 * fragment levels together; default 2^36; the same count for every thread
 * count and engine). A call that would go over one fails with
 * SMASH_ERROR_BUDGET, its message naming the budget and by how much; a draw
 * over draw_instructions stops part way (the framebuffer then holds a
 * partial image). An unknown name gives SMASH_ERROR_UNKNOWN_NAME, a value
 * outside the range SMASH_ERROR_INVALID_ARGUMENT (the message has both). */
SMASH_API smash_status smash_set_budget(smash_context* ctx, const char* name, uint64_t value);
SMASH_API smash_status smash_get_budget(smash_context* ctx, const char* name, uint64_t* value);
/* The name of budget `index` (0, 1, ...), NULL past the last. */
SMASH_API const char* smash_budget_name(uint32_t index);

/* A progress callback: called during each draw on the thread that called the
 * draw, with the work items done and in all (framebuffer tiles, or triangles
 * when one rasterizer runs): first with done = 0 before any fragment is
 * shaded, then between fragment batches (and while that thread waits for the
 * others) at most about 20 times a second, and last with done == total when
 * the draw's work is done (its answer then is ignored). Return 0 to go on, anything else to
 * cancel: the draw stops at the next batch of every thread and returns
 * SMASH_ERROR_CANCELLED; the framebuffer then holds a partial image (each
 * pixel as it was before the draw, or as some of the draw's fragments left
 * it), and the context stays usable. The callback must not call functions on
 * the same context (they would return SMASH_ERROR_BUSY). */
typedef int (*smash_progress_fn)(void* user, uint64_t done, uint64_t total);
/* Sets the context's callback (NULL: none); `user` is passed back as is. */
SMASH_API smash_status smash_set_progress_callback(smash_context* ctx, smash_progress_fn callback, void* user);
/* ---- shader traces (docs/debugging.md) ---------------------------------- */

/* "none" for an argument of smash_trace_pixel. */
#define SMASH_TRACE_NONE 0xFFFFFFFFu

typedef enum smash_trace_format {
  SMASH_TRACE_JSON = 0,   /* data: the keys docs/debugging.md describes */
  SMASH_TRACE_TEXT = 1,   /* readable: every instruction with its C++ line and values */
  SMASH_TRACE_SOURCE = 2, /* grouped by C++ line, with the source text when the file can be read */
  SMASH_TRACE_FORMAT_MAX_ENUM = 0x7FFFFFFF
} smash_trace_format;

/* Starts a shader trace: the later draws record every fragment rasterized
 * at pixel (x, y) (rows from the top) and vertex `vertex` (the arrays'
 * index) of the first draw that references it; SMASH_TRACE_NONE for the
 * pixel's x and y, or for the vertex, traces none. The draws render the
 * same bits as untraced ones; each traced fragment's quad is run once more
 * by the interpreter (whose bits every engine equals), so a traced draw is
 * slower only where it meets the pixel. A new call drops an earlier trace. */
SMASH_API smash_status smash_trace_pixel(smash_context* ctx, uint32_t x, uint32_t y, uint32_t vertex);
/* Ends the trace and gives what the draws recorded since smash_trace_pixel
 * in `format`: per fragment (draw, triangle) the inputs by name, every
 * instruction run with its C++ file:line, the values it wrote and whether
 * the lane was active, the loops' iteration counts, the outputs and the
 * fragment's fate (written, killed, depth test failed). *text stays valid
 * until the next smash_trace_result on ctx or smash_context_destroy.
 * Without a trace started: SMASH_ERROR_STATE. */
SMASH_API smash_status smash_trace_result(smash_context* ctx, smash_trace_format format, const char** text);
/* ---- scenes (docs/scene.md) ------------------------------------------------ */

/* Loads the scene file `scene_path` (a JSON file naming an artifact, its
 * attribute values, textures, meshes and render state; paths in it are
 * relative to it) and renders it with ctx, as `shc render` does: binds the
 * scene's program (as smash_load does; the context's limits apply to its
 * artifact), sets the framebuffer to the scene's resolution, or to width x
 * height when both are nonzero, sets the render state, attributes and
 * textures, clears and draws every object. The scene's precision and
 * threads, where it gives them, become the context's. Afterwards the
 * framebuffer is read or written as after any draw. Everything is checked
 * before anything is drawn: a mistake in the scene gives
 * SMASH_ERROR_FORMAT with the message "SCENE: JSON-POINTER: what to do", a
 * scene file that cannot be read SMASH_ERROR_IO, and ctx is then unchanged. */
SMASH_API smash_status smash_render_scene(smash_context* ctx, const char* scene_path, uint32_t width,
                                          uint32_t height);
/* smash_render_scene at the scene's resolution, then writes the image (RGB,
 * format from the extension) to image_path; NULL: where `shc render SCENE`
 * writes it, the scene's "output" (which must lie inside the scene file's
 * folder, else SMASH_ERROR_FORMAT naming /output, and nothing is rendered)
 * or else the scene file with .png. */
SMASH_API smash_status smash_render_scene_to_file(smash_context* ctx, const char* scene_path, const char* image_path);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* SMASH_SMASH_H */
