// Native code for SMASH programs (docs/native.md): what `shc native` and
// `shc build` need to make it, and where the runtime trusts it from.
//
// Native code is code execution, and an artifact can come from anywhere, so
// the runtime never loads an object because it lies beside an artifact. It
// loads one only from
//  - the per-user cache (cache_dir()): a folder the user owns that no one
//    else may write (mode 0700 when created here), holding each object under
//    a key of everything that went into it (cache_key), or
//  - a path the host names (Context::set_native_object, smash_set_native_object,
//    shc render --native-object), which the host vouches for.
// An object is used only when it says it was made from the same program
// bytes, by this emitter, for this ABI and for an instruction set this CPU
// has; otherwise the interpreter runs (engine Auto) or the draw fails
// (engine Native).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "formats/module.h"

namespace smash::native {

// The SHA-256 (hex) of formats::write_smb(m): the program's identity.
std::string program_sha256(const formats::Module& m);

// The instruction sets objects are built for: "x86-64" (baseline) and
// "x86-64-avx2". The runtime takes the best one the CPU has.
std::vector<std::string> isas();
bool cpu_supports(std::string_view isa);

// The compiler libsmash was configured with and the flags objects are
// compiled with (pinned: no fast-math, no contraction into FMA).
struct Toolchain {
  std::string compiler;     // the C++ compiler's path
  std::string compiler_id;  // e.g. "GNU 12.2.0"
  std::vector<std::string> flags(std::string_view isa) const;
  // The compiler's arguments (after its path) that compile the generated
  // `source` for `isa` into the shared object `object`, with the include
  // folders `includes`; with `precompiled_header` (a header_path below
  // whose compiled form the caller has checked with
  // untrusted_precompiled_header), the compiler reads the generated code's
  // includes from it instead of parsing them: the same object, compiled
  // in less time.
  std::vector<std::string> compile_arguments(std::string_view isa, const std::vector<std::string>& includes,
                                             const std::string& source, const std::string& object,
                                             const std::string& precompiled_header = {}) const;
  // An object in parts (generate_sources): the arguments that compile one
  // part's `source` into the relocatable `part` (the same flags, -c), and
  // those that link the parts into the shared object `object`.
  std::vector<std::string> compile_part_arguments(std::string_view isa, const std::vector<std::string>& includes,
                                                  const std::string& source, const std::string& part,
                                                  const std::string& precompiled_header = {}) const;
  std::vector<std::string> link_arguments(std::string_view isa, const std::vector<std::string>& parts,
                                          const std::string& object) const;
  // The arguments that compile `header` (precompiled_header_source()) into
  // `compiled` (the header's path + ".gch") with the flags of `isa`.
  std::vector<std::string> precompile_arguments(std::string_view isa, const std::vector<std::string>& includes,
                                                const std::string& header, const std::string& compiled) const;
};
const Toolchain& toolchain();

// The precompiled header of what the generated code includes
// (formats/native/gang.h and, through it, formats/semantics and the C++
// library), one per instruction set: a one-line header in the cache folder
// `dir`, named by a key of everything that goes into it (the same inputs
// as an object's key but the program), and its compiled form beside it
// (the header's path + ".gch"). It is compiler input, so anyone who may
// write it may put code into every object compiled with it: it is used
// only from a trusted cache folder (untrusted_cache_dir) and only where
// both files are regular files (not symbolic links) that belong to the
// user and no one else may write (docs/native.md).
std::filesystem::path precompiled_header_path(const std::filesystem::path& dir, std::string_view isa);
std::string precompiled_header_source();
// "" when the precompiled header `header` (a precompiled_header_path) and
// its compiled form may be given to the compiler, else why not.
std::string untrusted_precompiled_header(const std::filesystem::path& header);

// The emitter's C++ for `m` (every level, every precision mode), recorded
// as made for `isa`; `name` is for comments.
std::string generate_source(const formats::Module& m, std::string_view isa, std::string_view name);
// The same object's source in `parts` translation units (1 to 4, each
// with some of the precision modes' code; the first holds the table the
// runtime reads), to compile in parallel and link (Toolchain above): the
// same code, in a fraction of the wall time where cores are idle.
std::vector<std::string> generate_sources(const formats::Module& m, std::string_view isa, std::string_view name,
                                          uint32_t parts);

// The per-user cache: $SMASH_NATIVE_CACHE, else $XDG_CACHE_HOME/smash/native,
// else $HOME/.cache/smash/native.
std::filesystem::path cache_dir();
// The key of the object for `m` on `isa`: the SHA-256 of the program bytes,
// the emitter version, the ABI, the semantics headers, the compiler and its
// flags, and the ISA.
std::string cache_key(const formats::Module& m, std::string_view isa);
std::filesystem::path cache_path(const formats::Module& m, std::string_view isa);
// Creates the cache folder (mode 0700) if missing; throws std::runtime_error
// when it exists but may not be trusted (why not, and what to do).
void prepare_cache_dir(const std::filesystem::path& dir);
// "" when `dir` is a folder the runtime trusts objects in, else why not.
std::string untrusted_cache_dir(const std::filesystem::path& dir);

}  // namespace smash::native
