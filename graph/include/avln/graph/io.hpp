// Small file helpers shared by all loaders: whole-file reads (gzip transparently), atomic writes.
// Usage: std::string text = avln::graph::read_text_file("results.json.gz");
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace avln::graph {

// Reads a whole file; a gzip file (magic 1f 8b) is decompressed. Throws graph::Error naming the file.
std::string read_text_file(const std::filesystem::path& path);
// The same into `text`, whose memory is reused: a loop over many files reads each into one buffer.
void read_text_file(const std::filesystem::path& path, std::string& text);

// A file written atomically: the bytes go to a temporary file in the same folder, `<name>.tmp<digits>`,
// which commit() renames onto `path`. A kill at any moment leaves at `path` the old file (or none) or
// the complete new one, never a part. Every file avln writes goes through here, whole (below) or
// streamed (the feature cache). An error, or destruction before commit(), removes the temporary; a
// process killed first leaves it behind: nothing reads such a file, and no later run removes it (its
// name cannot tell a dead writer's from one still writing). Throws graph::Error naming `path`.
// Usage: AtomicFile f(path);  f.stream() << ...;  f.commit();
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  std::ofstream& stream() { return out_; }
  // Closes the temporary (an error if any write failed) and renames it onto the path.
  void commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes `content` to `path` atomically (an AtomicFile). A path ending in ".gz" is gzip-compressed.
// Throws graph::Error naming the file.
void write_text_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace avln::graph
