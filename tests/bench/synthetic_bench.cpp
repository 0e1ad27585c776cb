// Speed of the synthetic world generator: the default world (12 houses) and a single house, in memory.
#include <benchmark/benchmark.h>

#include <avln/synthetic/synthetic_world.hpp>

namespace {

void BM_GenerateDefaultWorld(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(avln::graph::SyntheticWorld::generate({}));
}
BENCHMARK(BM_GenerateDefaultWorld)->Unit(benchmark::kMillisecond);

void BM_GenerateOneHouse(benchmark::State& state) {
  avln::graph::SyntheticWorldOptions options;
  options.houses = 1;
  options.unseen_houses = 0;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    options.seed = ++seed;
    benchmark::DoNotOptimize(avln::graph::SyntheticWorld::generate(options));
  }
}
BENCHMARK(BM_GenerateOneHouse)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
