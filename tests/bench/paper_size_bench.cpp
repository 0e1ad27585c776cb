// The models at the paper's feature size: 2,048 visual columns per view (synthetic values written as a
// ResNet feature TSV, turned into a float16 cache by graph::build_feature_cache, read memory-mapped
// through planners::ObservationFeatures, which appends the 128 angle columns: 2,176 in all), 36 views,
// batch 64, EnvDrop's sizes (hidden 512, word embedding 256). Follower training (imitation) and
// inference, the active agent's imitation iteration (S = 1 and 4) and the speaker's training step, on
// the synthetic world's training episodes and 1 libtorch thread (AVLN_BENCH_THREADS to change it).
// Each benchmark reports the process's peak resident memory so far (peak_rss_MiB: run one benchmark
// per process for its own, as tests/bench/run_paper_size.sh does) and the cache's size on disk
// (cache_MiB). The PyTorch peers are follower_reference.py,
// active_reference.py and speaker_reference.py in tests/bench/python/, given the same sizes.
// Usage: build/tests/bench/paper_size_bench [--benchmark_filter=Follower]
#include <benchmark/benchmark.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/tokenizer.hpp>
#include <avln/graph/features/feature_cache.hpp>
#include <avln/graph/features/feature_tsv.hpp>
#include <avln/graph/panorama.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/planners/observation_features.hpp>
#include <avln/policy/active_trainer.hpp>
#include <avln/policy/instruction_encoder.hpp>
#include <avln/policy/runtime.hpp>
#include <avln/policy/speaker_trainer.hpp>
#include <avln/policy/trainer.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "speaker_routes.hpp"

namespace {

using namespace avln;

constexpr std::size_t kVisual = 2048;  // ResNet-152's pool5 width
constexpr int kBatch = 64;
constexpr int kHidden = 512;
constexpr int kWordEmbedding = 256;
constexpr int kKnowledge = 512;  // the explorer's knowledge state, the follower's hidden size

int bench_threads() {
  const char* env = std::getenv("AVLN_BENCH_THREADS");
  return env && *env ? std::atoi(env) : 1;
}

// Peak resident memory of the process in MiB (VmHWM of /proc/self/status).
double peak_rss_mib() {
  std::ifstream status("/proc/self/status");
  for (std::string key; status >> key;) {
    if (key == "VmHWM:") {
      double kib = 0;
      status >> kib;
      return kib / 1024;
    }
    status.ignore(1 << 20, '\n');
  }
  return 0;
}

// Writes the TSV of the scans' viewpoints (36 x 2,048 deterministic values in [0, 1), like ReLU
// activations) and builds the float16 cache from it, as `avln observations cache` does.
void write_feature_cache(const graph::ScanSet& scans, const std::set<std::string>& used,
                         const std::filesystem::path& cache) {
  const auto tsv = cache.parent_path() / "features.tsv";
  {
    std::ofstream out(tsv, std::ios::binary);
    std::vector<float> values(graph::kViewCount * kVisual);
    std::uint64_t h = 1;
    for (const auto& name : used) {
      const auto& scan = scans.scan(name);
      for (graph::VertexId v = 0; v < scan.size(); ++v) {
        for (auto& x : values) {
          h ^= h >> 31, h *= 0xbf58476d1ce4e5b9ull, h += 0x9E3779B97F4A7C15ull;
          x = static_cast<float>(h >> 40) * 0x1.0p-24f;
        }
        out << graph::format_feature_row(name, scan.viewpoint_id(v), values);
      }
    }
  }
  graph::build_feature_cache(tsv, cache, kVisual, graph::FeatureType::float16);
  std::filesystem::remove(tsv);
}

struct World {
  World() {
    const auto dir = std::filesystem::temp_directory_path() / "avln_paper_size_bench";
    graph::SyntheticWorld::generate({.seed = 1}).write(dir);
    scans = std::make_unique<graph::ScanSet>(graph::ScanSet::load(dir / "connectivity"));
    train = std::make_unique<graph::Dataset>(graph::Dataset::load(dir / "R2R" / "R2R_train.json"));
    vocabulary = std::make_shared<const graph::Vocabulary>(graph::Vocabulary::build({train.get()}, 1));
    std::set<std::string> used;
    for (const auto& e : train->episodes()) used.insert(e.scan);
    cache_file = dir / "features_2048_float16.avlnfeat";
    write_feature_cache(*scans, used, cache_file);
    cache = std::make_unique<graph::FeatureCache>(graph::FeatureCache::open(cache_file));
    features = std::make_unique<planners::ObservationFeatures>(*cache);
    speaker_routes = std::make_unique<bench::SpeakerRoutes>(*train);
  }
  policy::Follower follower() const {
    policy::FollowerConfig c;
    c.vocabulary = vocabulary->tokens();
    c.feature_size = features->feature_size();
    c.word_embedding = kWordEmbedding;
    c.hidden = kHidden;
    c.observations.hash_dims = kVisual;  // the spec's visual width (the spec kinds know object words only)
    return policy::Follower(c, policy::vocabulary_encoder(vocabulary, 80), 1);
  }
  policy::Speaker speaker() const {
    policy::SpeakerConfig c;
    c.vocabulary = speaker_routes->vocabulary;
    c.feature_size = features->feature_size();
    c.word_embedding = kWordEmbedding;
    c.hidden = kHidden;
    c.observations.hash_dims = kVisual;
    return policy::Speaker(c, 1);
  }
  double cache_mib() const { return static_cast<double>(std::filesystem::file_size(cache_file)) / (1 << 20); }

  std::unique_ptr<graph::ScanSet> scans;
  std::unique_ptr<graph::Dataset> train;
  std::shared_ptr<const graph::Vocabulary> vocabulary;
  std::filesystem::path cache_file;
  std::unique_ptr<graph::FeatureCache> cache;
  std::unique_ptr<planners::ObservationFeatures> features;
  std::unique_ptr<bench::SpeakerRoutes> speaker_routes;
};

const World& world() {
  static const World w;
  return w;
}

// Times one call of `step` per iteration after a warm-up, with the rate and the memory counters.
template <class Step>
void time_steps(benchmark::State& state, const Step& step, double items_per_step, const char* rate_name) {
  step();  // warm-up
  for (auto _ : state) step();
  state.counters[rate_name] = benchmark::Counter(static_cast<double>(state.iterations()) * items_per_step,
                                                 benchmark::Counter::kIsRate);
  state.counters["peak_rss_MiB"] = peak_rss_mib();
  state.counters["cache_MiB"] = world().cache_mib();
}

// FollowerTrainer::step, teacher forcing: 64 episodes observed from the cache, forward, backward, Adam.
void BM_FollowerTrainTeacher(benchmark::State& state) {
  policy::configure_process_runtime(bench_threads());
  const auto& w = world();
  auto f = w.follower();
  policy::FollowerTrainer t(f, *w.scans, *w.features, w.train->episodes(),
                            {.batch = kBatch, .feedback = policy::Feedback::teacher, .learning_rate = 1e-4});
  const auto step = [&] { benchmark::DoNotOptimize(t.step()); };
  time_steps(state, step, 1, "it/s");
  state.counters["parameters"] = static_cast<double>(f.parameter_count());
  state.counters["vocabulary"] = static_cast<double>(w.vocabulary->size());
}

// Evaluation-mode rollouts of 64 episodes along the teacher's route (follower_bench's BM_Inference).
void BM_FollowerInference(benchmark::State& state) {
  policy::configure_process_runtime(bench_threads());
  const auto& w = world();
  auto f = w.follower();
  const std::span<const graph::Episode> batch(w.train->episodes().data(), kBatch);
  planners::Navigator nav(*w.scans, f, {.choice = planners::Choice::teacher}, w.features.get());
  const auto run = [&] { benchmark::DoNotOptimize(nav.run(batch)); };
  time_steps(state, run, kBatch, "episodes/s");
}

// The active agent's imitation iteration with the exploration teacher-forced along the teacher's path,
// S = range(0) (follower_bench's BM_TrainActiveTeacher).
void BM_ActiveTrainTeacher(benchmark::State& state) {
  policy::configure_process_runtime(bench_threads());
  const auto& w = world();
  policy::ActiveAgent agent(w.follower(), {.knowledge = kKnowledge}, 1);
  policy::ActiveTrainer t(
      agent, *w.scans, *w.features, w.train->episodes(),
      {.navigation = {.batch = kBatch, .feedback = policy::Feedback::teacher, .learning_rate = 1e-4},
       .max_exploration_steps = static_cast<int>(state.range(0)),
       .imitation_exploration = planners::Choice::teacher});
  const auto step = [&] { benchmark::DoNotOptimize(t.step()); };
  time_steps(state, step, 1, "it/s");
  state.counters["parameters"] = static_cast<double>(agent.parameter_count());
}

// SpeakerTrainer::step on 64 routes of 5-7 steps with 24-32-word instructions (speaker_bench's shapes).
void BM_SpeakerTrain(benchmark::State& state) {
  policy::configure_process_runtime(bench_threads());
  const auto& w = world();
  auto s = w.speaker();
  policy::SpeakerTrainer t(s, *w.scans, *w.features, w.speaker_routes->train, {.batch = kBatch});
  const auto step = [&] { benchmark::DoNotOptimize(t.step()); };
  time_steps(state, step, 1, "it/s");
  state.counters["parameters"] = static_cast<double>(s.parameter_count());
}

BENCHMARK(BM_FollowerTrainTeacher)->Unit(benchmark::kMillisecond)->MinTime(10);
BENCHMARK(BM_FollowerInference)->Unit(benchmark::kMillisecond)->MinTime(10);
BENCHMARK(BM_ActiveTrainTeacher)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->MinTime(10);
BENCHMARK(BM_SpeakerTrain)->Unit(benchmark::kMillisecond)->MinTime(10);

}  // namespace

BENCHMARK_MAIN();
