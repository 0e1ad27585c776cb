// Free-space maps and OMPL planning: building the OctoMap map of all 90 scans, segment queries, and
// OMPL plan queries between the farthest-apart viewpoints of a few scans.
#include <benchmark/benchmark.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <avln/continuous/free_space_map.hpp>
#include <avln/continuous/ompl_bridge.hpp>
#include <avln/graph/scan_set.hpp>
#include <memory>
#include <vector>

#include "bench_data.hpp"

namespace {

using avln::graph::VertexId;

const avln::graph::ScanSet& scans() {
  static const auto set = avln::graph::ScanSet::load(avln::bench::data_dir() / "connectivity");
  return set;
}

void BM_BuildMaps90Scans(benchmark::State& state) {
  const auto& set = scans();
  avln::graph::FreeSpaceOptions options;
  options.resolution = static_cast<double>(state.range(0)) / 100.0;
  options.radius = std::max(0.25, options.resolution);
  std::size_t leaves = 0;
  for (auto _ : state) {
    leaves = 0;
    for (std::size_t i = 0; i < set.size(); ++i)
      leaves += avln::graph::FreeSpaceMap::build(set.scan_at(i), options).num_leaves();
  }
  state.counters["leaves"] = static_cast<double>(leaves);
}
BENCHMARK(BM_BuildMaps90Scans)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond);

// segment_free on every navigation edge of every scan (maps built once).
void BM_SegmentFreeAllEdges(benchmark::State& state) {
  const auto& set = scans();
  std::vector<avln::graph::FreeSpaceMap> maps;
  for (std::size_t i = 0; i < set.size(); ++i)
    maps.push_back(avln::graph::FreeSpaceMap::build(set.scan_at(i)));
  std::size_t queries = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < set.size(); ++i) {
      const auto& scan = set.scan_at(i);
      for (VertexId u = 0; u < scan.size(); ++u)
        for (VertexId v : scan.neighbors(u)) {
          benchmark::DoNotOptimize(maps[i].segment_free(scan.position(u), scan.position(v)));
          ++queries;
        }
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(queries));
}
BENCHMARK(BM_SegmentFreeAllEdges)->Unit(benchmark::kMillisecond);

// One OMPL plan between the two viewpoints farthest apart along the graph, per scan of the first 8.
void BM_PlanFarthestPair(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const auto& set = scans();
  struct Query {
    std::unique_ptr<avln::planners::OmplPlanner> planner;
    VertexId from, to;
  };
  std::vector<Query> queries;
  for (std::size_t i = 0; i < std::min<std::size_t>(8, set.size()); ++i) {
    const auto& scan = set.scan_at(i);
    const auto& sp = set.paths_at(i);
    Query q{std::make_unique<avln::planners::OmplPlanner>(scan, avln::graph::FreeSpaceMap::build(scan)), 0,
            0};
    double longest = -1;
    for (VertexId u = 0; u < scan.size(); ++u)
      for (VertexId v = 0; v < scan.size(); ++v)
        if (sp.distance(u, v) != avln::graph::kInfinity && sp.distance(u, v) > longest) {
          longest = sp.distance(u, v);
          q.from = u;
          q.to = v;
        }
    queries.push_back(std::move(q));
  }
  std::size_t solved = 0;
  for (auto _ : state)
    for (const auto& q : queries) solved += q.planner->plan(q.from, q.to).solved() ? 1 : 0;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * queries.size()));
  state.counters["solved"] = static_cast<double>(solved) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PlanFarthestPair)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
