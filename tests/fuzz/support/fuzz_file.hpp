// Scratch files for the fuzz targets whose parser takes a path: one private folder per process, removed
// at exit. Usage: const auto path = avln::fuzz::write_input("results.json", data, size);
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace avln::fuzz {

// The process's scratch folder (created on first use).
const std::filesystem::path& scratch_dir();
// Writes the bytes to `<scratch>/<name>` (replacing it) and returns the path.
std::filesystem::path write_input(const std::string& name, const std::uint8_t* data, std::size_t size);

}  // namespace avln::fuzz
