// shc subcommands. Each add_* registers one subcommand on the CLI11 app; the
// callback throws formats::FormatError (or std::exception) on failure, which
// main() turns into one message on stderr and exit status 1.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>

#include "formats/limits.h"

namespace shc {

void add_asm_command(CLI::App& app);
void add_dis_command(CLI::App& app);
void add_validate_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_build_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_native_command(CLI::App& app);
void add_trace_command(CLI::App& app);

// --size WIDTHxHEIGHT (shc render, shc trace); throws naming the option.
void parse_size(const std::string& text, uint32_t& w, uint32_t& h);

// The .smb reader's limits (docs/limits.md), as --limit NAME=VALUE sets them.
formats::Limits& reader_limits();
void set_limit(const std::string& name_eq_value);
void add_limit_option(CLI::App* cmd);

// shc's per-user cache: $SHC_CACHE_DIR, else $XDG_CACHE_HOME/shc, else
// ~/.cache/shc (generators of shc build, picks of shc bench --pick).
std::filesystem::path shc_cache_root();

// Thrown by a command that has already told the user what went wrong: main()
// exits with `code` and prints nothing more.
struct Exit {
  int code = 1;
};

}  // namespace shc
