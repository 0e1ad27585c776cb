// Route sampling at augmentation scale: every R2R-protocol route of the 61 train scans (~173k after
// excluding train/val_seen), then writing them as R2R JSON, and 5000 routes matching train. Scans and
// shortest paths load once, untimed. Usage: AVLN_DATA=../shared/data build/tests/bench/routes_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/route_sampler.hpp>

#include "bench_data.hpp"

namespace {

struct TrainScans {
  std::vector<std::string> names;
  avln::planners::RouteExclusions exclusions;
  avln::graph::ScanSet scans;
};

const TrainScans& train_scans() {
  static const TrainScans data = [] {
    const auto r2r = avln::bench::data_dir() / "R2R";
    const std::vector<std::string> names = avln::graph::Dataset::load(r2r / "R2R_train.json").scans();
    avln::planners::RouteExclusions ex;
    ex.add_file(r2r / "R2R_train.json");
    ex.add_file(r2r / "R2R_val_seen.json");
    auto scans = avln::graph::ScanSet::load(avln::bench::data_dir() / "connectivity", names);
    return TrainScans{names, std::move(ex), std::move(scans)};
  }();
  return data;
}

void BM_SampleAugmentation(benchmark::State& state) {
  const auto& d = train_scans();
  std::size_t routes = 0;
  for (auto _ : state) {
    auto sample =
        avln::planners::sample_routes(d.scans, d.names, avln::planners::kAllRoutes, d.exclusions, {{}, 1});
    routes = sample.routes.size();
    benchmark::DoNotOptimize(sample.routes.data());
  }
  state.counters["routes"] = static_cast<double>(routes);
}
BENCHMARK(BM_SampleAugmentation)->Unit(benchmark::kMillisecond);

void BM_SampleAndWriteJson(benchmark::State& state) {
  const auto& d = train_scans();
  for (auto _ : state) {
    auto sample = avln::planners::sample_routes(d.scans, d.names, 176000, d.exclusions, {{}, 1});
    auto json = avln::planners::routes_json(d.scans, sample.routes);
    benchmark::DoNotOptimize(json.data());
  }
}
BENCHMARK(BM_SampleAndWriteJson)->Unit(benchmark::kMillisecond);

// 5000 routes following R2R train's (edges, length decile) histogram.
void BM_SampleMatchingTrain(benchmark::State& state) {
  const auto& d = train_scans();
  const std::vector<std::filesystem::path> train{avln::bench::data_dir() / "R2R" / "R2R_train.json"};
  avln::planners::RouteSamplerOptions options;
  options.seed = 1;
  options.match = avln::planners::RouteDistribution::load(train);
  for (auto _ : state) {
    auto sample = avln::planners::sample_routes(d.scans, d.names, 5000, d.exclusions, options);
    benchmark::DoNotOptimize(sample.routes.data());
  }
}
BENCHMARK(BM_SampleMatchingTrain)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
