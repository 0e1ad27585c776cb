// Edits a string inside a saved checkpoint (a zip of pickled entries) in place, fixing the entry's
// CRC-32, so tests can forge a checkpoint of another kind or format without libtorch.
// Usage: auto bytes = graph::read_text_file(f);  avln::test::replace_pickled_string(bytes, "a", "b");
#pragma once

#include <cstdint>
#include <string>

namespace avln::test {

inline std::uint32_t crc32(const char* data, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= static_cast<unsigned char>(data[i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

inline std::uint32_t read_u32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}

inline std::uint16_t read_u16(const std::string& b, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(b[at]) |
                                    (static_cast<unsigned char>(b[at + 1]) << 8));
}

// Replaces the first `from` by `to` (same length) in the stored (uncompressed) entry that holds it,
// and rewrites that entry's CRC wherever it is recorded.
inline bool replace_in_entry(std::string& bytes, const std::string& from, const std::string& to) {
  if (from.size() != to.size()) return false;
  const auto at = bytes.find(from);
  if (at == std::string::npos) return false;
  // The central-directory entry whose data covers `at`.
  for (std::size_t cd = bytes.find("PK\x01\x02"); cd != std::string::npos;
       cd = bytes.find("PK\x01\x02", cd + 4)) {
    const std::uint32_t size = read_u32(bytes, cd + 20);
    const std::size_t local = read_u32(bytes, cd + 42);
    const std::size_t data = local + 30 + read_u16(bytes, local + 26) + read_u16(bytes, local + 28);
    if (at < data || at >= data + size) continue;
    const std::uint32_t old_crc = read_u32(bytes, cd + 16);
    bytes.replace(at, from.size(), to);
    const std::uint32_t new_crc = crc32(bytes.data() + data, size);
    std::string o(4, '\0'), n(4, '\0');
    for (int i = 0; i < 4; ++i) {
      o[static_cast<std::size_t>(i)] = static_cast<char>((old_crc >> (8 * i)) & 0xFF);
      n[static_cast<std::size_t>(i)] = static_cast<char>((new_crc >> (8 * i)) & 0xFF);
    }
    for (std::size_t p = bytes.find(o); p != std::string::npos; p = bytes.find(o, p + 4))
      bytes.replace(p, 4, n);
    return true;
  }
  return false;
}

// A pickled string (BINUNICODE) of the checkpoint's data: its opcode and length, then the text.
inline std::string pickled(const std::string& text) {
  return std::string("X") + static_cast<char>(text.size()) + std::string(3, '\0') + text;
}

}  // namespace avln::test
