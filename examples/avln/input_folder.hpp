// A command's folder option checked before anything is read from it, so that a missing folder is
// reported as such (and not as the first file looked for inside it).
// Usage: avln::cli::require_folder(o.connectivity, "--connectivity");
//        // throws avln::Error: "/no/such: --connectivity: folder not found"
#pragma once

#include <avln/graph/error.hpp>
#include <filesystem>
#include <string>

namespace avln::cli {

inline void require_folder(const std::string& dir, const std::string& option) {
  if (std::filesystem::is_directory(dir)) return;
  throw avln::Error(dir, option, std::filesystem::exists(dir) ? "not a folder" : "folder not found");
}

}  // namespace avln::cli
