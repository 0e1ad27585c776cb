// Graph core speed: loading the 90 connectivity files, all-pairs shortest paths, path queries.
// Peer: tests/bench/python/graph_reference.py (networkx), run on the same machine.
#include <benchmark/benchmark.h>

#include <avln/graph/scan_set.hpp>

#include "bench_data.hpp"

namespace {

const std::filesystem::path& connectivity() {
  static const auto dir = avln::bench::data_dir() / "connectivity";
  return dir;
}

std::vector<avln::graph::Scan> load_all() {
  std::vector<avln::graph::Scan> scans;
  for (const auto& name : avln::graph::list_scans(connectivity()))
    scans.push_back(avln::graph::Scan::load(connectivity() / (name + "_connectivity.json")));
  return scans;
}

void BM_Load90Scans(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(load_all());
}
BENCHMARK(BM_Load90Scans)->Unit(benchmark::kMillisecond);

// Distances only: what the constructor computes (networkx all_pairs_dijkstra_path_length: 1.67 s).
void BM_AllPairsDistances90Scans(benchmark::State& state) {
  const auto scans = load_all();
  for (auto _ : state) {
    for (const auto& scan : scans) benchmark::DoNotOptimize(avln::graph::ShortestPaths(scan));
  }
}
BENCHMARK(BM_AllPairsDistances90Scans)->Unit(benchmark::kMillisecond);

// Distances and next hops in one run per source (networkx all_pairs_dijkstra_path: 4.16 s).
void BM_AllPairs90Scans(benchmark::State& state) {
  const auto scans = load_all();
  for (auto _ : state) {
    for (const auto& scan : scans)
      benchmark::DoNotOptimize(avln::graph::ShortestPaths(scan, avln::graph::Distances::all_and_trees));
  }
}
BENCHMARK(BM_AllPairs90Scans)->Unit(benchmark::kMillisecond);

// Distances in the constructor, then the trees on the first next_hop call: a second run per source.
void BM_AllPairsTreesOnFirstUse90Scans(benchmark::State& state) {
  const auto scans = load_all();
  for (auto _ : state) {
    for (const auto& scan : scans) {
      const avln::graph::ShortestPaths paths(scan);
      benchmark::DoNotOptimize(paths.next_hop(0, 0));
    }
  }
}
BENCHMARK(BM_AllPairsTreesOnFirstUse90Scans)->Unit(benchmark::kMillisecond);

void BM_ScanSetLoadWithPaths(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(
        avln::graph::ScanSet::load(connectivity(), {}, static_cast<unsigned>(state.range(0))));
}
BENCHMARK(BM_ScanSetLoadWithPaths)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_PathReconstruction(benchmark::State& state) {
  const auto set = avln::graph::ScanSet::load(connectivity(), {"vyrNrziPKCB"});
  const auto& sp = set.paths_at(0);
  const auto& scan = set.scan_at(0);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto u = static_cast<avln::graph::VertexId>(k % scan.size());
    const auto v = static_cast<avln::graph::VertexId>((k * 7919) % scan.size());
    ++k;
    if (scan.is_node(u) && scan.is_node(v)) benchmark::DoNotOptimize(sp.path(u, v));
  }
}
BENCHMARK(BM_PathReconstruction);

}  // namespace

BENCHMARK_MAIN();
