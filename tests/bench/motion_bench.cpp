// Motion model throughput on the real data: EnvDrop candidates (the 36-view sweep) of all 10,567
// included viewpoints, the closed-form pointIds, and the baseline agents over val_seen.
// Usage: AVLN_DATA=/work/shared/data build/tests/bench/motion_bench
#include <benchmark/benchmark.h>

#include <avln/graph/panorama.hpp>
#include <avln/planners/baseline_agents.hpp>

#include "r2r_fixture.hpp"
#include "test_data.hpp"

namespace {

bool have_data(benchmark::State& state) {
  if (!avln::test::data_dir().empty()) return true;
  state.SkipWithError("real data not found (AVLN_DATA)");
  return false;
}

void BM_PanoramaCandidatesAllViewpoints(benchmark::State& state) {
  if (!have_data(state)) return;
  const auto& scans = avln::test::real_scans();
  for (auto _ : state) {
    std::size_t total = 0;
    for (std::size_t s = 0; s < scans.size(); ++s) {
      const auto& scan = scans.scan_at(s);
      for (avln::graph::VertexId v = 0; v < scan.size(); ++v)
        if (scan.included(v)) total += avln::graph::panorama_candidates(scan, v, 12).size();
    }
    benchmark::DoNotOptimize(total);
  }
  state.counters["viewpoints"] = 10567;
}
BENCHMARK(BM_PanoramaCandidatesAllViewpoints)->Unit(benchmark::kMillisecond);

void BM_ClosedFormPointIdAllNeighbours(benchmark::State& state) {
  if (!have_data(state)) return;
  const auto& scans = avln::test::real_scans();
  for (auto _ : state) {
    int sum = 0;
    for (std::size_t s = 0; s < scans.size(); ++s) {
      const auto& scan = scans.scan_at(s);
      for (avln::graph::VertexId v = 0; v < scan.size(); ++v)
        for (avln::graph::VertexId n : scan.neighbors(v))
          sum += avln::graph::closed_form_point_id(scan, v, n);
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_ClosedFormPointIdAllNeighbours)->Unit(benchmark::kMillisecond);

void BM_BaselineValSeen(benchmark::State& state, avln::planners::BaselineKind kind) {
  if (!have_data(state)) return;
  const auto& scans = avln::test::real_scans();
  const auto episodes = avln::test::read_r2r_episodes(avln::test::data_dir() / "R2R/R2R_val_seen.json");
  for (auto _ : state) benchmark::DoNotOptimize(avln::planners::run_baseline(kind, scans, episodes, 1));
  state.counters["episodes"] = static_cast<double>(episodes.size());
}
BENCHMARK_CAPTURE(BM_BaselineValSeen, shortest, avln::planners::BaselineKind::shortest)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BaselineValSeen, random, avln::planners::BaselineKind::random)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
