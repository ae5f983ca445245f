// The C ABI of smash.h over smash::Context and smash::Texture.
//
// Every entry point runs its body inside guard(), which catches every
// exception and turns it into a status code and a message (per context, and
// the calling thread's last error). Handles are tokens (a counter, never an
// address) looked up in a mutex-guarded registry, so a destroyed or forged
// handle is reported as SMASH_ERROR_INVALID_HANDLE and never dereferenced;
// the registry holds shared_ptrs, so an object lives until its last use
// ends even if another thread destroys its handle meanwhile.
#include "smash/smash.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <new>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "formats/error.h"
#include "formats/file_io.h"
#include "formats/limits.h"
#include "formats/manifest.h"
#include "formats/smb.h"
#include "smash/context.h"
#include "smash/machine_error.h"
#include "smash/scene.h"
#include "smash/texture.h"

namespace {

// ---- errors -----------------------------------------------------------------

// A failure detected by the C layer itself, with its status.
struct Failure {
  smash_status status;
  std::string message;
};

[[noreturn]] void fail(smash_status status, std::string message) { throw Failure{status, std::move(message)}; }

thread_local std::string t_last_error;
// What smash_last_error(ctx) returned last on this thread: a copy of the
// context's message, so another thread failing on the context meanwhile
// cannot change or free what the caller is reading.
thread_local std::string t_last_error_copy;

// ---- objects and the registry -------------------------------------------------

enum class Kind : uint8_t { Context, Texture };

struct ContextObject {
  explicit ContextObject(const smash::ContextOptions& o) : ctx(o) {}
  // Held for the whole of a call on this context. A call that finds it held
  // is refused (SMASH_ERROR_BUSY) rather than waiting or racing.
  std::mutex mutex;
  smash::Context ctx;
  formats::Limits limits;  // what smash_load enforces (smash_set_limit)
  // The last failure on this context. Guarded by its own lock, never held
  // for long, so smash_last_error can read it while a call runs.
  std::mutex error_mutex;
  std::string error;
  std::string trace_text;  // smash_trace_result's text, valid until the next one
};

struct TextureObject {
  std::mutex mutex;
  smash::Texture texture;
};

struct Entry {
  Kind kind;
  std::shared_ptr<ContextObject> context;
  std::shared_ptr<TextureObject> texture;
};

struct Registry {
  std::mutex mutex;
  std::unordered_map<uintptr_t, Entry> live;
  uintptr_t next = 0;
};

// Never destroyed: a host may destroy handles from static destructors.
Registry& registry() {
  static Registry* r = new Registry;
  return *r;
}

uintptr_t add(Entry e) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  uintptr_t id = (++r.next) << 4;  // nonzero, never reused, looks aligned
  r.live.emplace(id, std::move(e));
  return id;
}

const char* kind_name(Kind k) { return k == Kind::Context ? "context" : "texture"; }

Entry find(const void* handle, Kind kind, const char* what) {
  if (!handle) fail(SMASH_ERROR_INVALID_ARGUMENT, std::string(what) + " is NULL; pass a handle from smash_" +
                                                       kind_name(kind) + "_create");
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  auto it = r.live.find(reinterpret_cast<uintptr_t>(handle));
  if (it == r.live.end())
    fail(SMASH_ERROR_INVALID_HANDLE, std::string(what) + " is not a live " + kind_name(kind) +
                                         " handle (destroyed, or never created); create a new one");
  if (it->second.kind != kind)
    fail(SMASH_ERROR_INVALID_HANDLE, std::string(what) + " is a " + kind_name(it->second.kind) + " handle, not a " +
                                         kind_name(kind) + " handle");
  return it->second;
}

bool remove(const void* handle, Kind kind, const char* what) {
  Entry e = find(handle, kind, what);  // keeps the object alive until we return
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.live.erase(reinterpret_cast<uintptr_t>(handle)) == 1;
}

// ---- the guard -------------------------------------------------------------

smash_status status_of_format_error(const formats::FormatError& e) {
  const std::string& rule = e.rule();
  if (rule == "file-read" || rule == "file-write" || rule == "file-not-regular") return SMASH_ERROR_IO;
  if (rule == "manifest-hash-mismatch" || rule == "manifest-field-mismatch") return SMASH_ERROR_MISMATCH;
  return SMASH_ERROR_FORMAT;
}

// Records a failure: on the thread, and on the context if there is one.
smash_status record(ContextObject* obj, smash_status status, const char* fn, const std::string& message) noexcept {
  try {
    std::string m = std::string(fn) + ": " + message;
    if (obj) {
      std::lock_guard<std::mutex> lock(obj->error_mutex);
      obj->error = m;
    }
    t_last_error = std::move(m);
  } catch (...) {  // out of memory while building the message
  }
  return status;
}

// Runs body() and maps every exception it throws to a status. `draw` marks
// the calls that run programs, where a texture error means missing state.
template <class Body>
smash_status guard(const char* fn, ContextObject* obj, Body&& body, bool draw = false) noexcept {
  try {
    body();
    return SMASH_OK;
  } catch (const Failure& f) {
    return record(obj, f.status, fn, f.message);
  } catch (const formats::FormatError& e) {
    return record(obj, status_of_format_error(e), fn, e.what());
  } catch (const smash::EngineUnavailable& e) {
    // The program did not fail: the context's engine choice does not fit
    // it, which the host changes (smash_set_engine) like any other state.
    return record(obj, SMASH_ERROR_STATE, fn, e.what());
  } catch (const smash::MachineError& e) {
    return record(obj, SMASH_ERROR_MACHINE, fn, e.what());
  } catch (const smash::TextureError& e) {
    return record(obj, draw ? SMASH_ERROR_STATE : SMASH_ERROR_INVALID_ARGUMENT, fn, e.what());
  } catch (const smash::BudgetExceeded& e) {
    return record(obj, SMASH_ERROR_BUDGET, fn, e.what());
  } catch (const smash::DrawCancelled& e) {
    return record(obj, SMASH_ERROR_CANCELLED, fn, e.what());
  } catch (const smash::ApiError& e) {
    return record(obj, SMASH_ERROR_INVALID_ARGUMENT, fn, e.what());
  } catch (const std::bad_alloc&) {
    return record(obj, SMASH_ERROR_INTERNAL, fn, "out of memory; free memory or render a smaller image");
  } catch (const std::invalid_argument& e) {
    return record(obj, SMASH_ERROR_INVALID_ARGUMENT, fn, e.what());
  } catch (const std::exception& e) {
    return record(obj, SMASH_ERROR_INTERNAL, fn,
                  std::string("internal error: ") + e.what() + "; this is a libsmash bug, please report it");
  } catch (...) {
    return record(obj, SMASH_ERROR_INTERNAL, fn, "internal error: unknown exception; please report it");
  }
}

// An entry point on a context: finds it (without a context to blame if the
// handle is bad), takes it for the call, runs body(object) (the C layer's
// state of the context too: its limits). Calls on one context must not
// overlap: one that finds another thread's call in progress is refused with
// SMASH_ERROR_BUSY, recorded on the calling thread only (the context's
// message belongs to the call in progress).
template <class Body>
smash_status with_context_object(const char* fn, smash_context* handle, Body&& body, bool draw = false) noexcept {
  std::shared_ptr<ContextObject> obj;
  smash_status st = guard(fn, nullptr, [&] { obj = find(handle, Kind::Context, "the context").context; });
  if (st != SMASH_OK) return st;
  std::unique_lock<std::mutex> lock(obj->mutex, std::try_to_lock);
  if (!lock.owns_lock())
    return record(nullptr, SMASH_ERROR_BUSY, fn,
                  "the context is in use by another thread (a call on it has not returned); calls on one context "
                  "must not overlap: wait for that call to return, or give each thread its own context");
  return guard(fn, obj.get(), [&] { body(*obj); }, draw);
}

// The same for the calls that need only the machine: body(ctx).
template <class Body>
smash_status with_context(const char* fn, smash_context* handle, Body&& body, bool draw = false) noexcept {
  return with_context_object(fn, handle, [&](ContextObject& o) { body(o.ctx); }, draw);
}

template <class Body>
smash_status with_texture(const char* fn, smash_texture* handle, Body&& body) noexcept {
  return guard(fn, nullptr, [&] {
    std::shared_ptr<TextureObject> obj = find(handle, Kind::Texture, "the texture").texture;
    std::lock_guard<std::mutex> lock(obj->mutex);
    body(obj->texture);
  });
}

// ---- argument checks ---------------------------------------------------------

void need(const void* p, const char* what) {
  if (!p) fail(SMASH_ERROR_INVALID_ARGUMENT, std::string(what) + " is NULL");
}

std::string need_string(const char* s, const char* what) {
  need(s, what);
  return std::string(s);
}

// A file over a limit is refused like a malformed one (SMASH_ERROR_FORMAT);
// the message adds how a host that trusts the file can load it (`limit`:
// the one exceeded, when the caller knows it).
[[noreturn]] void fail_limit(const formats::FormatError& e, const char* limit) {
  fail(SMASH_ERROR_FORMAT, std::string(e.what()) +
                               (limit ? std::string("; to load it anyway, raise ") + limit + " with smash_set_limit"
                                      : std::string("; smash_set_limit changes the limits of this context's loads")) +
                               " (docs/limits.md)");
}

void require_program(const smash::Context& ctx) {
  if (!ctx.has_program()) fail(SMASH_ERROR_STATE, "no program is loaded; call smash_load first");
}

const formats::AttributeBinding& find_attribute(const smash::Context& ctx, const std::string& name) {
  require_program(ctx);
  for (const auto& a : ctx.module().attributes)
    if (a.name == name) return a;
  std::string known;
  for (const auto& a : ctx.module().attributes)
    if (!a.hidden) known += (known.empty() ? "'" : ", '") + a.name + "'";
  fail(SMASH_ERROR_UNKNOWN_NAME, "the program has no attribute named '" + name + "' (its attributes: " +
                                     (known.empty() ? std::string("none") : known) + ")");
}

const formats::TextureBinding& find_texture(const smash::Context& ctx, const std::string& name) {
  require_program(ctx);
  for (const auto& t : ctx.module().textures)
    if (t.name == name) return t;
  std::string known;
  for (const auto& t : ctx.module().textures) known += (known.empty() ? "'" : ", '") + t.name + "'";
  fail(SMASH_ERROR_UNKNOWN_NAME, "the program has no texture named '" + name + "' (its textures: " +
                                     (known.empty() ? std::string("none") : known) + ")");
}

uint32_t value_count(const formats::AttributeBinding& a) {
  return a.kind == formats::AttributeKind::Tuple ? a.components : 16u;
}

// The bits of an enum a host passed, read without loading an enum value
// (a C host may pass any int).
template <class E>
int raw(const E& e) {
  static_assert(sizeof(E) == sizeof(int));
  int v;
  std::memcpy(&v, &e, sizeof v);
  return v;
}

template <class E, class C>
E checked_enum(const C& c_value, int count, const char* what) {
  int value = raw(c_value);
  if (value < 0 || value >= count)
    fail(SMASH_ERROR_INVALID_ARGUMENT,
         std::string(what) + " " + std::to_string(value) + " is not one of 0.." + std::to_string(count - 1));
  return static_cast<E>(value);
}

smash::Sampler to_sampler(const smash_sampler* s) {
  smash::Sampler out;
  if (!s) return out;
  out.mag = checked_enum<smash::Filter>(s->mag, 2, "sampler mag filter");
  out.min = checked_enum<smash::Filter>(s->min, 2, "sampler min filter");
  out.mip = checked_enum<smash::MipFilter>(s->mip, 3, "sampler mip filter");
  for (int i = 0; i < 3; ++i) out.wrap[size_t(i)] = checked_enum<smash::Wrap>(s->wrap[i], 3, "sampler wrap mode");
  return out;
}

// Every level-0 texel of t, `channels` floats each, in image order.
size_t texel_value_count(const smash::Texture& t) {
  return size_t(t.width()) * t.height() * t.depth() * t.channels();
}

void write_texels(smash::Texture& t, const float* texels, size_t count) {
  size_t need_count = texel_value_count(t);
  if (count != need_count)
    fail(SMASH_ERROR_INVALID_ARGUMENT, std::to_string(count) + " values given; the " + std::to_string(t.width()) +
                                           "x" + std::to_string(t.height()) + "x" + std::to_string(t.depth()) +
                                           " texture of " + std::to_string(t.channels()) + " channels needs " +
                                           std::to_string(need_count));
  need(texels, "texels");
  uint32_t ch = t.channels();
  size_t i = 0;
  for (uint32_t z = 0; z < t.depth(); ++z)
    for (uint32_t y = 0; y < t.height(); ++y)
      for (uint32_t x = 0; x < t.width(); ++x) {
        std::array<float, 4> v = {0, 0, 0, 1};
        for (uint32_t c = 0; c < ch; ++c) v[c] = texels[i++];
        t.set_texel(x, y, z, v);
      }
}

smash_texture* new_texture(smash::Texture t) {
  auto obj = std::make_shared<TextureObject>();
  obj->texture = std::move(t);
  return reinterpret_cast<smash_texture*>(add(Entry{Kind::Texture, nullptr, std::move(obj)}));
}

smash::Context::VertexArrays vertex_arrays(uint32_t param_count, const float* const* params,
                                           const uint32_t* components, uint64_t vertex_count) {
  if (param_count == 0) fail(SMASH_ERROR_INVALID_ARGUMENT, "param_count is 0; give at least the position array");
  need(params, "params");
  need(components, "components");
  smash::Context::VertexArrays a;
  for (uint32_t p = 0; p < param_count; ++p) {
    if (components[p] < 1 || components[p] > 4)
      fail(SMASH_ERROR_INVALID_ARGUMENT, "components[" + std::to_string(p) + "] is " + std::to_string(components[p]) +
                                             "; each parameter has 1 to 4 components");
    if (!params[p] && vertex_count > 0) fail(SMASH_ERROR_INVALID_ARGUMENT, "params[" + std::to_string(p) + "] is NULL");
    a.params.emplace_back(params[p], size_t(vertex_count) * components[p]);
    a.components.push_back(components[p]);
  }
  return a;
}

void check_inputs(const smash::Context& ctx, uint32_t param_count) {
  require_program(ctx);
  const auto& levels = ctx.module().levels;
  if (levels.empty()) fail(SMASH_ERROR_STATE, "the program has no vertex level");
  size_t inputs = levels[0].inputs.params.size();
  if (param_count != inputs)
    fail(SMASH_ERROR_INVALID_ARGUMENT, std::to_string(param_count) + " parameter arrays given; the vertex program has " +
                                           std::to_string(inputs) + " inputs (the position last)");
  if (ctx.framebuffer().width() == 0) fail(SMASH_ERROR_STATE, "no framebuffer; call smash_set_framebuffer first");
}

void check_framebuffer_size(const smash::Context& ctx, size_t given, const char* unit) {
  const smash::Framebuffer& fb = ctx.framebuffer();
  if (fb.width() == 0) fail(SMASH_ERROR_STATE, "no framebuffer; call smash_set_framebuffer first");
  size_t needed = size_t(fb.width()) * fb.height() * 4;
  if (given != needed)
    fail(SMASH_ERROR_INVALID_ARGUMENT, std::to_string(given) + " " + unit + " given; the " + std::to_string(fb.width()) +
                                           "x" + std::to_string(fb.height()) + " RGBA framebuffer needs exactly " +
                                           std::to_string(needed) + " " + unit);
}

}  // namespace

// ---- library ------------------------------------------------------------------

extern "C" {

SMASH_API const char* smash_version(void) { return SMASH_VERSION_STRING; }
SMASH_API uint32_t smash_abi_version(void) { return SMASH_ABI_VERSION; }

SMASH_API const char* smash_status_name(smash_status status) {
  switch (raw(status)) {
    case SMASH_OK: return "SMASH_OK";
    case SMASH_ERROR_INVALID_HANDLE: return "SMASH_ERROR_INVALID_HANDLE";
    case SMASH_ERROR_INVALID_ARGUMENT: return "SMASH_ERROR_INVALID_ARGUMENT";
    case SMASH_ERROR_IO: return "SMASH_ERROR_IO";
    case SMASH_ERROR_FORMAT: return "SMASH_ERROR_FORMAT";
    case SMASH_ERROR_MISMATCH: return "SMASH_ERROR_MISMATCH";
    case SMASH_ERROR_UNKNOWN_NAME: return "SMASH_ERROR_UNKNOWN_NAME";
    case SMASH_ERROR_STATE: return "SMASH_ERROR_STATE";
    case SMASH_ERROR_MACHINE: return "SMASH_ERROR_MACHINE";
    case SMASH_ERROR_INTERNAL: return "SMASH_ERROR_INTERNAL";
    case SMASH_ERROR_BUSY: return "SMASH_ERROR_BUSY";
    case SMASH_ERROR_BUDGET: return "SMASH_ERROR_BUDGET";
    case SMASH_ERROR_CANCELLED: return "SMASH_ERROR_CANCELLED";
  }
  return "SMASH_ERROR_?";
}

SMASH_API const char* smash_last_global_error(void) { return t_last_error.c_str(); }

SMASH_API void smash_options_init(smash_options* options) {
  if (!options) return;
  smash::ContextOptions d;
  options->precision = static_cast<smash_precision>(d.precision);
  options->threads = d.threads;
  options->instruction_budget = d.instruction_budget;
  options->debug = d.debug ? 1 : 0;
  options->stats = d.stats ? 1 : 0;
}

SMASH_API void smash_sampler_init(smash_sampler* sampler) {
  if (!sampler) return;
  smash::Sampler d;
  sampler->mag = static_cast<smash_filter>(d.mag);
  sampler->min = static_cast<smash_filter>(d.min);
  sampler->mip = static_cast<smash_mip_filter>(d.mip);
  for (int i = 0; i < 3; ++i) sampler->wrap[i] = static_cast<smash_wrap>(d.wrap[size_t(i)]);
}

// ---- contexts -------------------------------------------------------------------

SMASH_API smash_status smash_context_create(const smash_options* options, smash_context** out) {
  return guard("smash_context_create", nullptr, [&] {
    need(out, "out");
    *out = nullptr;
    smash::ContextOptions o;
    if (options) {
      o.precision = checked_enum<smash::Precision>(options->precision, 4, "options.precision");
      if (options->threads > 1024)
        fail(SMASH_ERROR_INVALID_ARGUMENT, "options.threads is " + std::to_string(options->threads) + "; at most 1024");
      o.threads = options->threads;
      if (options->instruction_budget == 0)
        fail(SMASH_ERROR_INVALID_ARGUMENT, "options.instruction_budget is 0; call smash_options_init for the default");
      o.instruction_budget = options->instruction_budget;
      o.debug = options->debug != 0;
      o.stats = options->stats != 0;
    }
    auto obj = std::make_shared<ContextObject>(o);
    *out = reinterpret_cast<smash_context*>(add(Entry{Kind::Context, std::move(obj), nullptr}));
  });
}

SMASH_API smash_status smash_context_destroy(smash_context* ctx) {
  if (!ctx) return SMASH_OK;
  return guard("smash_context_destroy", nullptr, [&] { remove(ctx, Kind::Context, "the context"); });
}

SMASH_API const char* smash_last_error(const smash_context* ctx) {
  try {
    if (!ctx) return t_last_error.c_str();
    std::shared_ptr<ContextObject> obj;
    {
      Registry& r = registry();
      std::lock_guard<std::mutex> lock(r.mutex);
      auto it = r.live.find(reinterpret_cast<uintptr_t>(ctx));
      if (it == r.live.end() || it->second.kind != Kind::Context) return t_last_error.c_str();
      obj = it->second.context;
    }
    // A copy, taken under the message's lock, that only this thread changes.
    std::lock_guard<std::mutex> lock(obj->error_mutex);
    t_last_error_copy = obj->error;
    return t_last_error_copy.c_str();
  } catch (...) {
    return "smash_last_error: cannot read the message";
  }
}

SMASH_API smash_status smash_load(smash_context* ctx, const char* smb_path, const char* json_path) {
  return with_context_object("smash_load", ctx, [&](ContextObject& obj) {
    smash::Context& c = obj.ctx;
    std::string smb = need_string(smb_path, "smb_path");
    formats::ReadOptions ro;
    ro.source_name = smb;
    ro.limits = obj.limits;
    std::vector<uint8_t> bytes;
    try {
      bytes = formats::read_file_bytes(smb, ro.limits.max_file_bytes);
    } catch (const formats::FormatError& e) {
      if (e.rule() == "limit-exceeded") fail_limit(e, "max_file_bytes");
      throw;
    }
    formats::Module m;
    try {
      m = formats::read_smb(bytes, ro);
    } catch (const formats::FormatError& e) {
      if (e.rule() == "limit-exceeded") fail_limit(e, nullptr);
      // (string-length also names a string that runs past its section: no limit)
      if (e.rule() == "string-length" && e.detail().find("the limit is") != std::string::npos)
        fail_limit(e, "max_string_bytes");
      throw;
    }
    std::string json;
    if (json_path) {
      json = json_path;
      if (json.empty()) fail(SMASH_ERROR_INVALID_ARGUMENT, "json_path is empty; pass NULL to use NAME.json beside the .smb");
    } else {
      std::filesystem::path beside = std::filesystem::path(smb).replace_extension(".json");
      std::error_code ec;
      if (std::filesystem::exists(beside, ec)) json = beside.string();  // then refused if not a regular file
    }
    if (!json.empty()) {
      std::vector<uint8_t> text = formats::read_file_bytes(json, formats::kMaxManifestBytes);
      nlohmann::json manifest =
          formats::parse_manifest(std::string_view(reinterpret_cast<const char*>(text.data()), text.size()), json);
      formats::check_manifest_matches(manifest, m, bytes, json, smb);
    }
    c.bind_program(m, smb);
  });
}

// The limits by name: formats' table (formats/limits.h), the one `shc
// --limit` uses, so both accept the same names, values and messages.

SMASH_API smash_status smash_set_limit(smash_context* ctx, const char* name, uint64_t value) {
  return with_context_object("smash_set_limit", ctx, [&](ContextObject& obj) {
    std::string n = need_string(name, "name");
    try {
      formats::set_limit(obj.limits, n, value);  // changes nothing if it throws
    } catch (const formats::LimitError& e) {
      fail(e.kind() == formats::LimitError::Kind::UnknownName ? SMASH_ERROR_UNKNOWN_NAME : SMASH_ERROR_INVALID_ARGUMENT,
           e.what());
    }
  });
}

SMASH_API smash_status smash_get_limit(smash_context* ctx, const char* name, uint64_t* value) {
  return with_context_object("smash_get_limit", ctx, [&](ContextObject& obj) {
    std::string n = need_string(name, "name");
    need(value, "value");
    try {
      *value = formats::get_limit(obj.limits, n);
    } catch (const formats::LimitError& e) {
      fail(SMASH_ERROR_UNKNOWN_NAME, e.what());
    }
  });
}

SMASH_API const char* smash_limit_name(uint32_t index) {
  std::span<const std::string_view> names = formats::limit_names();
  // The views point into string literals: NUL-terminated, static storage.
  return index < names.size() ? names[index].data() : nullptr;
}

SMASH_API smash_status smash_attribute_count(smash_context* ctx, uint32_t* count) {
  return with_context("smash_attribute_count", ctx, [&](smash::Context& c) {
    need(count, "count");
    require_program(c);
    *count = uint32_t(c.module().attributes.size());
  });
}

SMASH_API smash_status smash_attribute_info(smash_context* ctx, uint32_t index, const char** name,
                                            uint32_t* count, int32_t* hidden) {
  return with_context("smash_attribute_info", ctx, [&](smash::Context& c) {
    need(name, "name");
    require_program(c);
    const auto& attrs = c.module().attributes;
    if (index >= attrs.size())
      fail(SMASH_ERROR_INVALID_ARGUMENT, "index " + std::to_string(index) + " is past the program's " +
                                             std::to_string(attrs.size()) + " attributes");
    const formats::AttributeBinding& a = attrs[index];
    *name = a.name.c_str();
    if (count) *count = value_count(a);
    if (hidden) *hidden = a.hidden ? 1 : 0;
  });
}

SMASH_API smash_status smash_texture_binding_count(smash_context* ctx, uint32_t* count) {
  return with_context("smash_texture_binding_count", ctx, [&](smash::Context& c) {
    need(count, "count");
    require_program(c);
    *count = uint32_t(c.module().textures.size());
  });
}

SMASH_API smash_status smash_texture_binding_info(smash_context* ctx, uint32_t index, const char** name,
                                                  smash_texture_target* target, uint32_t* channels) {
  return with_context("smash_texture_binding_info", ctx, [&](smash::Context& c) {
    need(name, "name");
    require_program(c);
    const auto& texs = c.module().textures;
    if (index >= texs.size())
      fail(SMASH_ERROR_INVALID_ARGUMENT, "index " + std::to_string(index) + " is past the program's " +
                                             std::to_string(texs.size()) + " textures");
    *name = texs[index].name.c_str();
    if (target) *target = static_cast<smash_texture_target>(texs[index].target);
    if (channels) *channels = texs[index].channels;
  });
}

SMASH_API smash_status smash_set_attribute(smash_context* ctx, const char* name, const float* values, size_t count) {
  return with_context("smash_set_attribute", ctx, [&](smash::Context& c) {
    std::string n = need_string(name, "name");
    const formats::AttributeBinding& a = find_attribute(c, n);
    if (a.hidden)
      fail(SMASH_ERROR_INVALID_ARGUMENT,
           "'" + n + "' is a hidden attribute, computed by the program from others; set those instead");
    bool affine = a.kind == formats::AttributeKind::AffineXform;
    if (count != value_count(a) && !(affine && count == 12))
      fail(SMASH_ERROR_INVALID_ARGUMENT, "'" + n + "' takes " + std::to_string(value_count(a)) + " values" +
                                             (affine ? " (or 12, the 3x4 part)" : "") +
                                             (a.kind != formats::AttributeKind::Tuple ? ", row-major" : "") + "; " +
                                             std::to_string(count) + " given");
    need(values, "values");
    c.set_attribute(n, std::span<const float>(values, count));
  });
}

SMASH_API smash_status smash_get_attribute(smash_context* ctx, const char* name, float* out, size_t capacity,
                                           size_t* count) {
  return with_context("smash_get_attribute", ctx, [&](smash::Context& c) {
    std::string n = need_string(name, "name");
    need(count, "count");
    const formats::AttributeBinding& a = find_attribute(c, n);
    size_t needed = value_count(a);
    *count = needed;
    if (!out && capacity == 0) return;
    need(out, "out");
    if (capacity < needed)
      fail(SMASH_ERROR_INVALID_ARGUMENT, "'" + n + "' has " + std::to_string(needed) + " values; the buffer holds " +
                                             std::to_string(capacity));
    std::vector<float> v = c.attribute(n);
    std::memcpy(out, v.data(), std::min(v.size(), needed) * sizeof(float));
  });
}

// ---- textures -------------------------------------------------------------------

SMASH_API smash_status smash_texture_create_ex(smash_texture_target target, smash_texel_format format,
                                               uint32_t channels, uint32_t width, uint32_t height, uint32_t depth,
                                               const float* texels, smash_texture** out) {
  return guard("smash_texture_create", nullptr, [&] {
    need(out, "out");
    *out = nullptr;
    auto t = checked_enum<formats::TextureTarget>(target, 4, "target");
    auto f = checked_enum<smash::TexelFormat>(format, 4, "format");
    smash::Texture tex = smash::Texture::create(t, f, channels, width, height, depth);
    if (texels) write_texels(tex, texels, texel_value_count(tex));
    *out = new_texture(std::move(tex));
  });
}

SMASH_API smash_status smash_texture_create(uint32_t width, uint32_t height, uint32_t channels,
                                            smash_texel_format format, const float* texels, smash_texture** out) {
  return smash_texture_create_ex(SMASH_TEXTURE_2D, format, channels, width, height, 1, texels, out);
}

SMASH_API smash_status smash_texture_load(const char* path, smash_texture_target target, smash_texture** out) {
  return guard("smash_texture_load", nullptr, [&] {
    need(out, "out");
    *out = nullptr;
    std::string p = need_string(path, "path");
    auto t = checked_enum<formats::TextureTarget>(target, 4, "target");
    std::error_code ec;
    if (!std::filesystem::exists(p, ec))
      fail(SMASH_ERROR_IO, "texture file '" + p + "' does not exist; check the path");
    if (std::filesystem::is_directory(p, ec))
      fail(SMASH_ERROR_IO, "texture file '" + p + "' is a directory; give an image file");
    try {
      *out = new_texture(smash::Texture::load(p, t));
    } catch (const smash::TextureError& e) {
      fail(SMASH_ERROR_FORMAT, e.what());
    }
  });
}

SMASH_API smash_status smash_texture_destroy(smash_texture* tex) {
  if (!tex) return SMASH_OK;
  return guard("smash_texture_destroy", nullptr, [&] { remove(tex, Kind::Texture, "the texture"); });
}

SMASH_API smash_status smash_texture_info(smash_texture* tex, smash_texture_target* target,
                                          smash_texel_format* format, uint32_t* channels, uint32_t* width,
                                          uint32_t* height, uint32_t* depth) {
  return with_texture("smash_texture_info", tex, [&](smash::Texture& t) {
    if (target) *target = static_cast<smash_texture_target>(t.target());
    if (format) *format = static_cast<smash_texel_format>(t.format());
    if (channels) *channels = t.channels();
    if (width) *width = t.width();
    if (height) *height = t.height();
    if (depth) *depth = t.depth();
  });
}

SMASH_API smash_status smash_texture_write(smash_texture* tex, const float* texels, size_t count) {
  return with_texture("smash_texture_write", tex, [&](smash::Texture& t) { write_texels(t, texels, count); });
}

SMASH_API smash_status smash_texture_read(smash_texture* tex, float* out, size_t count) {
  return with_texture("smash_texture_read", tex, [&](smash::Texture& t) {
    size_t needed = texel_value_count(t);
    if (count != needed)
      fail(SMASH_ERROR_INVALID_ARGUMENT, std::to_string(count) + " values requested; the texture holds exactly " +
                                             std::to_string(needed));
    need(out, "out");
    uint32_t ch = t.channels();
    size_t i = 0;
    for (uint32_t z = 0; z < t.depth(); ++z)
      for (uint32_t y = 0; y < t.height(); ++y)
        for (uint32_t x = 0; x < t.width(); ++x) {
          std::array<float, 4> v = t.texel(x, y, z);
          for (uint32_t c = 0; c < ch; ++c) out[i++] = v[c];
        }
  });
}

SMASH_API smash_status smash_texture_save(smash_texture* tex, const char* path) {
  return with_texture("smash_texture_save", tex, [&](smash::Texture& t) {
    std::string p = need_string(path, "path");
    try {
      t.save(p);
    } catch (const smash::TextureError& e) {
      fail(SMASH_ERROR_IO, e.what());
    }
  });
}

SMASH_API smash_status smash_bind_texture(smash_context* ctx, const char* name, smash_texture* tex,
                                          const smash_sampler* sampler) {
  return with_context("smash_bind_texture", ctx, [&](smash::Context& c) {
    std::string n = need_string(name, "name");
    smash::Sampler s = to_sampler(sampler);
    std::shared_ptr<TextureObject> t = find(tex, Kind::Texture, "the texture").texture;
    const formats::TextureBinding& b = find_texture(c, n);
    smash::Texture image;
    {
      std::lock_guard<std::mutex> lock(t->mutex);
      image = t->texture;
    }
    if (image.target() != b.target)
      fail(SMASH_ERROR_INVALID_ARGUMENT, "'" + n + "' is a " + std::string(formats::texture_target_name(b.target)) +
                                             " texture, but a " +
                                             std::string(formats::texture_target_name(image.target())) +
                                             " texture was given");
    c.bind_texture(n, image, s);
  });
}

// ---- render state -----------------------------------------------------------------

SMASH_API smash_status smash_set_framebuffer(smash_context* ctx, uint32_t width, uint32_t height) {
  return with_context("smash_set_framebuffer", ctx, [&](smash::Context& c) { c.set_framebuffer(width, height); });
}

SMASH_API smash_status smash_framebuffer_size(smash_context* ctx, uint32_t* width, uint32_t* height) {
  return with_context("smash_framebuffer_size", ctx, [&](smash::Context& c) {
    need(width, "width");
    need(height, "height");
    *width = c.framebuffer().width();
    *height = c.framebuffer().height();
  });
}

SMASH_API smash_status smash_clear(smash_context* ctx, const float rgba[4]) {
  return with_context("smash_clear", ctx, [&](smash::Context& c) {
    if (c.framebuffer().width() == 0) fail(SMASH_ERROR_STATE, "no framebuffer; call smash_set_framebuffer first");
    std::array<float, 4> color = {0, 0, 0, 1};
    if (rgba) color = {rgba[0], rgba[1], rgba[2], rgba[3]};
    c.clear(color);
  });
}

SMASH_API smash_status smash_set_depth_test(smash_context* ctx, smash_depth_test test) {
  return with_context("smash_set_depth_test", ctx, [&](smash::Context& c) {
    c.set_depth_test(checked_enum<smash::DepthTest>(test, 4, "depth test"));
  });
}

SMASH_API smash_status smash_set_cull(smash_context* ctx, smash_cull cull) {
  return with_context("smash_set_cull", ctx,
                      [&](smash::Context& c) { c.set_cull(checked_enum<smash::CullMode>(cull, 3, "cull mode")); });
}

SMASH_API smash_status smash_set_precision(smash_context* ctx, smash_precision precision) {
  return with_context("smash_set_precision", ctx, [&](smash::Context& c) {
    c.options().precision = checked_enum<smash::Precision>(precision, 4, "precision");
  });
}

SMASH_API smash_status smash_set_engine(smash_context* ctx, smash_engine engine) {
  return with_context("smash_set_engine", ctx, [&](smash::Context& c) {
    c.set_engine(checked_enum<smash::EngineKind>(engine, 3, "engine"));
  });
}

SMASH_API smash_status smash_set_native_object(smash_context* ctx, const char* path) {
  return with_context("smash_set_native_object", ctx,
                      [&](smash::Context& c) { c.options().native_object = path ? path : ""; });
}

SMASH_API smash_status smash_get_engine(smash_context* ctx, smash_engine* out) {
  return with_context("smash_get_engine", ctx, [&](smash::Context& c) {
    need(out, "out");
    *out = static_cast<smash_engine>(c.engine());
  });
}

SMASH_API smash_status smash_last_engine(smash_context* ctx, uint32_t level, smash_engine* out) {
  return with_context("smash_last_engine", ctx, [&](smash::Context& c) {
    need(out, "out");
    if (level > 1)
      fail(SMASH_ERROR_INVALID_ARGUMENT, "level " + std::to_string(level) + " does not exist; give 0 (vertex) or 1 (fragment)");
    std::optional<smash::EngineKind> k = c.last_engine(level);
    if (!k) fail(SMASH_ERROR_STATE, "no draw has completed since the program was loaded; draw first");
    *out = static_cast<smash_engine>(*k);
  });
}

SMASH_API smash_status smash_set_threads(smash_context* ctx, uint32_t threads) {
  return with_context("smash_set_threads", ctx, [&](smash::Context& c) {
    if (threads > 1024) fail(SMASH_ERROR_INVALID_ARGUMENT, std::to_string(threads) + " threads; at most 1024");
    c.options().threads = threads;
  });
}

SMASH_API smash_status smash_set_instruction_budget(smash_context* ctx, uint64_t budget) {
  return with_context("smash_set_instruction_budget", ctx, [&](smash::Context& c) {
    if (budget == 0) fail(SMASH_ERROR_INVALID_ARGUMENT, "the budget is 0; give at least 1 instruction per lane");
    c.options().instruction_budget = budget;
  });
}

// ---- drawing ---------------------------------------------------------------------

SMASH_API smash_status smash_draw_elements(smash_context* ctx, smash_primitive primitive, uint32_t param_count,
                                           const float* const* params, const uint32_t* components,
                                           uint32_t vertex_count, const uint32_t* indices, size_t index_count) {
  return with_context(
      "smash_draw_elements", ctx,
      [&](smash::Context& c) {
        auto mode = checked_enum<formats::PrimitiveMode>(primitive, 3, "primitive");
        check_inputs(c, param_count);
        smash::Context::VertexArrays a = vertex_arrays(param_count, params, components, vertex_count);
        if (index_count > 0) need(indices, "indices");
        for (size_t i = 0; i < index_count; ++i)
          if (indices[i] >= vertex_count)
            fail(SMASH_ERROR_INVALID_ARGUMENT, "indices[" + std::to_string(i) + "] is " + std::to_string(indices[i]) +
                                                   "; the arrays hold " + std::to_string(vertex_count) + " vertices");
        c.draw_elements(mode, a, std::span<const uint32_t>(indices, index_count));
      },
      true);
}

SMASH_API smash_status smash_draw_arrays(smash_context* ctx, smash_primitive primitive, uint32_t param_count,
                                         const float* const* params, const uint32_t* components, uint32_t first,
                                         uint32_t count) {
  return with_context(
      "smash_draw_arrays", ctx,
      [&](smash::Context& c) {
        auto mode = checked_enum<formats::PrimitiveMode>(primitive, 3, "primitive");
        check_inputs(c, param_count);
        smash::Context::VertexArrays a =
            vertex_arrays(param_count, params, components, uint64_t(first) + uint64_t(count));
        c.draw_arrays(mode, a, first, count);
      },
      true);
}

// ---- results ----------------------------------------------------------------------

SMASH_API smash_status smash_read_framebuffer(smash_context* ctx, uint8_t* rgba8, size_t bytes) {
  return with_context("smash_read_framebuffer", ctx, [&](smash::Context& c) {
    check_framebuffer_size(c, bytes, "bytes");
    need(rgba8, "rgba8");
    std::vector<uint8_t> v = c.framebuffer().rgba8();
    std::memcpy(rgba8, v.data(), v.size());
  });
}

SMASH_API smash_status smash_read_framebuffer_float(smash_context* ctx, float* rgba, size_t count) {
  return with_context("smash_read_framebuffer_float", ctx, [&](smash::Context& c) {
    check_framebuffer_size(c, count, "floats");
    need(rgba, "rgba");
    const std::vector<float>& v = c.framebuffer().color();
    std::memcpy(rgba, v.data(), v.size() * sizeof(float));
  });
}

SMASH_API smash_status smash_write_image_channels(smash_context* ctx, const char* path, uint32_t channels) {
  return with_context("smash_write_image", ctx, [&](smash::Context& c) {
    std::string p = need_string(path, "path");
    if (channels != 3 && channels != 4)
      fail(SMASH_ERROR_INVALID_ARGUMENT, "channels is " + std::to_string(channels) + "; give 3 (RGB) or 4 (RGBA)");
    if (c.framebuffer().width() == 0) fail(SMASH_ERROR_STATE, "no framebuffer; call smash_set_framebuffer first");
    try {
      c.framebuffer().write_image(p, int(channels));
    } catch (const smash::ApiError& e) {
      fail(SMASH_ERROR_IO, e.what());
    }
  });
}

SMASH_API smash_status smash_write_image(smash_context* ctx, const char* path) {
  return smash_write_image_channels(ctx, path, 3);
}

SMASH_API smash_status smash_set_stats(smash_context* ctx, int32_t enable) {
  return with_context("smash_set_stats", ctx, [&](smash::Context& c) { c.options().stats = enable != 0; });
}

SMASH_API smash_status smash_get_stats(smash_context* ctx, smash_stats* out) {
  return with_context("smash_get_stats", ctx, [&](smash::Context& c) {
    need(out, "out");
    const smash::RenderStats& s = c.stats();
    out->vertices = s.vertices;
    out->triangles = s.triangles;
    out->instructions[0] = s.instructions[0];
    out->instructions[1] = s.instructions[1];
    out->fragments_shaded = s.fragments_shaded;
    out->fragments_killed = s.fragments_killed;
    out->fragments_written = s.fragments_written;
    out->helper_lanes = s.helper_lanes;
    out->texture_lookups = s.texture_lookups;
  });
}

SMASH_API smash_status smash_get_level_stats(smash_context* ctx, smash_level_stats* levels, uint32_t capacity,
                                             uint32_t* count) {
  return with_context("smash_get_level_stats", ctx, [&](smash::Context& c) {
    need(count, "count");
    if (capacity > 0) need(levels, "levels (with a capacity above 0)");
    const std::vector<smash::LevelStats>& counted = c.stats().levels;
    *count = uint32_t(counted.size());
    for (uint32_t l = 0; l < std::min(capacity, *count); ++l)
      levels[l] = {counted[l].invocations, counted[l].instructions, counted[l].texture_lookups};
  });
}

SMASH_API smash_status smash_get_indices_referenced(smash_context* ctx, uint64_t* out) {
  return with_context("smash_get_indices_referenced", ctx, [&](smash::Context& c) {
    need(out, "out");
    *out = c.stats().indices_referenced;
  });
}

// ---- budgets, progress and cancelling ------------------------------------------------

SMASH_API smash_status smash_set_budget(smash_context* ctx, const char* name, uint64_t value) {
  return with_context("smash_set_budget", ctx, [&](smash::Context& c) {
    std::string n = need_string(name, "name");
    try {
      smash::get_budget(&c.options(), nullptr, n);
    } catch (const std::invalid_argument& e) {
      fail(SMASH_ERROR_UNKNOWN_NAME, e.what());
    }
    smash::set_budget(&c.options(), nullptr, n, value);  // out of range: std::invalid_argument
  });
}

SMASH_API smash_status smash_get_budget(smash_context* ctx, const char* name, uint64_t* value) {
  return with_context("smash_get_budget", ctx, [&](smash::Context& c) {
    std::string n = need_string(name, "name");
    need(value, "value");
    try {
      *value = smash::get_budget(&c.options(), nullptr, n);
    } catch (const std::invalid_argument& e) {
      fail(SMASH_ERROR_UNKNOWN_NAME, e.what());
    }
  });
}

SMASH_API const char* smash_budget_name(uint32_t index) {
  uint32_t i = 0;
  for (const smash::BudgetInfo& b : smash::budget_table())
    if (b.context && i++ == index) return b.name.data();  // the table's names are literals
  return nullptr;
}

SMASH_API smash_status smash_set_progress_callback(smash_context* ctx, smash_progress_fn callback, void* user) {
  return with_context("smash_set_progress_callback", ctx, [&](smash::Context& c) {
    if (!callback) {
      c.options().progress = nullptr;
      return;
    }
    c.options().progress = [callback, user](uint64_t done, uint64_t total) { return callback(user, done, total) == 0; };
  });
}

// ---- shader traces ---------------------------------------------------------------

SMASH_API smash_status smash_trace_pixel(smash_context* ctx, uint32_t x, uint32_t y, uint32_t vertex) {
  return with_context("smash_trace_pixel", ctx, [&](smash::Context& c) {
    smash::TraceRequest r;
    if (x != SMASH_TRACE_NONE || y != SMASH_TRACE_NONE) {
      if (x == SMASH_TRACE_NONE || y == SMASH_TRACE_NONE)
        fail(SMASH_ERROR_INVALID_ARGUMENT, "give both x and y of the pixel, or SMASH_TRACE_NONE for both");
      r.pixel = std::array<uint32_t, 2>{x, y};
    }
    if (vertex != SMASH_TRACE_NONE) r.vertex = vertex;
    if (!r.pixel && !r.vertex)
      fail(SMASH_ERROR_INVALID_ARGUMENT, "nothing to trace: give a pixel, a vertex or both (not SMASH_TRACE_NONE for all)");
    c.set_trace(r);
  });
}

SMASH_API smash_status smash_trace_result(smash_context* ctx, smash_trace_format format, const char** text) {
  return with_context_object("smash_trace_result", ctx, [&](ContextObject& o) {
    need(text, "text");
    auto f = checked_enum<smash_trace_format>(format, 3, "format");
    require_program(o.ctx);
    smash::Context& c = o.ctx;
    smash::ShaderTrace t;
    try {
      t = c.take_trace();
    } catch (const smash::ApiError&) {
      fail(SMASH_ERROR_STATE, "no trace was started on this context; call smash_trace_pixel before the draws");
    }
    o.trace_text = f == SMASH_TRACE_JSON   ? smash::format_trace_json(t, c.module())
                   : f == SMASH_TRACE_TEXT ? smash::format_trace_text(t, c.module())
                                           : smash::format_trace_source(t, c.module());
    *text = o.trace_text.c_str();
  });
}

}  // extern "C"

// ---- scenes (smash_render_scene) -------------------------------------------------

namespace {

// Reads and checks a scene (load_scene) with the context's limits, its
// mistakes as SMASH_ERROR_FORMAT and an unreadable file as SMASH_ERROR_IO.
smash::Scene load_scene_for(const ContextObject& obj, const char* scene_path) {
  std::string path = need_string(scene_path, "scene_path");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    fail(SMASH_ERROR_IO, path + ": no such scene file (or not a regular file); give the path of a scene .json");
  try {
    return smash::load_scene(path, obj.limits);
  } catch (const smash::SceneError& e) {
    fail(SMASH_ERROR_FORMAT, e.what());
  }
}

void render_scene_on(ContextObject& obj, const smash::Scene& scene) {
  try {
    smash::render_scene(scene, obj.ctx);
  } catch (const smash::SceneError& e) {
    fail(SMASH_ERROR_FORMAT, e.what());
  }
}

}  // namespace

extern "C" {

SMASH_API smash_status smash_render_scene(smash_context* ctx, const char* scene_path, uint32_t width,
                                          uint32_t height) {
  return with_context_object("smash_render_scene", ctx, [&](ContextObject& obj) {
    if ((width == 0) != (height == 0))
      fail(SMASH_ERROR_INVALID_ARGUMENT, "width " + std::to_string(width) + " and height " + std::to_string(height) +
                                             ": give both (a resolution) or both 0 (the scene's)");
    smash::Scene scene = load_scene_for(obj, scene_path);
    if (width != 0) {
      scene.width = width;
      scene.height = height;
      try {
        smash::check_resolution(scene);
      } catch (const smash::SceneError& e) {
        fail(SMASH_ERROR_INVALID_ARGUMENT, e.what());
      }
    }
    render_scene_on(obj, scene);
  }, true);
}

SMASH_API smash_status smash_render_scene_to_file(smash_context* ctx, const char* scene_path, const char* image_path) {
  return with_context_object("smash_render_scene_to_file", ctx, [&](ContextObject& obj) {
    smash::Scene scene = load_scene_for(obj, scene_path);
    std::string out;
    if (image_path) {
      out = image_path;
      if (out.empty()) fail(SMASH_ERROR_INVALID_ARGUMENT, "image_path is empty; pass NULL for the scene's own output");
    } else {
      try {
        smash::check_output_inside_scene_folder(scene);  // docs/scene.md, "Where a scene writes"
      } catch (const smash::SceneError& e) {
        fail(SMASH_ERROR_FORMAT, e.what());
      }
      out = !scene.output.empty() ? scene.output : std::filesystem::path(scene.file).replace_extension(".png").string();
    }
    render_scene_on(obj, scene);
    try {
      obj.ctx.framebuffer().write_image(out);
    } catch (const smash::ApiError& e) {
      fail(SMASH_ERROR_IO, e.what());
    }
  }, true);
}

}  // extern "C"
