// What `shc build` and `shc native` share: running the compiler, and where
// the headers and libraries it compiles against are (the build tree or the
// install prefix this shc belongs to).
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace shc {

struct Toolchain {
  std::string where;  // "build tree" or "install at PREFIX"
  std::vector<std::string> includes;
  std::vector<std::string> libs;
};

// The build tree's headers and libraries when this shc is the build tree's,
// else the install prefix's; exits with a message when they are missing.
Toolchain find_toolchain(bool verbose);

// Starts argv (no shell), stdout and stderr inherited; returns its pid.
pid_t start_process(const std::vector<std::string>& argv, bool verbose);
// A waitpid status as an exit status: the process's, or 128 + the signal
// that ended it.
int exit_status(int status);
// Runs argv to the end; returns exit_status.
int run_process(const std::vector<std::string>& argv, bool verbose);

}  // namespace shc
