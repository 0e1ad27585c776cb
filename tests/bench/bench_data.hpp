// Benchmarks' data folder: AVLN_DATA, else ../shared/data beside the project.
// Usage: const auto dir = avln::bench::data_dir();
#pragma once

#include <cstdlib>
#include <filesystem>

namespace avln::bench {

inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("AVLN_DATA"); env && *env) return env;
  return AVLN_DEFAULT_DATA;
}

}  // namespace avln::bench
