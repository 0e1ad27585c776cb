// Beam search's own cost (no model): EnvDrop's route collection with N = 5 candidates on the embedded
// synthetic world's val_seen and val_unseen episodes, under the uniform scorer (every action equally
// likely: the widest search) and seeded random logits. Counters: episodes and expansions per second.
// The follower's beam search is BM_BeamSearch in follower_bench.
// Usage: build/tests/bench/beam_search_bench [--benchmark_filter=Uniform]
#include <benchmark/benchmark.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/beam_search.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <filesystem>
#include <memory>

namespace {

using namespace avln;

struct World {
  World() {
    const auto dir = std::filesystem::temp_directory_path() / "avln_beam_bench_world";
    graph::SyntheticWorld::generate({.seed = 1}).write(dir);
    scans = std::make_unique<graph::ScanSet>(graph::ScanSet::load(dir / "connectivity"));
    for (const char* split : {"val_seen", "val_unseen"}) {
      const auto d = graph::Dataset::load(dir / "R2R" / (std::string("R2R_") + split + ".json"));
      episodes.insert(episodes.end(), d.episodes().begin(), d.episodes().end());
    }
  }
  std::unique_ptr<graph::ScanSet> scans;
  std::vector<graph::Episode> episodes;
};

const World& world() {
  static const World w;
  return w;
}

template <class MakeScorer>
void beam_bench(benchmark::State& state, MakeScorer make) {
  const auto& w = world();
  std::size_t episodes = 0, expansions = 0;
  for (auto _ : state) {
    auto scorer = make();
    planners::BeamSearch beam(*w.scans, scorer, {.candidates = 5});
    const auto results = beam.run_all(w.episodes, 64);
    episodes += results.size();
    for (const auto& r : results) expansions += static_cast<std::size_t>(r.expansions);
  }
  state.counters["episodes/s"] =
      benchmark::Counter(static_cast<double>(episodes), benchmark::Counter::kIsRate);
  state.counters["expansions/s"] =
      benchmark::Counter(static_cast<double>(expansions), benchmark::Counter::kIsRate);
  state.counters["expansions/episode"] =
      static_cast<double>(expansions) / static_cast<double>(std::max<std::size_t>(episodes, 1));
}

void BM_BeamUniform(benchmark::State& state) {
  beam_bench(state, [] { return planners::UniformScorer(); });
}
void BM_BeamRandom(benchmark::State& state) {
  beam_bench(state, [] { return planners::RandomScorer(1); });
}
BENCHMARK(BM_BeamUniform)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BeamRandom)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
