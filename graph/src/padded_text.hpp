// Internal: a text file's bytes with simdjson's padding readable after them, copied as little as
// possible: memory-mapped (no copy out of the page cache) where the file's last page leaves room for
// the padding, else read into a buffer kept from file to file on this thread; gzip files are read and
// inflated (read_text_file).
// Usage: const PaddedText text(path); parse(text.view(), text.capacity());
// A mapped file truncated by another process while it is read makes the reading process fault (SIGBUS),
// as for any mapped file; the connectivity files are read once, at start-up.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string_view>

namespace avln::graph {

class PaddedText {
 public:
  explicit PaddedText(const std::filesystem::path& path);  // throws graph::Error naming the file
  ~PaddedText();
  PaddedText(const PaddedText&) = delete;
  PaddedText& operator=(const PaddedText&) = delete;

  std::string_view view() const noexcept { return {data_, size_}; }
  // Bytes readable from view().data(): at least size + simdjson::SIMDJSON_PADDING.
  std::size_t capacity() const noexcept { return capacity_; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0, capacity_ = 0;
  void* map_ = nullptr;  // the mapping, or null for the thread's buffer
};

}  // namespace avln::graph
