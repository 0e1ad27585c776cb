// Which model an avln checkpoint holds ("follower", "active", ...), read without building the model,
// so that a program can pick the right loader.
// Usage: if (avln::policy::checkpoint_kind("run/best.pt") == "active") { ... }
#pragma once

#include <filesystem>
#include <string>

namespace avln::policy {

// Throws policy::Error naming the file for an unreadable file or a checkpoint of another format.
std::string checkpoint_kind(const std::filesystem::path& file);

}  // namespace avln::policy
