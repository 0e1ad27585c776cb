// The one rule for what a command writes: an existing output (a file, or a folder that is not empty) is
// replaced only with --overwrite, and the check comes before anything is read or computed. Training
// run folders keep their own --resume / --overwrite rule.
// Usage: avln::cli::refuse_existing_output(o.out, o.overwrite, "--out");
//        // throws avln::Error: "results.json: --out: exists (use --overwrite to replace it)"
#pragma once

#include <avln/graph/error.hpp>
#include <filesystem>
#include <string>

namespace avln::cli {

inline void refuse_existing_output(const std::string& path, bool overwrite, const std::string& option) {
  namespace fs = std::filesystem;
  if (overwrite || path.empty() || !fs::exists(path)) return;
  if (fs::is_directory(path) && fs::is_empty(path)) return;
  throw avln::Error(path, option, "exists (use --overwrite to replace it)");
}

}  // namespace avln::cli
