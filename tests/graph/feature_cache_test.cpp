// CNN feature TSV and its memory-mapped cache, on TSV files generated here in the standard format.
#include <gtest/gtest.h>

#include <avln/graph/error.hpp>
#include <avln/graph/features/feature_cache.hpp>
#include <avln/graph/features/feature_tsv.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>

#include "test_data.hpp"

using avln::test::error_of;

namespace {

using avln::graph::build_feature_cache;
using avln::graph::FeatureCache;
using avln::graph::FeatureMatrix;
using avln::graph::FeatureRow;
using avln::graph::FeatureType;
using avln::graph::format_feature_row;
using avln::graph::read_feature_tsv;

// 36 * dim features in [0, 8) (ResNet pooled features are non-negative), from a seed.
std::vector<float> make_features(std::size_t dim, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<float> out(36 * dim);
  for (float& v : out) v = static_cast<float>(rng() >> 40) * 0x1p-21f;  // 24 random bits, scaled to [0, 8)
  return out;
}

struct Viewpoint {
  std::string scan, id;
};
const std::vector<Viewpoint> kViewpoints = {
    {"scanA", "v0"}, {"scanA", "v1"}, {"scanB", "v0"}, {"scanB", "w7"}};

std::string tsv_text(std::size_t dim) {
  std::string text;
  for (std::size_t i = 0; i < kViewpoints.size(); ++i)
    text += format_feature_row(kViewpoints[i].scan, kViewpoints[i].id, make_features(dim, i));
  return text;
}

std::filesystem::path write_tsv(const std::string& name, const std::string& text) {
  return avln::test::write_file(avln::test::temp_dir("features-" + name) / "features.tsv", text);
}

std::string tsv_error(const std::string& name, const std::string& text, std::size_t dim = 4) {
  const auto tsv = write_tsv(name, text);
  return error_of<avln::graph::Error>(
      [&] { build_feature_cache(tsv, tsv.parent_path() / "features.avlnfeat", dim); });
}

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST(FeatureTsv, ReadsTheStandardFormat) {
  const auto tsv = write_tsv("read", tsv_text(4));
  std::vector<FeatureRow> rows;
  std::vector<std::vector<float>> values;
  read_feature_tsv(tsv, 4, [&](const FeatureRow& row) {
    rows.push_back(row);
    values.emplace_back(row.features.begin(), row.features.end());
    rows.back().scan = {};  // views die with the callback
    rows.back().viewpoint = {};
    EXPECT_EQ(row.scan, kViewpoints[rows.size() - 1].scan);
    EXPECT_EQ(row.viewpoint, kViewpoints[rows.size() - 1].id);
  });
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[2].line, 3u);
  EXPECT_EQ(rows[2].image_w, 640);
  EXPECT_EQ(rows[2].image_h, 480);
  EXPECT_EQ(rows[2].vfov, 60.0);
  EXPECT_EQ(values[2], make_features(4, 2));
}

TEST(FeatureTsv, FormatMatchesPythonBase64) {
  // base64.b64encode(np.array([1.0, -2.5, 0.1], dtype='<f4').tobytes()) == b'AACAPwAAIMDNzMw9'
  const std::vector<float> three = {1.0f, -2.5f, 0.1f};
  EXPECT_EQ(format_feature_row("s", "v", three), "s\tv\t640\t480\t60\tAACAPwAAIMDNzMw9\r\n");
  // b64encode of the first two floats' 8 bytes == b'AACAPwAAIMA=' (padding)
  const std::vector<float> two = {1.0f, -2.5f};
  EXPECT_EQ(format_feature_row("s", "v", two, 320, 240, 0.8), "s\tv\t320\t240\t0.8\tAACAPwAAIMA=\r\n");
}

TEST(FeatureTsv, AcceptsLfAndAMissingFinalNewline) {
  std::string text = tsv_text(2);
  std::string lf;
  for (char c : text)
    if (c != '\r') lf += c;
  lf.pop_back();  // no final newline
  const auto tsv = write_tsv("lf", lf);
  std::size_t count = 0;
  read_feature_tsv(tsv, 2, [&](const FeatureRow&) { ++count; });
  EXPECT_EQ(count, 4u);
}

TEST(FeatureCache, Float32RoundTripsExactly) {
  const auto tsv = write_tsv("f32", tsv_text(4));
  const auto cache_path = tsv.parent_path() / "features.avlnfeat";
  EXPECT_EQ(build_feature_cache(tsv, cache_path, 4), 4u);
  const FeatureCache cache = FeatureCache::open(cache_path);
  EXPECT_EQ(cache.size(), 4u);
  EXPECT_EQ(cache.dim(), 4u);
  EXPECT_EQ(cache.type(), FeatureType::float32);
  EXPECT_EQ(std::filesystem::file_size(cache_path), 4096u + 4 * 36 * 4 * 4 + 4 * (8 + 7));
  for (std::size_t i = 0; i < kViewpoints.size(); ++i) {
    ASSERT_TRUE(cache.has(kViewpoints[i].scan, kViewpoints[i].id));
    const FeatureMatrix m = cache.views(kViewpoints[i].scan, kViewpoints[i].id);
    ASSERT_EQ(m.rows(), 36);
    ASSERT_EQ(m.cols(), 4);
    EXPECT_EQ(std::vector<float>(m.data(), m.data() + m.size()), make_features(4, i));
  }
  EXPECT_FALSE(cache.has("scanA", "w7"));
  // Views are rows: view 13, dimension 2 is value 13 * 4 + 2.
  EXPECT_EQ(cache.views("scanB", "v0")(13, 2), make_features(4, 2)[13 * 4 + 2]);
}

TEST(FeatureCache, Float16WithinConversionBoundsAtFullSize) {
  const std::vector<float> features = make_features(2048, 99);
  const auto tsv = write_tsv("f16", format_feature_row("scanC", "big", features));
  const auto f16_path = tsv.parent_path() / "f16.avlnfeat";
  const auto f32_path = tsv.parent_path() / "f32.avlnfeat";
  build_feature_cache(tsv, f16_path, 2048, FeatureType::float16);
  build_feature_cache(tsv, f32_path, 2048, FeatureType::float32);
  const FeatureCache f16 = FeatureCache::open(f16_path);
  const FeatureCache f32 = FeatureCache::open(f32_path);
  EXPECT_EQ(f16.type(), FeatureType::float16);
  EXPECT_EQ(std::filesystem::file_size(f16_path), 4096u + 36 * 2048 * 2 + 8 + 8);
  const FeatureMatrix half = f16.views("scanC", "big");
  const FeatureMatrix full = f32.views("scanC", "big");
  EXPECT_EQ(std::vector<float>(full.data(), full.data() + full.size()), features);
  double worst_relative = 0;
  std::size_t differ = 0;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const double x = features[i], h = half.data()[i];
    if (x >= 0x1p-14) {
      worst_relative = std::max(worst_relative, std::fabs(h - x) / x);
    } else {
      ASSERT_LE(std::fabs(h - x), 0x1p-25) << i;
    }
    differ += h != x ? 1 : 0;
  }
  EXPECT_LE(worst_relative, 0x1p-11);
  EXPECT_GT(worst_relative, 0x1p-13);  // 24-bit inputs really were rounded
  EXPECT_GT(differ, features.size() / 2);
}

TEST(FeatureCache, MovedCacheStillReads) {
  const auto tsv = write_tsv("move", tsv_text(3));
  build_feature_cache(tsv, tsv.parent_path() / "c.avlnfeat", 3);
  FeatureCache a = FeatureCache::open(tsv.parent_path() / "c.avlnfeat");
  FeatureCache b = std::move(a);
  EXPECT_EQ(b.views("scanB", "w7")(35, 2), make_features(3, 3)[35 * 3 + 2]);
}

TEST(FeatureCache, UnknownViewpointWhenRead) {
  const auto tsv = write_tsv("unknown", tsv_text(2));
  build_feature_cache(tsv, tsv.parent_path() / "c.avlnfeat", 2);
  const FeatureCache cache = FeatureCache::open(tsv.parent_path() / "c.avlnfeat");
  EXPECT_CONTAINS(error_of<avln::graph::Error>([&] { cache.views("scanA", "nope"); }),
                  "c.avlnfeat: scan scanA viewpoint nope: no features in the cache");
  std::vector<float> small(5);
  EXPECT_CONTAINS(error_of<avln::graph::Error>([&] { cache.copy_views("scanA", "v0", small); }),
                  "output buffer has 5 floats, expected 72");
}

// ---- bad TSV input

std::string row(const std::string& vp, std::size_t dim, std::uint64_t seed) {
  return format_feature_row("scanA", vp, make_features(dim, seed));
}

TEST(FeatureTsvErrors, ShortBase64) {
  std::string bad = row("v0", 4, 1);
  bad.erase(bad.size() - 5, 3);  // drop 3 base64 characters
  EXPECT_CONTAINS(tsv_error("short", row("v1", 4, 0) + bad),
                  "features.tsv: line 2 viewpoint v0: features: base64 length 765 is not a multiple of 4");
}

TEST(FeatureTsvErrors, CorruptBase64) {
  std::string bad = row("v0", 4, 1);
  bad[bad.rfind('\t') + 10] = '*';  // features start after the last tab
  EXPECT_CONTAINS(tsv_error("corrupt", bad),
                  "line 1 viewpoint v0: features: invalid base64 character '*' at offset 9");
}

TEST(FeatureTsvErrors, WrongNumberOfFloats) {
  EXPECT_CONTAINS(
      tsv_error("count", row("v0", 4, 1), 8),
      "line 1 viewpoint v0: features decode to 576 bytes (144 floats), expected 36 x 8 = 288 floats");
}

TEST(FeatureTsvErrors, DuplicatedViewpoint) {
  EXPECT_CONTAINS(tsv_error("dup", row("v0", 4, 1) + row("v1", 4, 2) + row("v0", 4, 3)),
                  "features.tsv: line 3 viewpoint v0: duplicate viewpoint of scan scanA (first on line 1)");
}

TEST(FeatureTsvErrors, TruncatedLastLine) {
  std::string text = row("v0", 4, 1) + row("v1", 4, 2);
  text.resize(text.size() - 100);
  EXPECT_CONTAINS(tsv_error("cut", text), "line 2 viewpoint v1: truncated last line (no newline): features:");
}

TEST(FeatureTsvErrors, WrongFieldCount) {
  EXPECT_CONTAINS(tsv_error("fields", row("v0", 4, 1) + "scanA\tv1\t640\t480\n"),
                  "features.tsv: line 2: 4 tab-separated fields, expected 6");
}

TEST(FeatureTsvErrors, NonNumericImageSize) {
  std::string bad = row("v0", 4, 1);
  bad.replace(bad.find("640"), 3, "6x0");
  EXPECT_CONTAINS(tsv_error("size", bad),
                  "line 1 viewpoint v0: image_w '6x0' / image_h '480' are not integers");
}

TEST(FeatureTsvErrors, NonFiniteValue) {
  std::vector<float> values = make_features(2, 1);
  values[12 * 2 + 1] = NAN;
  EXPECT_CONTAINS(tsv_error("nan", format_feature_row("scanA", "v0", values), 2),
                  "line 1 viewpoint v0: feature 1 of view 12 is nan");
}

TEST(FeatureTsvErrors, BeyondFloat16Range) {
  std::vector<float> values = make_features(2, 1);
  values[3] = 70000.0f;
  const auto tsv = write_tsv("range", format_feature_row("scanA", "v0", values));
  EXPECT_CONTAINS(error_of<avln::graph::Error>(
                      [&] { build_feature_cache(tsv, tsv.parent_path() / "c", 2, FeatureType::float16); }),
                  "line 1 viewpoint v0: feature 1 of view 1 is 70000, beyond the float16 range");
  EXPECT_FALSE(std::filesystem::exists(tsv.parent_path() / "c"));
}

// ---- bad cache files

std::filesystem::path good_cache(const std::string& name) {
  const auto tsv = write_tsv(name, tsv_text(4));
  const auto path = tsv.parent_path() / "c.avlnfeat";
  build_feature_cache(tsv, path, 4);
  return path;
}

void patch(const std::filesystem::path& path, std::size_t offset, const void* bytes, std::size_t size) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(static_cast<const char*>(bytes), static_cast<std::streamsize>(size));
}

std::string open_error(const std::filesystem::path& path) {
  return error_of<avln::graph::Error>([&] { FeatureCache::open(path); });
}

TEST(FeatureCacheErrors, DifferentVersion) {
  const auto path = good_cache("version");
  const std::uint32_t version = 7;
  patch(path, 8, &version, sizeof(version));
  EXPECT_CONTAINS(open_error(path), "c.avlnfeat: header: cache version 7, this build reads version 1");
}

TEST(FeatureCacheErrors, Truncated) {
  const auto path = good_cache("truncated");
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 30);
  EXPECT_CONTAINS(open_error(path), "c.avlnfeat: truncated cache: " + std::to_string(size - 30) +
                                        " bytes, the header says " + std::to_string(size));
}

TEST(FeatureCacheErrors, TooShortForAHeader) {
  const auto path = good_cache("tiny");
  std::filesystem::resize_file(path, 10);
  EXPECT_CONTAINS(open_error(path), "c.avlnfeat: truncated cache: 10 bytes, the header alone needs 64");
}

TEST(FeatureCacheErrors, NotACache) {
  const auto path =
      avln::test::write_file(avln::test::temp_dir("features-magic") / "c.avlnfeat", std::string(100, 'x'));
  EXPECT_CONTAINS(open_error(path), "c.avlnfeat: header: not an avln feature cache");
}

TEST(FeatureCacheErrors, CorruptIndex) {
  const auto path = good_cache("index");
  const char flipped = 'Z';
  patch(path, std::filesystem::file_size(path) - 1, &flipped, 1);
  EXPECT_CONTAINS(open_error(path), "c.avlnfeat: index: checksum mismatch");
}

TEST(FeatureCacheErrors, MissingFile) {
  EXPECT_CONTAINS(open_error(avln::test::temp_dir("features-none") / "absent.avlnfeat"),
                  "absent.avlnfeat: cannot open file");
}

}  // namespace
