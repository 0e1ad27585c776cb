// Small file helpers shared by all loaders: whole-file reads (gzip transparently), atomic writes.
// Usage: std::string text = avln::graph::read_text_file("results.json.gz");
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace avln::graph {

// Reads a whole file; a gzip file (magic 1f 8b) is decompressed. Throws graph::Error naming the file.
std::string read_text_file(const std::filesystem::path& path);
// The same into `text`, whose memory is reused: a loop over many files reads each into one buffer.
void read_text_file(const std::filesystem::path& path, std::string& text);

// Writes `content` to `path` atomically (temporary file in the same folder, then rename). A path ending
// in ".gz" is gzip-compressed. Throws graph::Error naming the file.
void write_text_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace avln::graph
