// Feature caches with hand-made headers whose offsets pass the size and checksum tests only by wrapping
// around 2^64 or by pointing at a misaligned row (findings of tests/fuzz/feature_cache_fuzz): open must
// refuse them in one line instead of reading outside the mapping.
#include <gtest/gtest.h>

#include <avln/graph/error.hpp>
#include <avln/graph/features/feature_cache.hpp>
#include <cstdint>
#include <cstring>
#include <string>

#include "test_data.hpp"

namespace {

using avln::graph::FeatureCache;

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

struct Header {
  std::uint64_t data_offset = 0;
  std::uint64_t count = 1;
  std::uint64_t index_offset = 0;
  std::uint64_t index_bytes = 0;  // 0: the size of the index
};

template <class T>
void append(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

// A float32 cache with D = 1 (rows of 144 bytes): the header, zero padding up to `body_offset` (where
// the rows would start), `rows` zero rows, then one index row (fuzzscan, v0) and its correct checksum.
std::string cache_bytes(const Header& h, std::size_t body_offset, std::size_t rows) {
  std::string index;
  append(index, std::uint32_t{8});
  append(index, std::uint32_t{2});
  index += "fuzzscanv0";
  std::uint64_t checksum = 1469598103934665603ull;  // FNV-1a-64, as feature_cache.hpp specifies
  for (unsigned char c : index) checksum = (checksum ^ c) * 1099511628211ull;
  std::string out = "AVLNFEAT";
  append(out, std::uint32_t{1});  // version
  append(out, std::uint32_t{0});  // float32
  append(out, std::uint64_t{1});  // D
  append(out, h.count);
  append(out, h.data_offset);
  append(out, h.index_offset);
  append(out, h.index_bytes == 0 ? std::uint64_t{index.size()} : h.index_bytes);
  append(out, checksum);
  out.resize(body_offset + rows * 144, '\0');
  return out + index;
}

std::string open_error(const std::string& name, const std::string& bytes) {
  const auto path =
      avln::test::write_file(avln::test::temp_dir("cache-header-" + name) / "c.avlnfeat", bytes);
  return avln::test::error_of<avln::graph::Error>([&] {
    const auto cache = FeatureCache::open(path);
    std::vector<float> views(36);
    cache.copy_views("fuzzscan", "v0", views);
  });
}

TEST(FeatureCacheHeader, DataOffsetWrappingAroundIsRefused) {
  // data offset 2^64 - 80: data offset + 1 row wraps to the index offset 64, right after the header.
  const std::string bytes = cache_bytes({.data_offset = std::uint64_t(0) - 80, .index_offset = 64}, 64, 0);
  EXPECT_CONTAINS(open_error("wrap", bytes), "c.avlnfeat: header: inconsistent offsets");
}

TEST(FeatureCacheHeader, IndexBytesWrappingAroundAreRefused) {
  // No rows at data offset 2^63; index offset + index bytes wraps to the file size.
  const std::uint64_t far = std::uint64_t{1} << 63;
  const std::string bytes =
      cache_bytes({.data_offset = far, .count = 0, .index_offset = far, .index_bytes = 82 + far}, 64, 0);
  EXPECT_CONTAINS(open_error("index-wrap", bytes), "c.avlnfeat: header: inconsistent offsets");
}

TEST(FeatureCacheHeader, MisalignedRowsAreRefused) {
  // Rows at offset 65: float32 values the mapped views would hand out misaligned.
  const std::string bytes = cache_bytes({.data_offset = 65, .index_offset = 65 + 144}, 65, 1);
  EXPECT_CONTAINS(open_error("misaligned", bytes), "c.avlnfeat: header: inconsistent offsets");
}

TEST(FeatureCacheHeader, TheSameLayoutAtAnAlignedOffsetReads) {
  const std::string bytes = cache_bytes({.data_offset = 64, .index_offset = 64 + 144}, 64, 1);
  EXPECT_EQ(open_error("aligned", bytes), "no error");
}

}  // namespace
