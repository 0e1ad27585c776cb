#include <fcntl.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <avln/graph/error.hpp>
#include <avln/graph/features/feature_cache.hpp>
#include <avln/graph/features/feature_tsv.hpp>
#include <avln/graph/io.hpp>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <utility>
#include <vector>

#include "float16.hpp"
#include "row_key.hpp"

namespace avln::graph {
namespace {

constexpr char kMagic[8] = {'A', 'V', 'L', 'N', 'F', 'E', 'A', 'T'};
constexpr std::uint64_t kDataOffset = 4096;

struct Header {
  char magic[8];
  std::uint32_t version;
  std::uint32_t type;
  std::uint64_t dim;
  std::uint64_t count;
  std::uint64_t data_offset;
  std::uint64_t index_offset;
  std::uint64_t index_bytes;
  std::uint64_t index_checksum;
};
static_assert(sizeof(Header) == 64);

std::uint64_t fnv1a(const unsigned char* data, std::size_t size) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= data[i];
    h *= 1099511628211ull;
  }
  return h;
}

std::size_t element_size(FeatureType type) { return type == FeatureType::float16 ? 2 : 4; }

// Every half's float value (256 KiB): a lookup is faster than converting bit by bit.
const std::vector<float>& half_table() {
  static const std::vector<float> table = [] {
    std::vector<float> t(65536);
    for (std::size_t h = 0; h < t.size(); ++h) t[h] = half_to_float(static_cast<std::uint16_t>(h));
    return t;
  }();
  return table;
}

template <class T>
void append_bytes(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

}  // namespace

std::size_t build_feature_cache(const std::filesystem::path& tsv, const std::filesystem::path& cache,
                                std::size_t dim, FeatureType type,
                                const std::function<void(std::size_t rows)>& on_row) {
  const std::string tsv_name = tsv.string();
  AtomicFile file(cache);  // a kill leaves the old cache or the new one (io.hpp)
  std::ofstream& out = file.stream();
  const std::vector<char> zeros(kDataOffset, 0);
  out.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));

  std::unordered_map<std::string, std::size_t> first_line;
  std::string index;
  std::vector<std::uint16_t> halves(kViewCount * dim);
  read_feature_tsv(tsv, dim, [&](const FeatureRow& row) {
    const auto [found, inserted] = first_line.emplace(feature_row_key(row.scan, row.viewpoint), row.line);
    if (!inserted)
      throw Error(tsv_name, fmt::format("line {} viewpoint {}", row.line, row.viewpoint),
                  fmt::format("duplicate viewpoint of scan {} (first on line {})", row.scan, found->second));
    if (type == FeatureType::float16) {
      for (std::size_t i = 0; i < row.features.size(); ++i) {
        if (std::fabs(row.features[i]) > kHalfMax)
          throw Error(tsv_name, fmt::format("line {} viewpoint {}", row.line, row.viewpoint),
                      fmt::format("feature {} of view {} is {}, beyond the float16 range +-65504", i % dim,
                                  i / dim, row.features[i]));
        halves[i] = float_to_half(row.features[i]);
      }
      out.write(reinterpret_cast<const char*>(halves.data()),
                static_cast<std::streamsize>(halves.size() * 2));
    } else {
      out.write(reinterpret_cast<const char*>(row.features.data()),
                static_cast<std::streamsize>(row.features.size_bytes()));
    }
    append_bytes(index, static_cast<std::uint32_t>(row.scan.size()));
    append_bytes(index, static_cast<std::uint32_t>(row.viewpoint.size()));
    index.append(row.scan).append(row.viewpoint);
    if (on_row) on_row(first_line.size());
  });
  Header header{};
  std::memcpy(header.magic, kMagic, sizeof(kMagic));
  header.version = kFeatureCacheVersion;
  header.type = static_cast<std::uint32_t>(type);
  header.dim = dim;
  header.count = first_line.size();
  header.data_offset = kDataOffset;
  header.index_offset = kDataOffset + header.count * kViewCount * dim * element_size(type);
  header.index_bytes = index.size();
  header.index_checksum = fnv1a(reinterpret_cast<const unsigned char*>(index.data()), index.size());
  out.write(index.data(), static_cast<std::streamsize>(index.size()));
  out.seekp(0);
  out.write(reinterpret_cast<const char*>(&header), sizeof(header));
  file.commit();
  return first_line.size();
}

FeatureCache FeatureCache::open(const std::filesystem::path& cache) {
  FeatureCache out;
  out.file_ = cache.string();
  const std::string& file = out.file_;
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error(file, "", fmt::format("cannot open file ({})", std::strerror(errno)));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || info.st_size < static_cast<off_t>(sizeof(Header))) {
    ::close(fd);
    throw Error(
        file, "",
        fmt::format("truncated cache: {} bytes, the header alone needs {}", info.st_size, sizeof(Header)));
  }
  out.map_size_ = static_cast<std::size_t>(info.st_size);
  void* map = ::mmap(nullptr, out.map_size_, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) throw Error(file, "", fmt::format("cannot map file ({})", std::strerror(errno)));
  out.map_ = static_cast<const unsigned char*>(map);

  Header header;
  std::memcpy(&header, out.map_, sizeof(header));
  if (std::memcmp(header.magic, kMagic, sizeof(kMagic)) != 0)
    throw Error(file, "header", "not an avln feature cache");
  if (header.version != kFeatureCacheVersion)
    throw Error(file, "header",
                fmt::format("cache version {}, this build reads version {}; rebuild it from the TSV",
                            header.version, kFeatureCacheVersion));
  if (header.type > 1) throw Error(file, "header", fmt::format("unknown feature type {}", header.type));
  out.type_ = static_cast<FeatureType>(header.type);
  if (header.dim == 0 || header.dim > (1u << 24))
    throw Error(file, "header", fmt::format("bad D {}", header.dim));
  out.dim_ = header.dim;
  const std::uint64_t row_bytes = kViewCount * header.dim * element_size(out.type_);
  // Every offset and size below 2^40, so that no sum of them wraps around; rows aligned for mapped_views.
  constexpr std::uint64_t kMaxOffset = std::uint64_t{1} << 40;
  if (header.data_offset < sizeof(Header) || header.data_offset > kMaxOffset ||
      header.data_offset % alignof(float) != 0 || header.index_bytes > kMaxOffset ||
      header.count > kMaxOffset / row_bytes ||
      header.index_offset != header.data_offset + header.count * row_bytes)
    throw Error(file, "header", "inconsistent offsets");
  out.data_offset_ = header.data_offset;
  const std::uint64_t expected = header.index_offset + header.index_bytes;
  if (out.map_size_ != expected)
    throw Error(file, "",
                fmt::format("{} cache: {} bytes, the header says {}",
                            out.map_size_ < expected ? "truncated" : "oversized", out.map_size_, expected));
  const unsigned char* index = out.map_ + header.index_offset;
  if (fnv1a(index, header.index_bytes) != header.index_checksum)
    throw Error(file, "index", "checksum mismatch (corrupt file)");

  const unsigned char* end = index + header.index_bytes;
  out.rows_.reserve(header.count);
  for (std::size_t r = 0; r < header.count; ++r) {
    std::uint32_t lengths[2];
    if (end - index < static_cast<std::ptrdiff_t>(sizeof(lengths)))
      throw Error(file, fmt::format("index row {}", r), "cut short");
    std::memcpy(lengths, index, sizeof(lengths));
    index += sizeof(lengths);
    if (static_cast<std::uint64_t>(end - index) < std::uint64_t{lengths[0]} + lengths[1])
      throw Error(file, fmt::format("index row {}", r), "cut short");
    const std::string_view scan(reinterpret_cast<const char*>(index), lengths[0]);
    const std::string_view viewpoint(reinterpret_cast<const char*>(index) + lengths[0], lengths[1]);
    index += lengths[0] + lengths[1];
    if (!out.rows_.emplace(feature_row_key(scan, viewpoint), r).second)
      throw Error(file, fmt::format("index row {} viewpoint {}", r, viewpoint), "duplicate viewpoint");
  }
  if (index != end) throw Error(file, "index", "trailing bytes");
  return out;
}

FeatureCache::FeatureCache(FeatureCache&& other) noexcept
    : file_(std::move(other.file_)),
      map_(std::exchange(other.map_, nullptr)),
      map_size_(std::exchange(other.map_size_, 0)),
      type_(other.type_),
      dim_(other.dim_),
      data_offset_(other.data_offset_),
      rows_(std::move(other.rows_)) {}

FeatureCache& FeatureCache::operator=(FeatureCache&& other) noexcept {
  if (this != &other) {
    if (map_) ::munmap(const_cast<unsigned char*>(map_), map_size_);
    file_ = std::move(other.file_);
    map_ = std::exchange(other.map_, nullptr);
    map_size_ = std::exchange(other.map_size_, 0);
    type_ = other.type_;
    dim_ = other.dim_;
    data_offset_ = other.data_offset_;
    rows_ = std::move(other.rows_);
  }
  return *this;
}

FeatureCache::~FeatureCache() {
  if (map_) ::munmap(const_cast<unsigned char*>(map_), map_size_);
}

bool FeatureCache::has(std::string_view scan, std::string_view viewpoint) const {
  return rows_.contains(feature_row_key(scan, viewpoint));
}

const unsigned char* FeatureCache::row_data(std::string_view scan, std::string_view viewpoint) const {
  const auto found = rows_.find(feature_row_key(scan, viewpoint));
  if (found == rows_.end())
    throw Error(file_, fmt::format("scan {} viewpoint {}", scan, viewpoint), "no features in the cache");
  return map_ + data_offset_ + found->second * kViewCount * dim_ * element_size(type_);
}

std::span<const float> FeatureCache::mapped_views(std::string_view scan, std::string_view viewpoint) const {
  const unsigned char* data = row_data(scan, viewpoint);
  if (type_ != FeatureType::float32) return {};
  // The data offset (4096) and the row size (36 * D * 4 bytes) keep every row 4-byte aligned.
  return {reinterpret_cast<const float*>(data), kViewCount * dim_};
}

void FeatureCache::copy_views(std::string_view scan, std::string_view viewpoint, std::span<float> out) const {
  const unsigned char* data = row_data(scan, viewpoint);
  if (out.size() != kViewCount * dim_)
    throw Error(file_, fmt::format("scan {} viewpoint {}", scan, viewpoint),
                fmt::format("output buffer has {} floats, expected {}", out.size(), kViewCount * dim_));
  if (type_ == FeatureType::float32) {
    std::memcpy(out.data(), data, out.size_bytes());
    return;
  }
  const float* table = half_table().data();
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::uint16_t half;
    std::memcpy(&half, data + 2 * i, sizeof(half));
    out[i] = table[half];
  }
}

}  // namespace avln::graph
