// Memory-graph costs per episode on a real scan: observing a 40-viewpoint exploration, copying the
// state (one copy per beam-search hypothesis), and a hop-count and a metric shortest path.
// Usage: AVLN_DATA=../shared/data build/tests/bench/memory_graph_bench
#include <benchmark/benchmark.h>

#include <avln/graph/memory_graph.hpp>
#include <avln/graph/scan.hpp>
#include <random>

#include "bench_data.hpp"

namespace {

using avln::graph::MemoryGraph;
using avln::graph::VertexId;

const avln::graph::Scan& scan() {
  static const auto s =
      avln::graph::Scan::load(avln::bench::data_dir() / "connectivity" / "2t7WUuJeko7_connectivity.json");
  return s;
}

// A 40-observation random exploration from the first graph node.
MemoryGraph explored() {
  MemoryGraph memory(scan());
  VertexId v = 0;
  while (!scan().is_node(v)) ++v;
  std::mt19937_64 rng(1);
  for (int i = 0; i < 40; ++i) {
    memory.observe(v);
    const auto n = scan().neighbors(v);
    v = n[rng() % n.size()];
  }
  return memory;
}

void BM_Observe40(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(explored().num_edges());
}
BENCHMARK(BM_Observe40);

void BM_Copy(benchmark::State& state) {
  const MemoryGraph memory = explored();
  for (auto _ : state) {
    MemoryGraph copy = memory;
    benchmark::DoNotOptimize(copy.num_known());
  }
}
BENCHMARK(BM_Copy);

void BM_ShortestPath(benchmark::State& state) {
  const MemoryGraph memory = explored();
  const auto known = memory.known_vertices();
  const avln::graph::MemoryPathOptions options{
      state.range(0) ? avln::graph::MemoryWeight::metres : avln::graph::MemoryWeight::hops, true};
  std::size_t i = 0;
  for (auto _ : state) {
    auto p = memory.find_path(known[i % known.size()], known[(i * 7 + 3) % known.size()], options);
    benchmark::DoNotOptimize(p);
    ++i;
  }
}
BENCHMARK(BM_ShortestPath)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
