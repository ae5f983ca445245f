// shc: the Sh + SMASH toolchain driver.
#include <csignal>
#include <iostream>

#include "commands.h"
#include "formats/error.h"

int main(int argc, char** argv) {
  // A file-size limit (or a full quota) makes write() fail with EFBIG instead
  // of killing the process, so the writer can remove its temporary file and
  // report the error; the previous artifact stays as it was.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"shc: the Sh + SMASH shader toolchain (SMASH artifacts: .smb programs and .json manifests)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("shc ") + SH_SMASH_VERSION);
  shc::add_asm_command(app);
  shc::add_dis_command(app);
  shc::add_validate_command(app);
  shc::add_info_command(app);
  shc::add_render_command(app);
  shc::add_bench_command(app);
  shc::add_build_command(app);
  shc::add_native_command(app);
  shc::add_trace_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const shc::Exit& e) {
    return e.code;
  } catch (const formats::FormatError& e) {
    std::cerr << "shc: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "shc: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
