#include "padded_text.hpp"

#include <fcntl.h>
#include <simdjson.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <avln/graph/io.hpp>
#include <string>

namespace avln::graph {
namespace {

bool gzipped(const char* data, std::size_t size) {
  return size >= 2 && static_cast<unsigned char>(data[0]) == 0x1f &&
         static_cast<unsigned char>(data[1]) == 0x8b;
}

}  // namespace

PaddedText::PaddedText(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat info {};
  if (fd >= 0 && ::fstat(fd, &info) == 0 && S_ISREG(info.st_mode) && info.st_size > 0) {
    const std::size_t size = static_cast<std::size_t>(info.st_size);
    const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    // The rest of the last page reads as zeros: the padding, when it is long enough.
    const std::size_t rest = (page - size % page) % page;
    if (rest >= simdjson::SIMDJSON_PADDING) {
      void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (map != MAP_FAILED && !gzipped(static_cast<const char*>(map), size)) {
        ::close(fd);
        map_ = map;
        data_ = static_cast<const char*>(map);
        size_ = size;
        capacity_ = size + rest;
        return;
      }
      if (map != MAP_FAILED) ::munmap(map, size);
    }
  }
  if (fd >= 0) ::close(fd);
  // Otherwise read it (read_text_file names the file in its errors), with room for the padding.
  thread_local std::string text;
  std::error_code ignored;
  const auto size = std::filesystem::file_size(path, ignored);
  if (!ignored) text.reserve(static_cast<std::size_t>(size) + simdjson::SIMDJSON_PADDING);
  read_text_file(path, text);
  if (text.capacity() < text.size() + simdjson::SIMDJSON_PADDING)
    text.reserve(text.size() + simdjson::SIMDJSON_PADDING);
  data_ = text.data();
  size_ = text.size();
  capacity_ = text.capacity();
}

PaddedText::~PaddedText() {
  if (map_) ::munmap(map_, size_);
}

}  // namespace avln::graph
