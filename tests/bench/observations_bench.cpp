// Observation loading speed: all 10,567 REVERIE BBox files; TSV parsing (MB/s) on a generated 2048-d
// file; feature cache build, open (10,567-row index) and row reads in float32 / float16.
#include <benchmark/benchmark.h>

#include <avln/graph/features/feature_cache.hpp>
#include <avln/graph/features/feature_tsv.hpp>
#include <avln/graph/features/object_observations.hpp>
#include <fstream>
#include <random>

#include "bench_data.hpp"

namespace {

using avln::graph::FeatureType;

const avln::graph::ScanSet& scans() {
  static const auto set = avln::graph::ScanSet::load(avln::bench::data_dir() / "connectivity");
  return set;
}

void BM_LoadAllBBoxFiles(benchmark::State& state) {
  const auto& set = scans();
  avln::graph::ObjectEncoding encoding;
  encoding.threads = static_cast<unsigned>(state.range(0));
  std::size_t loaded = 0;
  for (auto _ : state)
    loaded = avln::graph::ObjectObservations::load(avln::bench::data_dir() / "BBox", set, encoding).size();
  state.counters["viewpoints"] = static_cast<double>(loaded);
}
BENCHMARK(BM_LoadAllBBoxFiles)->Arg(1)->Arg(2)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

std::filesystem::path bench_dir() {
  static const auto dir = [] {
    auto d = std::filesystem::temp_directory_path() / "avln-observations-bench";
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// A TSV of `rows` viewpoints with 36 x dim features in [0, 8), written once per (rows, dim).
std::filesystem::path generated_tsv(std::size_t rows, std::size_t dim) {
  const auto path = bench_dir() / ("features-" + std::to_string(rows) + "x" + std::to_string(dim) + ".tsv");
  if (std::filesystem::exists(path)) return path;
  std::mt19937_64 rng(7);
  std::vector<float> features(36 * dim);
  std::ofstream out(path, std::ios::binary);
  for (std::size_t r = 0; r < rows; ++r) {
    for (float& v : features) v = static_cast<float>(rng() >> 40) * 0x1p-21f;
    out << avln::graph::format_feature_row("scan" + std::to_string(r % 90), "viewpoint" + std::to_string(r),
                                           features);
  }
  return path;
}

void BM_ParseTsv2048(benchmark::State& state) {
  const auto path = generated_tsv(200, 2048);
  double sum = 0;
  for (auto _ : state)
    avln::graph::read_feature_tsv(path, 2048,
                                  [&](const avln::graph::FeatureRow& row) { sum += row.features[0]; });
  benchmark::DoNotOptimize(sum);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * std::filesystem::file_size(path)));
}
BENCHMARK(BM_ParseTsv2048)->Unit(benchmark::kMillisecond);

void BM_BuildCache2048(benchmark::State& state) {
  const auto path = generated_tsv(200, 2048);
  const auto type = static_cast<FeatureType>(state.range(0));
  for (auto _ : state) avln::graph::build_feature_cache(path, bench_dir() / "build.avlnfeat", 2048, type);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * std::filesystem::file_size(path)));
}
BENCHMARK(BM_BuildCache2048)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Opening reads only the header and the index, so a small D with the real row count measures it.
void BM_OpenCache10567Rows(benchmark::State& state) {
  const auto cache = bench_dir() / "open.avlnfeat";
  if (!std::filesystem::exists(cache)) avln::graph::build_feature_cache(generated_tsv(10567, 16), cache, 16);
  for (auto _ : state) benchmark::DoNotOptimize(avln::graph::FeatureCache::open(cache).size());
}
BENCHMARK(BM_OpenCache10567Rows)->Unit(benchmark::kMillisecond);

void BM_ReadRow2048(benchmark::State& state) {
  const auto type = static_cast<FeatureType>(state.range(0));
  const auto cache_path =
      bench_dir() / (type == FeatureType::float16 ? "read16.avlnfeat" : "read32.avlnfeat");
  if (!std::filesystem::exists(cache_path))
    avln::graph::build_feature_cache(generated_tsv(200, 2048), cache_path, 2048, type);
  const auto cache = avln::graph::FeatureCache::open(cache_path);
  std::vector<float> out(36 * 2048);
  std::size_t r = 0;
  for (auto _ : state) {
    cache.copy_views("scan" + std::to_string(r % 90), "viewpoint" + std::to_string(r), out);
    benchmark::DoNotOptimize(out.data());
    r = (r + 1) % 200;
  }
}
BENCHMARK(BM_ReadRow2048)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
