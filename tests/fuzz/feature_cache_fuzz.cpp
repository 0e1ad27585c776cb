// Fuzz target: a feature cache file (graph::FeatureCache::open, memory-mapped) and its rows read. The
// first input byte is a switch: when odd, the index checksum of the header is recomputed over the rest
// so that the mutations reach the index and the rows behind the checksum test.
// Usage: feature_cache_fuzz CORPUS_DIR   (tests/fuzz/run.sh builds and runs it)
#include <avln/graph/error.hpp>
#include <avln/graph/features/feature_cache.hpp>
#include <avln/graph/panorama.hpp>
#include <cstdint>
#include <cstring>
#include <fuzz_file.hpp>
#include <fuzz_inputs.hpp>
#include <fuzz_sink.hpp>
#include <vector>

namespace {

// Header fields (feature_cache.hpp): u64 index offset at 40, u64 index bytes at 48, u64 FNV-1a-64 at 56.
void fix_index_checksum(std::vector<std::uint8_t>& file) {
  if (file.size() < 64) return;
  std::uint64_t offset = 0, bytes = 0;
  std::memcpy(&offset, file.data() + 40, 8);
  std::memcpy(&bytes, file.data() + 48, 8);
  if (offset > file.size() || bytes > file.size() - offset) return;
  std::uint64_t h = 1469598103934665603ull;
  for (std::uint64_t i = offset; i < offset + bytes; ++i) {
    h ^= file[i];
    h *= 1099511628211ull;
  }
  std::memcpy(file.data() + 56, &h, 8);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::vector<std::uint8_t> file(data + 1, data + size);
  if (data[0] & 1) fix_index_checksum(file);
  try {
    const auto path = avln::fuzz::write_input("features.avlnfeat", file.data(), file.size());
    const auto cache = avln::graph::FeatureCache::open(path);
    std::vector<float> views(std::size_t{avln::graph::kViewCount} * cache.dim());
    for (const auto& viewpoint : avln::fuzz::kCacheViewpoints) {
      if (!cache.has(avln::fuzz::kCacheScan, viewpoint)) continue;
      cache.copy_views(avln::fuzz::kCacheScan, viewpoint, views);
      float sum = 0;  // read through the mapped span too (alignment, bounds)
      for (float x : cache.mapped_views(avln::fuzz::kCacheScan, viewpoint)) sum += x;
      for (float x : views) sum += x;
      avln::fuzz::keep(sum);
    }
  } catch (const avln::Error&) {
  }
  return 0;
}
