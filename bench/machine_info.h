// What the benchmarks print about the machine they ran on: the CPU model
// (/proc/cpuinfo) and the load average (/proc/loadavg), "?" where unknown.
#pragma once

#include <cstdio>
#include <cstring>
#include <string>

namespace bench {

inline std::string cpu_model() {
  std::string model = "?";
  if (FILE* f = std::fopen("/proc/cpuinfo", "r")) {
    char line[512];
    while (std::fgets(line, sizeof line, f)) {
      if (std::strncmp(line, "model name", 10) == 0) {
        const char* colon = std::strchr(line, ':');
        model = colon ? colon + 2 : line;
        model.erase(model.find_last_not_of("\n") + 1);
        break;
      }
    }
    std::fclose(f);
  }
  return model;
}

inline std::string load_average() {
  std::string load = "?";
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    char line[128] = {};
    if (std::fgets(line, sizeof line, f)) load = std::string(line, std::strcspn(line, "\n"));
    std::fclose(f);
  }
  return load;
}

}  // namespace bench
