// Reading and writing .smb artifacts (formats/SPEC.md documents every byte).
//
// read_smb is the edge of the machine: it checks the header, every section,
// every index and the control flow, and throws FormatError naming the rule,
// section and byte offset of the first violation. A Module it returns can be
// trusted by the interpreter without further checks.
//
// write_smb is deterministic (same Module, same bytes) and refuses a Module
// that read_smb would refuse: it encodes, then validates its own output.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "formats/error.h"
#include "formats/limits.h"
#include "formats/module.h"

namespace formats {

// Section ids (SPEC.md, "Sections").
enum class SectionId : uint32_t {
  Constants = 1,
  Bindings = 2,
  Host = 3,
  Layout = 4,  // one per level
  Code = 5,    // one per level
  Debug = 6,   // optional
};
std::string_view section_name(uint32_t id);  // "CONSTANTS" ... or "unknown"

struct ReadOptions {
  Limits limits;
  std::string source_name = "<memory>";  // used in error messages
};

Module read_smb(std::span<const uint8_t> bytes, const ReadOptions& options = {});
// `source_name` names the module in the error a refusal throws (for
// example the text file it was assembled from); offsets refer to the bytes
// the writer produced.
std::vector<uint8_t> write_smb(const Module& m, std::string_view source_name = "<module being written>");

// The encoder without the validation step, for tests that craft bad files.
std::vector<uint8_t> encode_smb_unchecked(const Module& m);

// The header fields a reader can always read (they keep their place in every
// format version), for tools that report on a file they refuse.
struct SmbHeaderInfo {
  uint16_t major = 0, minor = 0;
  Producer producer;
  std::vector<std::string> features;
};
// Throws FormatError if even the fixed header is unreadable.
SmbHeaderInfo read_smb_header(std::span<const uint8_t> bytes, const ReadOptions& options = {});

uint32_t crc32(std::span<const uint8_t> bytes);

// Whole-file helpers: read a file (formats::open_input_file: a regular file,
// refused over the size limit) and write one through a temporary (see
// create_temporary_beside) and a rename, so a crash never leaves a truncated
// artifact where a good one was.
std::vector<uint8_t> read_file_bytes(const std::string& path, uint64_t max_bytes);
void write_file_atomic(const std::string& path, std::span<const uint8_t> bytes);

// Writes files that belong together (an artifact and its manifest, with the
// textures of a module) as one step: every file is first written to a
// temporary beside its destination (create_temporary_beside, formats/file_io.h:
// an unpredictable name, O_CREAT | O_EXCL | O_NOFOLLOW) and flushed; only when all of them are
// complete are they renamed into place, in the order given. A failure before
// the renames (no space, a destination that is a directory, the same path
// twice) removes the temporaries and leaves every previous file as it was.
// The renames themselves are not atomic together: a crash, or a rename that
// fails, between two of them leaves the files renamed first new and the
// others old (the message of a failed rename names the files it replaced).
// So give the self-contained file first and the file that describes it last:
// .smb before .json, whose pair check (a SHA-256 of the .smb) then refuses a
// stale manifest beside a new artifact instead of trusting it.
struct FileToWrite {
  std::string path;
  std::span<const uint8_t> bytes;
};
void write_files_atomic(std::span<const FileToWrite> files);

}  // namespace formats
