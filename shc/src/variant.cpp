// Variants, tolerances and the pick cache (variant.h).
#include "variant.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "formats/manifest.h"
#include "formats/smb.h"
#include "smash/native.h"

namespace shc {

namespace fs = std::filesystem;

namespace {

constexpr std::array<std::pair<const char*, smash::TexelFormat>, 4> kTexelFormats = {
    {{"u8", smash::TexelFormat::U8}, {"u16", smash::TexelFormat::U16}, {"f16", smash::TexelFormat::F16},
     {"f32", smash::TexelFormat::F32}}};

std::optional<smash::TexelFormat> texel_format_from_name(const std::string& name) {
  for (auto& [n, v] : kTexelFormats)
    if (name == n) return v;
  return std::nullopt;
}

smash::Texture convert(const smash::Texture& t, smash::TexelFormat f) {
  smash::Texture out = smash::Texture::create(t.target(), f, t.channels(), t.width(), t.height(), t.depth());
  for (uint32_t z = 0; z < t.depth(); ++z)
    for (uint32_t y = 0; y < t.height(); ++y)
      for (uint32_t x = 0; x < t.width(); ++x) out.set_texel(x, y, z, t.texel(x, y, z));
  return out;
}

std::string key_of(const std::string& scene_file, const smash::Scene& scene) {
  std::vector<uint8_t> text;
  auto add = [&](std::span<const uint8_t> b) { text.insert(text.end(), b.begin(), b.end()); };
  auto add_str = [&](const std::string& s) { add(std::span(reinterpret_cast<const uint8_t*>(s.data()), s.size())); };
  add_str("shc pick 1\nscene\n");
  add(formats::read_file_bytes(scene_file, 64u << 20));
  add_str("\nartifact\n");
  add(formats::write_smb(scene.module));
  add_str("\nresolution " + std::to_string(scene.width) + "x" + std::to_string(scene.height) + "\n");
  for (const auto& t : scene.textures) {  // procedural or read from files: their texels
    const smash::Texture& x = t.texture;
    add_str("texture " + std::to_string(x.width()) + "x" + std::to_string(x.height()) + "x" + std::to_string(x.depth()) +
            "\n");
    for (uint32_t z = 0; z < x.depth(); ++z)
      for (uint32_t y = 0; y < x.height(); ++y)
        for (uint32_t i = 0; i < x.width(); ++i) {
          const std::array<float, 4> v = x.texel(i, y, z);
          add(std::span(reinterpret_cast<const uint8_t*>(v.data()), sizeof v));
        }
  }
  return formats::sha256_hex(text);
}

// A pick file as read: missing, present but not one this user may trust
// (variant.h), or its bytes.
struct PickFile {
  enum class Status { Missing, Untrusted, Read } status = Status::Missing;
  std::string bytes;
};

PickFile read_pick_file(const fs::path& path) {
  PickFile f;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    // A symbolic link (ELOOP) is there but refused; anything else counts as missing.
    if (errno == ELOOP) f.status = PickFile::Status::Untrusted;
    return f;
  }
  struct stat st {};
  f.status = PickFile::Status::Untrusted;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_uid == ::geteuid() && !(st.st_mode & (S_IWGRP | S_IWOTH)) &&
      st.st_size < (1 << 20)) {
    f.bytes.resize(size_t(st.st_size));
    if (::read(fd, f.bytes.data(), f.bytes.size()) == ssize_t(f.bytes.size())) f.status = PickFile::Status::Read;
  }
  ::close(fd);
  return f;
}

}  // namespace

std::string texel_format_name(smash::TexelFormat f) {
  for (auto& [n, v] : kTexelFormats)
    if (v == f) return n;
  return "?";
}

smash::Scene apply_variant(const smash::Scene& base, const Variant& v) {
  smash::Scene s = base;
  if (v.textures)
    for (auto& t : s.textures) t.texture = convert(t.texture, *v.textures);
  if (v.packets && s.module.levels.size() == 2) {
    auto& out0 = s.module.levels[0].outputs.params;
    auto& in1 = s.module.levels[1].inputs.params;
    for (size_t k = 0; k + 1 < out0.size() && k < in1.size(); ++k) {
      out0[k].storage = in1[k].storage = *v.packets;
      out0[k].normalized = in1[k].normalized = true;
    }
    s.module = formats::read_smb(formats::write_smb(s.module, base.artifact));
  }
  return s;
}

bool meets(const smash::SceneTolerance& t, const ImageError& e) {
  return (!t.max_abs || e.max_abs <= *t.max_abs) && (!t.max_rms || e.rmse <= *t.max_rms) &&
         (!t.min_psnr || e.psnr >= *t.min_psnr) && (!t.max_bad_pixels || e.bad_pixels <= *t.max_bad_pixels);
}

std::string describe(const smash::SceneTolerance& t) {
  nlohmann::json j = nlohmann::json::object();
  if (t.max_abs) j["max_abs"] = *t.max_abs;
  if (t.max_rms) j["max_rms"] = *t.max_rms;
  if (t.min_psnr) j["psnr"] = *t.min_psnr;
  if (t.max_bad_pixels) j["max_bad_pixels"] = *t.max_bad_pixels;
  return j.dump();
}

fs::path pick_cache_dir() { return shc_cache_root() / "picks"; }

fs::path pick_path(const std::string& scene_file, const smash::Scene& scene) {
  return pick_cache_dir() / (key_of(scene_file, scene) + ".json");
}

fs::path store_pick(const std::string& scene_file, const smash::Scene& scene, const Pick& pick, const ImageError& e,
                    double median_ms) {
  const fs::path dir = pick_cache_dir();
  smash::native::prepare_cache_dir(dir);  // 0700; throws when it may not be trusted
  const Variant& v = pick.variant;
  nlohmann::json j = {
      {"scene", scene_file},
      {"variant", v.name},
      {"precision", std::string(smash::precision_name(v.precision))},
      {"textures", v.textures ? nlohmann::json(texel_format_name(*v.textures)) : nlohmann::json(nullptr)},
      {"parameters", v.packets ? nlohmann::json(std::string(formats::storage_name(*v.packets))) : nlohmann::json(nullptr)},
      {"engine", std::string(smash::engine_kind_name(pick.engine))},
      {"measured", {{"median_ms", median_ms}, {"max_abs", e.max_abs}, {"rmse", e.rmse},
                    {"psnr_db", std::isinf(e.psnr) ? nlohmann::json(nullptr) : nlohmann::json(e.psnr)},
                    {"bad_pixels", e.bad_pixels}}},
      {"tolerance", nlohmann::json::parse(describe(*scene.tolerance))}};
  const fs::path path = pick_path(scene_file, scene);
  const std::string text = j.dump(2) + "\n";
  formats::write_file_atomic(path.string(), std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
  return path;
}

Pick load_pick(const std::string& scene_file, const smash::Scene& scene) {
  const std::string size = std::to_string(scene.width) + "x" + std::to_string(scene.height);
  const std::string run_bench = "run `shc bench --pick " + scene_file + " --size " + size +
                                "` first (the scene needs a \"tolerance\", docs/scene.md)";
  if (!scene.tolerance)
    throw std::runtime_error(scene_file + ": --precision auto needs the scene's \"tolerance\" (the error it accepts, "
                             "e.g. \"tolerance\": {\"psnr\": 45}; docs/scene.md) and a pick: " + run_bench);
  const fs::path dir = pick_cache_dir();
  if (std::string why = smash::native::untrusted_cache_dir(dir); !why.empty())
    throw std::runtime_error(scene_file + ": no pick for --precision auto: " + why + "; " + run_bench);
  const fs::path path = pick_path(scene_file, scene);
  const PickFile file = read_pick_file(path);
  if (file.status == PickFile::Status::Missing)
    throw std::runtime_error(scene_file + ": no pick for --precision auto at " + size +
                             " for this scene, artifact and textures (a change of any needs a new pick); " + run_bench);
  if (file.status == PickFile::Status::Untrusted)
    throw std::runtime_error(path.string() + ": the pick may not be trusted (not a regular file of this user, or "
                             "others may write it); delete it and " + run_bench);
  const std::string& text = file.bytes;
  Pick p;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    p.variant.name = j.at("variant").get<std::string>();
    auto prec = smash::precision_from_name(j.at("precision").get<std::string>());
    auto eng = smash::engine_kind_from_name(j.at("engine").get<std::string>());
    if (!prec || !eng) throw std::runtime_error("bad precision or engine");
    p.variant.precision = *prec;
    p.engine = *eng;
    if (!j.at("textures").is_null()) {
      p.variant.textures = texel_format_from_name(j["textures"].get<std::string>());
      if (!p.variant.textures) throw std::runtime_error("bad texture storage");
    }
    if (!j.at("parameters").is_null()) {
      p.variant.packets = formats::storage_from_name(j["parameters"].get<std::string>());
      if (!p.variant.packets) throw std::runtime_error("bad parameter storage");
    }
  } catch (const std::exception& ex) {
    throw std::runtime_error(path.string() + ": not a pick shc wrote (" + ex.what() + "); delete it and " + run_bench);
  }
  return p;
}

}  // namespace shc
