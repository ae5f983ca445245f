// The JSON manifest that describes an .smb (formats/manifest.schema.json).
//
// The manifest is derived from the module and the exact bytes written, so it
// cannot disagree with its artifact except by being paired with another one;
// check_pair refuses such a pair.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "formats/error.h"
#include "formats/module.h"

namespace formats {

inline constexpr int kManifestSchemaVersion = 1;

// The optional member that records how an artifact was built (shc build and
// the generators of the stub mainline write it; formats/manifest.schema.json):
//   "provenance": {"sources": [{"file", "sha256"}...], "params": ["NAME=VALUE"...],
//                  "target": null | {"file", "sha256"}, "options": ["-O1"...],
//                  "toolchain": {"libsh", "shc"?, "compiler"?, "compile_options"?: [...]}}
// parse_manifest checks its structure; check_manifest_matches leaves it out
// (the .smb does not record it). Manifests without it stay valid.
inline constexpr const char* kProvenanceKey = "provenance";

// `smb_file` is the artifact's file name as the manifest records it.
nlohmann::json make_manifest(const Module& m, std::span<const uint8_t> smb_bytes,
                             std::string_view smb_file);

// Parses manifest text and checks its structure (schema_version and the
// fields a runtime uses). Throws FormatError (rule manifest-*) naming the
// JSON path at fault.
nlohmann::json parse_manifest(std::string_view text, std::string_view source_name = "<manifest>");

// Throws FormatError (rule manifest-hash-mismatch) unless the manifest's
// SHA-256 is the hash of smb_bytes.
void check_pair(const nlohmann::json& manifest, std::span<const uint8_t> smb_bytes,
                std::string_view manifest_name, std::string_view smb_name);

// check_pair, then every field of the manifest against what the artifact
// itself says (make_manifest of `module`, read from smb_bytes): attributes,
// textures, layouts, capabilities, sizes, producer. The artifact's recorded
// file name may differ (a renamed pair stays a pair). Throws FormatError
// manifest-field-mismatch naming the JSON path of the first field that
// disagrees, so a manifest edited after it was written (keeping the right
// hash) is refused rather than trusted.
void check_manifest_matches(const nlohmann::json& manifest, const Module& module, std::span<const uint8_t> smb_bytes,
                            std::string_view manifest_name, std::string_view smb_name);

std::string sha256_hex(std::span<const uint8_t> bytes);

}  // namespace formats
