// shc asm, dis, validate, info: the tools over artifacts of the formats layer.
#include <charconv>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "formats/file_io.h"
#include "formats/limits.h"
#include "formats/manifest.h"
#include "formats/printable.h"
#include "formats/smb.h"
#include "formats/text.h"

namespace shc {

// The reader's limits (docs/limits.md), changed with --limit NAME=VALUE.
formats::Limits& reader_limits() {
  static formats::Limits l;
  return l;
}

// The text NAME=VALUE; the names, ranges and messages are formats' table
// (formats/limits.h), which the C ABI's smash_set_limit shares.
void set_limit(const std::string& text) {
  size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw std::runtime_error("--limit '" + text + "': expected NAME=VALUE; the limits are " +
                             formats::limit_names_list());
  std::string name = text.substr(0, eq), value = text.substr(eq + 1);
  try {
    uint64_t max = formats::max_limit_value(name);  // an unknown name is reported first
    uint64_t v = 0;
    auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
    if (value.empty() || ec != std::errc() || end != value.data() + value.size())
      throw std::runtime_error("--limit " + name + "=" + value + ": the value must be a whole number from 1 to " +
                               std::to_string(max));
    formats::set_limit(reader_limits(), name, v);
  } catch (const formats::LimitError& e) {
    throw std::runtime_error(std::string(e.kind() == formats::LimitError::Kind::UnknownName ? "--limit: " : "--limit ") +
                             e.what());
  }
}

void add_limit_option(CLI::App* cmd) {
  cmd->add_option_function<std::vector<std::string>>(
         "--limit", [](const std::vector<std::string>& v) { for (const auto& t : v) set_limit(t); },
         "Change a reader limit, NAME=VALUE (docs/limits.md), e.g. max_file_bytes=268435456 (repeatable)")
      ->take_all();
}

namespace {

namespace fs = std::filesystem;

std::string read_text(const std::string& path, uint64_t max_bytes) {
  std::vector<uint8_t> bytes = formats::read_file_bytes(path, max_bytes);
  return std::string(bytes.begin(), bytes.end());
}

formats::Module load_smb(const std::string& path, std::vector<uint8_t>* bytes_out = nullptr) {
  formats::ReadOptions options;
  options.limits = reader_limits();
  options.source_name = path;
  std::vector<uint8_t> bytes = formats::read_file_bytes(path, options.limits.max_file_bytes);
  formats::Module m = formats::read_smb(bytes, options);
  if (bytes_out) *bytes_out = std::move(bytes);
  return m;
}

std::string sibling_manifest(const std::string& smb) { return fs::path(smb).replace_extension(".json").string(); }

void write_text_atomic(const std::string& path, const std::string& text) {
  formats::write_file_atomic(path, std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

std::string layout_table(const nlohmann::json& layout) {
  std::ostringstream out;
  for (const auto& p : layout["params"]) {
    std::string storage = p["storage"].get<std::string>() + "x" + std::to_string(p["components"].get<int>());
    if (p["storage"] != "f32" && !p["normalized"].get<bool>()) storage += " int";
    out << "      " << std::left << std::setw(16) << p["name"].get<std::string>() + " " << std::setw(10)
        << p["semantic"].get<std::string>() << std::setw(10) << storage << "byte " << p["byte_offset"].get<int>()
        << "\n";
  }
  return out.str();
}

// How the artifact was built (a manifest's "provenance", formats/manifest.h;
// parse_manifest checked its structure).
void print_provenance(const nlohmann::json& p, std::ostream& out) {
  auto joined = [](const nlohmann::json& strings) {
    std::string s;
    for (const auto& v : strings) s += (s.empty() ? "" : " ") + v.get<std::string>();
    return s;
  };
  const nlohmann::json& tc = p["toolchain"];
  out << "built by   libsh " << tc["libsh"].get<std::string>();
  if (tc.contains("shc")) out << ", shc build " << tc["shc"].get<std::string>();
  if (tc.contains("compiler")) out << ", " << tc["compiler"].get<std::string>();
  out << "\n";
  if (p["sources"].empty()) out << "source     (not recorded)\n";
  for (const auto& f : p["sources"])
    out << "source     " << f["file"].get<std::string>() << "  sha256 " << f["sha256"].get<std::string>() << "\n";
  out << "params     " << (p["params"].empty() ? std::string("(none)") : joined(p["params"])) << "\n";
  out << "target     "
      << (p["target"].is_null() ? std::string("(the default target)")
                                : p["target"]["file"].get<std::string>() + "  sha256 " +
                                      p["target"]["sha256"].get<std::string>())
      << "\n";
  out << "options    " << joined(p["options"]) << "\n";
  if (tc.contains("compile_options")) out << "compiled   " << joined(tc["compile_options"]) << "\n";
}

void print_manifest(const nlohmann::json& j, std::ostream& out) {
  out << "artifact   " << j["artifact"]["file"].get<std::string>() << " (" << j["artifact"]["bytes"] << " bytes, format "
      << j["artifact"]["format_version"].get<std::string>() << ")\n";
  out << "sha256     " << j["artifact"]["sha256"].get<std::string>() << "\n";
  out << "producer   " << j["producer"]["name"].get<std::string>() << " " << j["producer"]["version"].get<std::string>()
      << "\n";
  if (auto p = j.find(formats::kProvenanceKey); p != j.end()) print_provenance(*p, out);
  std::string caps;
  for (const auto& c : j["capabilities"]) caps += (caps.empty() ? "" : ", ") + c.get<std::string>();
  out << "requires   " << (caps.empty() ? "(nothing beyond the base machine)" : caps) << "\n";
  out << "\nattributes\n";
  if (j["attributes"].empty()) out << "  (none)\n";
  for (const auto& a : j["attributes"]) {
    std::ostringstream def;
    for (const auto& v : a["default"]) def << (def.tellp() ? " " : "") << v;
    out << "  " << std::left << std::setw(27) << a["name"].get<std::string>() + " " << std::setw(14)
        << a["kind"].get<std::string>() << std::setw(10) << a["semantic"].get<std::string>() << "c" << std::setw(5)
        << a["slot"].get<int>() << (a["hidden"].get<bool>() ? "hidden  " : "        ") << def.str() << "\n";
  }
  out << "\ntextures\n";
  if (j["textures"].empty()) out << "  (none)\n";
  for (const auto& t : j["textures"])
    out << "  " << std::left << std::setw(27) << t["name"].get<std::string>() + " " << std::setw(6)
        << t["target"].get<std::string>() << t["channels"].get<int>() << " channels  t" << t["unit"].get<int>() << "\n";
  out << "\nlevels\n";
  for (const auto& l : j["levels"]) {
    out << "  level " << l["level"].get<int>() << " (" << l["stage"].get<std::string>() << "): "
        << l["instructions"].get<int>() << " instructions, " << l["temps"].get<int>() << " temporaries\n";
    out << "    inputs (" << l["inputs"]["words"].get<int>() << " words)\n" << layout_table(l["inputs"]);
    out << "    outputs (" << l["outputs"]["words"].get<int>() << " words)\n" << layout_table(l["outputs"]);
  }
  out << "\nhost program: " << j["host_program"]["instructions"].get<int>() << " instructions\n";
}

}  // namespace

void add_asm_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("asm", "Assemble a text program (.sasm) into a .smb artifact and its manifest");
  auto input = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  auto manifest = std::make_shared<std::string>();
  cmd->add_option("input", *input, "Text program to assemble")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", *output, "Artifact to write (default: the input with .smb)");
  cmd->add_option("--manifest", *manifest, "Manifest to write (default: the artifact with .json)");
  cmd->callback([=] {
    std::string out = output->empty() ? fs::path(*input).replace_extension(".smb").string() : *output;
    std::string man = manifest->empty() ? sibling_manifest(out) : *manifest;
    formats::Module m = formats::assemble(read_text(*input, formats::kMaxTextFileBytes), *input);
    std::vector<uint8_t> bytes = formats::write_smb(m, *input + " (as assembled)");
    nlohmann::json j = formats::make_manifest(m, bytes, fs::path(out).filename().string());
    // One step (formats::write_files_atomic): both files are staged whole
    // before either replaces its old version, and the .smb is renamed first,
    // so a crash between the two renames leaves a new .smb beside an old
    // .json, which every pair check refuses (manifest-hash-mismatch).
    std::string text = j.dump(2) + "\n";
    const formats::FileToWrite files[] = {
        {out, bytes}, {man, std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size())}};
    formats::write_files_atomic(files);
    std::cout << "wrote " << out << " (" << bytes.size() << " bytes) and " << man << "\n";
  });
}

void add_dis_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("dis", "Disassemble a .smb artifact into its canonical text form");
  auto input = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  cmd->add_option("input", *input, "Artifact to disassemble")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", *output, "Write the text here instead of standard output");
  add_limit_option(cmd);
  cmd->callback([=] {
    std::string text = formats::disassemble(load_smb(*input));
    if (output->empty())
      std::cout << text;
    else
      write_text_atomic(*output, text);
  });
}

void add_validate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "validate", "Check a .smb artifact (and its manifest, if given or found beside it) against every rule of the format");
  auto input = std::make_shared<std::string>();
  auto manifest = std::make_shared<std::string>();
  cmd->add_option("input", *input, "Artifact to check")->required()->check(CLI::ExistingFile);
  cmd->add_option("--manifest", *manifest, "Manifest to check against the artifact (default: the artifact with .json, if present)");
  add_limit_option(cmd);
  cmd->callback([=] {
    std::vector<uint8_t> bytes;
    formats::Module m = load_smb(*input, &bytes);
    std::string man = *manifest;
    if (man.empty() && fs::exists(sibling_manifest(*input))) man = sibling_manifest(*input);
    if (!man.empty()) {
      nlohmann::json j = formats::parse_manifest(read_text(man, formats::kMaxManifestBytes), man);
      formats::check_manifest_matches(j, m, bytes, man, *input);
    }
    size_t instructions = m.host.code.size();
    for (const auto& l : m.levels) instructions += l.program.code.size();
    std::cout << *input << ": valid (" << m.levels.size() << " levels, " << instructions << " instructions"
              << (man.empty() ? "" : ", manifest " + man + " matches") << ")\n";
  });
}

void add_info_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Print an artifact's manifest (attributes, textures, layouts) as tables");
  auto input = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("input", *input, "A .json manifest, or a .smb artifact (its manifest is derived)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", *json, "Print the manifest as JSON instead of tables");
  add_limit_option(cmd);
  cmd->callback([=] {
    nlohmann::json j;
    if (fs::path(*input).extension() == ".json") {
      j = formats::parse_manifest(read_text(*input, formats::kMaxManifestBytes), *input);
      // With its artifact beside it, a manifest is printed only if it says
      // what the artifact says.
      std::string smb = fs::path(*input).replace_extension(".smb").string();
      if (fs::exists(smb)) {
        std::vector<uint8_t> bytes;
        formats::Module m = load_smb(smb, &bytes);
        formats::check_manifest_matches(j, m, bytes, *input, smb);
      }
    } else {
      std::vector<uint8_t> bytes;
      formats::Module m = load_smb(*input, &bytes);
      j = formats::make_manifest(m, bytes, fs::path(*input).filename().string());
      // How it was built is only in its manifest: shown when the manifest
      // beside it is the artifact's.
      std::string beside = sibling_manifest(*input);
      if (fs::exists(beside)) {
        try {
          nlohmann::json b = formats::parse_manifest(read_text(beside, formats::kMaxManifestBytes), beside);
          formats::check_manifest_matches(b, m, bytes, beside, *input);
          if (b.contains(formats::kProvenanceKey)) j[formats::kProvenanceKey] = b[formats::kProvenanceKey];
        } catch (const formats::FormatError&) {  // another build's manifest: it says nothing of this artifact
        }
      }
    }
    if (*json) {
      std::cout << j.dump(2) << "\n";  // JSON escapes control characters itself
    } else {
      // A manifest read alone may hold any text: escape what a terminal
      // would interpret (formats/printable.h).
      std::ostringstream text;
      print_manifest(j, text);
      std::cout << formats::printable(text.str(), true);
    }
  });
}

}  // namespace shc
