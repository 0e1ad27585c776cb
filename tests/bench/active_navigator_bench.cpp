// The exploring navigator's own cost (no model): val_seen's 1,020 paths (3 instructions each, 3,060
// episodes) under seeded random logits, the plain navigator beside the exploring one with each gate,
// S = 1 and S = 4, lazy mover. Counters: episodes per second, and exploration viewpoints per second.
// Usage: build/tests/bench/active_navigator_bench [--benchmark_filter=All]
#include <benchmark/benchmark.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/active_navigator.hpp>
#include <avln/planners/exploration_stats.hpp>

#include "bench_data.hpp"

namespace {

using namespace avln;

struct ValSeen {
  graph::Dataset dataset = graph::Dataset::load(bench::data_dir() / "R2R" / "R2R_val_seen.json");
  graph::ScanSet scans = graph::ScanSet::load(bench::data_dir() / "connectivity", dataset.scans());
};

const ValSeen& val_seen() {
  static const ValSeen data;
  return data;
}

void BM_Navigator(benchmark::State& state) {
  const auto& d = val_seen();
  std::size_t episodes = 0;
  for (auto _ : state) {
    planners::RandomScorer scorer(1);
    planners::Navigator nav(d.scans, scorer, {.choice = planners::Choice::sample, .seed = 1});
    episodes += nav.run_all(d.dataset.episodes(), 64).size();
  }
  state.counters["episodes/s"] =
      benchmark::Counter(static_cast<double>(episodes), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Navigator)->Unit(benchmark::kMillisecond);

void BM_Explore(benchmark::State& state, planners::ExplorationGate gate) {
  const auto& d = val_seen();
  std::size_t episodes = 0, viewpoints = 0;
  for (auto _ : state) {
    planners::RandomScorer scorer(1);
    planners::LookaheadExplorer lookahead(scorer);
    planners::ActiveNavigator nav(d.scans, scorer, lookahead,
                                  {.navigation = {.choice = planners::Choice::sample, .seed = 1},
                                   .gate = gate,
                                   .max_exploration_steps = static_cast<int>(state.range(0)),
                                   .thresholds = planners::EntropyThresholds::parse(
                                       "0.456,0.485,0.493,0.584,0.574,0.418,0.675,3.0...", "")});
    const auto runs = nav.run_all(d.dataset.episodes(), 64);
    episodes += runs.size();
    for (const auto& run : runs)
      for (const auto& step : run.steps)
        for (const int length : step.lengths) viewpoints += static_cast<std::size_t>(length);
  }
  state.counters["episodes/s"] =
      benchmark::Counter(static_cast<double>(episodes), benchmark::Counter::kIsRate);
  state.counters["explored/s"] =
      benchmark::Counter(static_cast<double>(viewpoints), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Explore, Never, planners::ExplorationGate::never)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Explore, All, planners::ExplorationGate::all)
    ->Arg(1)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Explore, Entropy, planners::ExplorationGate::entropy)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Explore, Teacher, planners::ExplorationGate::teacher)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
