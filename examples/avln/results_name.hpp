// The name a results file goes by in pictures and reports: its file name without ".json" / ".gz".
// Usage: avln::cli::results_name("out/follower_val_seen.json.gz");  // "follower_val_seen"
#pragma once

#include <filesystem>
#include <string>

namespace avln::cli {

inline std::string results_name(const std::string& file) {
  auto name = std::filesystem::path(file).filename().string();
  for (const std::string ext : {".gz", ".json"})
    if (name.size() > ext.size() && name.ends_with(ext)) name.resize(name.size() - ext.size());
  return name;
}

}  // namespace avln::cli
