// The JSON manifest: built from a module and its bytes, parsed and checked,
// and paired with an .smb by SHA-256 (formats/manifest.schema.json).
#include "formats/manifest.h"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include <openssl/evp.h>

#include <charconv>
#include <cstdlib>

#include "formats/error.h"

namespace formats {
namespace {

using nlohmann::json;

// JSON cannot hold non-finite numbers: the manifest writes them as strings.
// A finite value is written as the shortest decimal that reads back to the
// same float (0.1f as 0.1, not 0.10000000149011612).
json float_value(float v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::strtod(std::string(buf, r.ptr).c_str(), nullptr);
}

const char* stage_name(uint32_t level) {
  switch (level) {
    case 0: return "vertex";
    case 1: return "fragment";
    default:
      throw std::invalid_argument("make_manifest: level " + std::to_string(level) +
                                  " has no stage name; format version 1 has levels 0 and 1");
  }
}

json layout_json(const PacketLayout& layout) {
  LayoutPlan plan = plan_layout(layout);
  json params = json::array();
  for (size_t i = 0; i < layout.params.size(); ++i) {
    const ParamDecl& p = layout.params[i];
    params.push_back({{"name", p.name},
                      {"semantic", semantic_name(p.semantic)},
                      {"storage", storage_name(p.storage)},
                      {"components", p.components},
                      {"normalized", p.normalized},
                      {"byte_offset", plan.params[i].byte_offset},
                      {"byte_size", plan.params[i].byte_size}});
  }
  return {{"words", plan.words}, {"params", std::move(params)}};
}

json attribute_default(const Module& m, const AttributeBinding& a) {
  uint32_t slots = attribute_slot_count(a.kind);
  if (uint64_t(a.slot) + slots > m.constants.size())
    throw std::invalid_argument("make_manifest: attribute '" + a.name + "' uses constant slots " +
                                std::to_string(a.slot) + ".." +
                                std::to_string(uint64_t(a.slot) + slots - 1) + " but the module has " +
                                std::to_string(m.constants.size()) + " constants");
  json values = json::array();
  if (a.kind == AttributeKind::Tuple) {
    for (int c = 0; c < a.components && c < 4; ++c) values.push_back(float_value(m.constants[a.slot][c]));
  } else {
    for (uint32_t r = 0; r < slots; ++r)
      for (int c = 0; c < 4; ++c) values.push_back(float_value(m.constants[a.slot + r][c]));
  }
  return values;
}

// --- checking a parsed manifest ---

enum class Want { Object, Array, String, Unsigned, Bool, Number };

const char* want_text(Want w) {
  switch (w) {
    case Want::Object: return "an object";
    case Want::Array: return "an array";
    case Want::String: return "a string";
    case Want::Unsigned: return "a non-negative integer";
    case Want::Bool: return "true or false";
    case Want::Number: return "a number";
  }
  return "a value";
}

const char* found_text(const json& v) {
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number_integer()) return v.is_number_unsigned() || v.get<int64_t>() >= 0
                                        ? "a non-negative integer"
                                        : "a negative integer";
  if (v.is_number()) return "a non-integer number";
  if (v.is_null()) return "null";
  return "a value of another type";
}

bool matches(const json& v, Want w) {
  switch (w) {
    case Want::Object: return v.is_object();
    case Want::Array: return v.is_array();
    case Want::String: return v.is_string();
    case Want::Unsigned:
      return v.is_number_unsigned() || (v.is_number_integer() && v.get<int64_t>() >= 0);
    case Want::Bool: return v.is_boolean();
    case Want::Number: return v.is_number();
  }
  return false;
}

class Checker {
 public:
  explicit Checker(std::string_view source) : source_(source) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw FormatError("manifest-field", source_,
                      (path.empty() ? std::string("the manifest") : path) + " " + what);
  }

  // The member `key` of the object at `path`, which must have JSON type `w`.
  const json& get(const json& obj, const std::string& path, const char* key, Want w) const {
    std::string p = path + "/" + key;
    auto it = obj.find(key);
    if (it == obj.end()) fail(p, std::string("is missing; expected ") + want_text(w));
    check(*it, p, w);
    return *it;
  }

  void check(const json& v, const std::string& path, Want w) const {
    if (!matches(v, w))
      fail(path, std::string("is ") + found_text(v) + "; expected " + want_text(w));
  }

  template <typename FromName>
  void check_name(const json& obj, const std::string& path, const char* key, FromName from_name,
                  const char* choices) const {
    const json& v = get(obj, path, key, Want::String);
    if (!from_name(v.template get_ref<const std::string&>()))
      fail(path + "/" + key, "is \"" + v.template get<std::string>() + "\"; expected one of " + choices);
  }

 private:
  std::string source_;
};

bool is_sha256_hex(const std::string& s) {
  if (s.size() != 64) return false;
  for (char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

std::optional<bool> stage_from_name(std::string_view s) {
  if (s == "vertex" || s == "fragment") return true;
  return std::nullopt;
}

void check_layout(const Checker& ck, const json& layout, const std::string& path) {
  ck.get(layout, path, "words", Want::Unsigned);
  const json& params = ck.get(layout, path, "params", Want::Array);
  for (size_t i = 0; i < params.size(); ++i) {
    std::string p = path + "/params/" + std::to_string(i);
    const json& param = params[i];
    ck.check(param, p, Want::Object);
    ck.get(param, p, "name", Want::String);
    ck.check_name(param, p, "semantic", semantic_from_name,
                  "param, point, vector, normal, color, texcoord");
    ck.check_name(param, p, "storage", storage_from_name, "f32, u16, u8");
    ck.get(param, p, "components", Want::Unsigned);
    ck.get(param, p, "normalized", Want::Bool);
    ck.get(param, p, "byte_offset", Want::Unsigned);
    ck.get(param, p, "byte_size", Want::Unsigned);
  }
}

void check_strings(const Checker& ck, const json& obj, const std::string& path, const char* key) {
  const json& a = ck.get(obj, path, key, Want::Array);
  for (size_t i = 0; i < a.size(); ++i) ck.check(a[i], path + "/" + key + "/" + std::to_string(i), Want::String);
}

// {"file": ..., "sha256": 64 hex digits}
void check_hashed_file(const Checker& ck, const json& f, const std::string& path) {
  ck.check(f, path, Want::Object);
  ck.get(f, path, "file", Want::String);
  const json& sha = ck.get(f, path, "sha256", Want::String);
  if (!is_sha256_hex(sha.get_ref<const std::string&>()))
    ck.fail(path + "/sha256", "is \"" + sha.get<std::string>() + "\"; expected 64 lowercase hexadecimal digits");
}

// The optional "provenance" (how the artifact was built; formats/manifest.schema.json).
void check_provenance(const Checker& ck, const json& p) {
  const std::string at = std::string("/") + kProvenanceKey;
  ck.check(p, at, Want::Object);
  const json& sources = ck.get(p, at, "sources", Want::Array);
  for (size_t i = 0; i < sources.size(); ++i) check_hashed_file(ck, sources[i], at + "/sources/" + std::to_string(i));
  check_strings(ck, p, at, "params");
  auto target = p.find("target");
  if (target == p.end()) ck.fail(at + "/target", "is missing; expected null (the default target) or an object");
  if (!target->is_null()) check_hashed_file(ck, *target, at + "/target");
  check_strings(ck, p, at, "options");
  const json& toolchain = ck.get(p, at, "toolchain", Want::Object);
  ck.get(toolchain, at + "/toolchain", "libsh", Want::String);
  for (const char* key : {"shc", "compiler"})
    if (toolchain.contains(key)) ck.get(toolchain, at + "/toolchain", key, Want::String);
  if (toolchain.contains("compile_options")) check_strings(ck, toolchain, at + "/toolchain", "compile_options");
}

void check_structure(const Checker& ck, const json& root) {
  const json& producer = ck.get(root, "", "producer", Want::Object);
  ck.get(producer, "/producer", "name", Want::String);
  ck.get(producer, "/producer", "version", Want::String);

  const json& artifact = ck.get(root, "", "artifact", Want::Object);
  ck.get(artifact, "/artifact", "file", Want::String);
  const json& sha = ck.get(artifact, "/artifact", "sha256", Want::String);
  if (!is_sha256_hex(sha.get_ref<const std::string&>()))
    ck.fail("/artifact/sha256", "is \"" + sha.get<std::string>() +
                                    "\"; expected 64 lowercase hexadecimal digits");
  ck.get(artifact, "/artifact", "bytes", Want::Unsigned);
  ck.get(artifact, "/artifact", "format_version", Want::String);

  const json& caps = ck.get(root, "", "capabilities", Want::Array);
  for (size_t i = 0; i < caps.size(); ++i)
    ck.check(caps[i], "/capabilities/" + std::to_string(i), Want::String);

  const json& attributes = ck.get(root, "", "attributes", Want::Array);
  for (size_t i = 0; i < attributes.size(); ++i) {
    std::string p = "/attributes/" + std::to_string(i);
    const json& a = attributes[i];
    ck.check(a, p, Want::Object);
    ck.get(a, p, "name", Want::String);
    ck.check_name(a, p, "kind", attribute_kind_from_name,
                  "tuple, affxform3x4, projxform4x4, matrix4x4");
    ck.check_name(a, p, "semantic", semantic_from_name,
                  "param, point, vector, normal, color, texcoord");
    ck.get(a, p, "components", Want::Unsigned);
    ck.get(a, p, "slot", Want::Unsigned);
    ck.get(a, p, "slots", Want::Unsigned);
    ck.get(a, p, "hidden", Want::Bool);
    const json& def = ck.get(a, p, "default", Want::Array);
    for (size_t k = 0; k < def.size(); ++k) {
      const json& v = def[k];
      bool ok = v.is_number() ||
                (v.is_string() && (v == "inf" || v == "-inf" || v == "nan"));
      if (!ok)
        ck.fail(p + "/default/" + std::to_string(k),
                std::string("is ") + found_text(v) + "; expected a number or \"inf\", \"-inf\", \"nan\"");
    }
  }

  const json& textures = ck.get(root, "", "textures", Want::Array);
  for (size_t i = 0; i < textures.size(); ++i) {
    std::string p = "/textures/" + std::to_string(i);
    const json& t = textures[i];
    ck.check(t, p, Want::Object);
    ck.get(t, p, "name", Want::String);
    ck.get(t, p, "unit", Want::Unsigned);
    ck.check_name(t, p, "target", texture_target_from_name, "1D, 2D, 3D, CUBE");
    ck.get(t, p, "channels", Want::Unsigned);
  }

  const json& levels = ck.get(root, "", "levels", Want::Array);
  for (size_t i = 0; i < levels.size(); ++i) {
    std::string p = "/levels/" + std::to_string(i);
    const json& l = levels[i];
    ck.check(l, p, Want::Object);
    ck.get(l, p, "level", Want::Unsigned);
    ck.check_name(l, p, "stage", stage_from_name, "vertex, fragment");
    ck.get(l, p, "instructions", Want::Unsigned);
    ck.get(l, p, "temps", Want::Unsigned);
    check_layout(ck, ck.get(l, p, "inputs", Want::Object), p + "/inputs");
    check_layout(ck, ck.get(l, p, "outputs", Want::Object), p + "/outputs");
  }

  const json& host = ck.get(root, "", "host_program", Want::Object);
  ck.get(host, "/host_program", "instructions", Want::Unsigned);
  ck.get(host, "/host_program", "temps", Want::Unsigned);

  if (auto it = root.find(kProvenanceKey); it != root.end()) check_provenance(ck, *it);
}

}  // namespace

std::string sha256_hex(std::span<const uint8_t> bytes) {
  static const uint8_t kEmpty = 0;
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  const void* data = bytes.empty() ? static_cast<const void*>(&kEmpty) : bytes.data();
  if (EVP_Digest(data, bytes.size(), md, &len, EVP_sha256(), nullptr) != 1 || len != 32)
    throw std::runtime_error("sha256_hex: OpenSSL EVP_Digest(SHA-256) failed");
  constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(64);
  for (unsigned int i = 0; i < len; ++i) {
    out += kDigits[md[i] >> 4];
    out += kDigits[md[i] & 0xF];
  }
  return out;
}

json make_manifest(const Module& m, std::span<const uint8_t> smb_bytes, std::string_view smb_file) {
  json caps = json::array();
  for (Feature f : required_features(m)) caps.push_back(feature_name(f));

  json attributes = json::array();
  for (const AttributeBinding& a : m.attributes)
    attributes.push_back({{"name", a.name},
                          {"kind", attribute_kind_name(a.kind)},
                          {"semantic", semantic_name(a.semantic)},
                          {"components", a.components},
                          {"slot", a.slot},
                          {"slots", attribute_slot_count(a.kind)},
                          {"hidden", a.hidden},
                          {"default", attribute_default(m, a)}});

  json textures = json::array();
  for (const TextureBinding& t : m.textures)
    textures.push_back({{"name", t.name},
                        {"unit", t.unit},
                        {"target", texture_target_name(t.target)},
                        {"channels", t.channels}});

  json levels = json::array();
  for (const Level& l : m.levels)
    levels.push_back({{"level", l.level},
                      {"stage", stage_name(l.level)},
                      {"instructions", l.program.code.size()},
                      {"temps", l.program.temp_count},
                      {"inputs", layout_json(l.inputs)},
                      {"outputs", layout_json(l.outputs)}});

  json out;
  out["schema_version"] = kManifestSchemaVersion;
  out["producer"] = {{"name", m.producer.name}, {"version", m.producer.version}};
  out["artifact"] = {{"file", smb_file},
                     {"sha256", sha256_hex(smb_bytes)},
                     {"bytes", smb_bytes.size()},
                     {"format_version", std::to_string(kFormatMajor) + "." + std::to_string(kFormatMinor)}};
  out["capabilities"] = std::move(caps);
  out["attributes"] = std::move(attributes);
  out["textures"] = std::move(textures);
  out["levels"] = std::move(levels);
  out["host_program"] = {{"instructions", m.host.code.size()}, {"temps", m.host.temp_count}};
  return out;
}

json parse_manifest(std::string_view text, std::string_view source_name) {
  json root;
  try {
    root = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    throw FormatError("manifest-json", std::string(source_name),
                      "is not valid JSON (byte " + std::to_string(e.byte) + "): " + e.what() +
                          "; regenerate it with shc build");
  } catch (const json::exception& e) {
    // Valid syntax the library still refuses, such as a number too large
    // for a double (found by fuzzing: tests/regression/manifest-number-overflow.json).
    throw FormatError("manifest-json", std::string(source_name),
                      std::string("cannot be read: ") + e.what() + "; regenerate it with shc build");
  }
  Checker ck(source_name);
  ck.check(root, "", Want::Object);
  auto it = root.find("schema_version");
  if (it == root.end())
    ck.fail("/schema_version", "is missing; expected an integer (this runtime reads version " +
                                   std::to_string(kManifestSchemaVersion) + ")");
  if (!it->is_number_integer())
    ck.fail("/schema_version", std::string("is ") + found_text(*it) + "; expected an integer");
  if (it->is_number_unsigned() && it->get<uint64_t>() > uint64_t(kManifestSchemaVersion))
    throw FormatError("manifest-schema-version", std::string(source_name),
                      "has schema_version " + std::to_string(it->get<uint64_t>()) +
                          ", but this runtime supports manifest schema version " +
                          std::to_string(kManifestSchemaVersion) +
                          " only; upgrade the runtime or rebuild with a matching shc");
  if (!it->is_number_unsigned() || it->get<uint64_t>() < 1)
    ck.fail("/schema_version", "is " + it->dump() + "; expected an integer from 1 to " +
                                   std::to_string(kManifestSchemaVersion));
  check_structure(ck, root);
  return root;
}

void check_pair(const json& manifest, std::span<const uint8_t> smb_bytes,
                std::string_view manifest_name, std::string_view smb_name) {
  Checker ck(manifest_name);
  ck.check(manifest, "", Want::Object);
  const json& artifact = ck.get(manifest, "", "artifact", Want::Object);
  const std::string& recorded = ck.get(artifact, "/artifact", "sha256", Want::String)
                                    .get_ref<const std::string&>();
  std::string actual = sha256_hex(smb_bytes);
  if (recorded != actual)
    throw FormatError("manifest-hash-mismatch", std::string(manifest_name),
                      "describes an .smb with SHA-256 " + recorded + ", but " +
                          std::string(smb_name) + " has SHA-256 " + actual +
                          "; the two files come from different builds: rebuild both (shc build) "
                          "or pass the matching pair");
}

namespace {

std::string shown_value(const json& j) {
  std::string d = j.dump(-1, ' ', true, json::error_handler_t::replace);
  if (d.size() > 80) d = d.substr(0, 77) + "...";
  return d;
}

// The JSON pointer token of an object key.
std::string pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) out += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
  return out;
}

// The first place where `given` differs from `expected`, as a JSON pointer
// and a description; nullopt when they agree.
std::optional<std::pair<std::string, std::string>> first_difference(const json& expected, const json& given,
                                                                    const std::string& path) {
  if (expected.is_object() && given.is_object()) {
    for (auto it = expected.begin(); it != expected.end(); ++it) {
      std::string at = path + "/" + pointer_token(it.key());
      auto g = given.find(it.key());
      if (g == given.end()) return std::make_pair(at, std::string("is missing"));
      if (auto d = first_difference(it.value(), *g, at)) return d;
    }
    for (auto it = given.begin(); it != given.end(); ++it)
      if (!expected.contains(it.key()))
        return std::make_pair(path + "/" + pointer_token(it.key()), std::string("is not a field of a manifest"));
    return std::nullopt;
  }
  if (expected.is_array() && given.is_array()) {
    for (size_t i = 0; i < std::min(expected.size(), given.size()); ++i)
      if (auto d = first_difference(expected[i], given[i], path + "/" + std::to_string(i))) return d;
    if (expected.size() != given.size())
      return std::make_pair(path, "has " + std::to_string(given.size()) + " entries, but the artifact has " +
                                      std::to_string(expected.size()));
    return std::nullopt;
  }
  if (expected == given) return std::nullopt;
  return std::make_pair(path, "is " + shown_value(given) + ", but the artifact says " + shown_value(expected));
}

}  // namespace

void check_manifest_matches(const json& manifest, const Module& module, std::span<const uint8_t> smb_bytes,
                            std::string_view manifest_name, std::string_view smb_name) {
  check_pair(manifest, smb_bytes, manifest_name, smb_name);
  std::string file;
  if (auto a = manifest.find("artifact"); a != manifest.end() && a->is_object())
    if (auto f = a->find("file"); f != a->end() && f->is_string()) file = f->get<std::string>();
  // Through text, as a manifest on disk is: non-finite defaults become the
  // strings the schema gives them.
  json expected = json::parse(make_manifest(module, smb_bytes, file).dump());
  // The provenance says how the artifact was built, which the artifact
  // itself does not record: there is nothing to check it against.
  json given = manifest;
  if (given.is_object()) given.erase(kProvenanceKey);
  if (auto d = first_difference(expected, given, ""))
    throw FormatError("manifest-field-mismatch", std::string(manifest_name),
                      d->first + " " + d->second + " (" + std::string(smb_name) +
                          "); the manifest was changed after it was written: regenerate it from the artifact "
                          "(shc asm, shc build) and do not edit it");
}

}  // namespace formats
