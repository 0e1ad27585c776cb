// Evaluator speed on val_seen: reading the results file, building the Evaluator, scoring the 1,020
// random-agent trajectories (MP rules, with nDTW/SDTW/CLS), and the whole load + score pipeline.
// Peer: tests/bench/python/eval_reference.py (the official MP eval.py logic with networkx), same files.
#include <benchmark/benchmark.h>

#include <avln/evaluation/evaluator.hpp>
#include <avln/evaluation/results.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/scan_set.hpp>

#include "bench_data.hpp"

namespace {

struct ValSeen {
  avln::graph::Dataset data =
      avln::graph::Dataset::load(avln::bench::data_dir() / "R2R" / "R2R_val_seen.json");
  avln::graph::ScanSet scans =
      avln::graph::ScanSet::load(avln::bench::data_dir() / "connectivity", data.scans());
  std::filesystem::path results_file =
      avln::bench::data_dir() / "reference" / "val_seen" / "random_agent.json.gz";
  std::vector<avln::graph::EpisodeResult> results = avln::evaluation::read_results(results_file);
};

const ValSeen& val_seen() {
  static const ValSeen v;
  return v;
}

void BM_ReadResults(benchmark::State& state) {
  const auto& v = val_seen();
  for (auto _ : state) benchmark::DoNotOptimize(avln::evaluation::read_results(v.results_file));
}
BENCHMARK(BM_ReadResults)->Unit(benchmark::kMillisecond);

void BM_EvaluatorConstruction(benchmark::State& state) {
  const auto& v = val_seen();
  for (auto _ : state) benchmark::DoNotOptimize(avln::evaluation::Evaluator(v.scans, v.data.episodes()));
}
BENCHMARK(BM_EvaluatorConstruction)->Unit(benchmark::kMicrosecond);

void BM_ScoreRandom1020(benchmark::State& state) {
  const auto& v = val_seen();
  const avln::evaluation::Evaluator evaluator(v.scans, v.data.episodes());
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.evaluate(v.results));
  state.SetItemsProcessed(state.iterations() * 1020);
}
BENCHMARK(BM_ScoreRandom1020)->Unit(benchmark::kMillisecond);

// Python peer's "Evaluation init": load the 56 val_seen scans and their all-pairs distances.
void BM_LoadScansAndEvaluator(benchmark::State& state) {
  const auto& v = val_seen();
  for (auto _ : state) {
    const auto scans = avln::graph::ScanSet::load(avln::bench::data_dir() / "connectivity", v.data.scans(),
                                                  static_cast<unsigned>(state.range(0)));
    benchmark::DoNotOptimize(avln::evaluation::Evaluator(scans, v.data.episodes()));
  }
}
BENCHMARK(BM_LoadScansAndEvaluator)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
