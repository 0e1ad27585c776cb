// Follower speed on the embedded synthetic world: training iterations per second (teacher forcing,
// and the IL + A2C mixture; with augmentation offline and on the fly) and inference episodes per second, on 1
// libtorch thread; the active agent's imitation iteration beside them. The PyTorch peers are
// tests/bench/python/ follower_reference.py and active_reference.py (same model sizes and batch). Usage:
// build/tests/bench/follower_bench [--benchmark_filter=Train]
#include <benchmark/benchmark.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/tokenizer.hpp>
#include <avln/graph/panorama.hpp>
#include <avln/planners/beam_search.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/policy/active_trainer.hpp>
#include <avln/policy/instruction_encoder.hpp>
#include <avln/policy/runtime.hpp>
#include <avln/policy/speaker.hpp>
#include <avln/policy/trainer.hpp>
#include <avln/policy/training_run.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <filesystem>
#include <memory>

namespace {

using namespace avln;

constexpr int kVisual = 256;  // feature columns before the 128 angle columns
constexpr int kBatch = 16;

// Deterministic pseudo-random view features (the model's cost does not depend on their values).
class RandomFeatures final : public planners::ObservationSource {
 public:
  int feature_size() const override { return kVisual + graph::kAngleFeatureSize; }
  bool has(const graph::Scan&, graph::VertexId) const override { return true; }
  void fill(planners::StepObservation& obs) const override {
    const int f = feature_size();
    obs.panorama.resize(graph::kViewCount, f);
    std::uint64_t h = obs.viewpoint * 0x9E3779B97F4A7C15ull + 1;
    for (int i = 0; i < graph::kViewCount; ++i) {
      for (int d = 0; d < kVisual; ++d) {
        h ^= h >> 31, h *= 0xbf58476d1ce4e5b9ull;
        obs.panorama(i, d) = static_cast<float>(h >> 40) * 0x1.0p-24f;
      }
      const auto a = graph::angle_feature(graph::view_heading(i) - graph::view_heading(obs.view_index),
                                          graph::view_elevation(i));
      std::copy(a.begin(), a.end(), obs.panorama.row(i).data() + kVisual);
    }
    const auto& cands = *obs.candidates;
    obs.candidate_features = planners::FeatureMatrix::Zero(static_cast<long>(cands.size()) + 1, f);
    for (std::size_t k = 0; k < cands.size(); ++k) {
      obs.candidate_features.row(k).head(kVisual) = obs.panorama.row(cands[k].point_id).head(kVisual);
      const auto a = graph::angle_feature(cands[k].heading, cands[k].elevation);
      std::copy(a.begin(), a.end(), obs.candidate_features.row(k).data() + kVisual);
    }
  }
};

struct World {
  World() {
    const auto dir = std::filesystem::temp_directory_path() / "avln_follower_bench_world";
    graph::SyntheticWorld::generate({.seed = 1}).write(dir);
    scans = std::make_unique<graph::ScanSet>(graph::ScanSet::load(dir / "connectivity"));
    train = std::make_unique<graph::Dataset>(graph::Dataset::load(dir / "R2R" / "R2R_train.json"));
    vocabulary = std::make_shared<const graph::Vocabulary>(graph::Vocabulary::build({train.get()}, 1));
  }
  policy::Follower follower() const {
    policy::FollowerConfig c;
    c.vocabulary = vocabulary->tokens();
    c.feature_size = features.feature_size();
    c.observations.hash_dims = kVisual;  // the spec's visual width (the bench's features are not stored)
    return policy::Follower(c, policy::vocabulary_encoder(vocabulary, 80), 1);
  }
  std::unique_ptr<graph::ScanSet> scans;
  std::unique_ptr<graph::Dataset> train;
  std::shared_ptr<const graph::Vocabulary> vocabulary;
  RandomFeatures features;
};

const World& world() {
  static const World w;
  return w;
}

void train_bench(benchmark::State& state, policy::Feedback feedback) {
  policy::configure_process_runtime(1);
  const auto& w = world();
  auto f = w.follower();
  policy::FollowerTrainer t(f, *w.scans, w.features, w.train->episodes(),
                            {.batch = kBatch, .feedback = feedback, .learning_rate = 1e-4});
  t.step();  // warm-up
  for (auto _ : state) benchmark::DoNotOptimize(t.step());
  state.counters["it/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_TrainTeacher(benchmark::State& state) { train_bench(state, policy::Feedback::teacher); }
void BM_TrainMix(benchmark::State& state) { train_bench(state, policy::Feedback::mix); }

// Teacher forcing with augmentation (the training set again as the augmented routes), offline (their
// own instructions) or written on the fly by an untrained default-size speaker (hidden 256), which
// rarely stops before the 120-word cap: every other iteration pays one masked greedy generation.
void augment_bench(benchmark::State& state, bool on_the_fly) {
  policy::configure_process_runtime(1);
  const auto& w = world();
  auto f = w.follower();
  policy::SpeakerConfig c;
  c.vocabulary = w.vocabulary->tokens();
  c.feature_size = w.features.feature_size();
  c.observations.hash_dims = kVisual;
  policy::Speaker speaker(c, 1);
  policy::Augmentation augment{.episodes = w.train->episodes()};
  if (on_the_fly) augment.speaker = {.speaker = &speaker, .observations = &w.features};
  policy::FollowerTrainer t(f, *w.scans, w.features, w.train->episodes(),
                            {.batch = kBatch, .feedback = policy::Feedback::teacher, .learning_rate = 1e-4},
                            augment);
  t.step();  // warm-up
  for (auto _ : state) benchmark::DoNotOptimize(t.step());
  state.counters["it/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_TrainAugmentedOffline(benchmark::State& state) { augment_bench(state, false); }
void BM_TrainAugmentedOnTheFly(benchmark::State& state) { augment_bench(state, true); }

// Evaluation-mode rollouts of 64 episodes along the teacher's route (an untrained argmax policy would
// stop or wander at random lengths; the model's work per step is the same).
void BM_Inference(benchmark::State& state) {
  policy::configure_process_runtime(1);
  const auto& w = world();
  auto f = w.follower();
  const auto& episodes = w.train->episodes();
  const std::span<const graph::Episode> batch(episodes.data(), 64);
  planners::Navigator nav(*w.scans, f, {.choice = planners::Choice::teacher}, &w.features);
  for (auto _ : state) benchmark::DoNotOptimize(nav.run(batch));
  state.counters["episodes/s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * batch.size()), benchmark::Counter::kIsRate);
}

// Beam search (EnvDrop's route collection, N = 5 candidates) with the follower in evaluation mode, 64
// training episodes in one lock-step batch; every expansion is one forked decoder step.
void BM_BeamSearch(benchmark::State& state) {
  policy::configure_process_runtime(1);
  const auto& w = world();
  auto f = w.follower();
  const auto& episodes = w.train->episodes();
  const std::span<const graph::Episode> batch(episodes.data(), 64);
  planners::BeamSearch beam(*w.scans, f, {.candidates = 5}, &w.features);
  std::size_t expansions = 0;
  for (auto _ : state) {
    const auto results = beam.run(batch);
    for (const auto& r : results) expansions += static_cast<std::size_t>(r.expansions);
  }
  const auto n = static_cast<double>(state.iterations() * batch.size());
  state.counters["episodes/s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["expansions/episode"] = static_cast<double>(expansions) / n;
}

// The same search with an (untrained) active agent exploring at each expansion with its learned gate,
// S = 4 (range 0): the cost of the exploration rounds per expansion.
void BM_BeamSearchActive(benchmark::State& state) {
  policy::configure_process_runtime(1);
  const auto& w = world();
  policy::ActiveAgent agent(w.follower(), {}, 1);
  const auto& episodes = w.train->episodes();
  const std::span<const graph::Episode> batch(episodes.data(), 64);
  planners::BeamSearch beam(*w.scans, agent, agent,
                            {.max_exploration_steps = static_cast<int>(state.range(0))}, {.candidates = 5},
                            &w.features);
  std::size_t expansions = 0, directions = 0;
  for (auto _ : state) {
    const auto results = beam.run(batch);
    for (const auto& r : results) {
      expansions += static_cast<std::size_t>(r.expansions);
      directions += static_cast<std::size_t>(r.explored_directions);
    }
  }
  const auto n = static_cast<double>(state.iterations() * batch.size());
  state.counters["episodes/s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["expansions/episode"] = static_cast<double>(expansions) / n;
  state.counters["directions/episode"] = static_cast<double>(directions) / n;
}

// Mean steps per episode and candidates per step of the teacher rollouts (inputs of the Python peer).
void BM_RolloutShape(benchmark::State& state) {
  const auto& w = world();
  struct Shape : planners::NavigatorVisitor {
    double steps = 0, candidates = 0;
    void on_step(int, std::span<const planners::StepObservation> obs, std::span<const planners::Logits>,
                 std::span<const int>) override {
      for (const auto& o : obs) steps += 1, candidates += o.stop_action();
    }
  } shape;
  planners::TeacherScorer teacher;
  for (auto _ : state) {
    shape = {};
    planners::Navigator(*w.scans, teacher, {}).run(w.train->episodes(), &shape);
  }
  const auto n = static_cast<double>(w.train->episodes().size());
  state.counters["steps_per_episode"] = shape.steps / n;
  state.counters["candidates_per_step"] = shape.candidates / shape.steps;
}

// The active agent (follower + the paper's explorer) trained by imitation with exploration length S
// (range 0). `exploration` is how the imitation rollout explores: teacher-forced along the teacher's
// path (the loop of the peer, tests/bench/python/active_reference.py --explore S), or sampled from the
// agent's own logits (avln train active's default: more and longer explorations per step).
void train_active_bench(benchmark::State& state, planners::Choice exploration) {
  policy::configure_process_runtime(1);
  const auto& w = world();
  policy::ActiveAgent agent(w.follower(), {}, 1);
  policy::ActiveTrainer t(
      agent, *w.scans, w.features, w.train->episodes(),
      {.navigation = {.batch = kBatch, .feedback = policy::Feedback::teacher, .learning_rate = 1e-4},
       .max_exploration_steps = static_cast<int>(state.range(0)),
       .imitation_exploration = exploration});
  t.step();  // warm-up
  for (auto _ : state) benchmark::DoNotOptimize(t.step());
  state.counters["it/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_TrainActiveTeacher(benchmark::State& state) { train_active_bench(state, planners::Choice::teacher); }
void BM_TrainActiveSampled(benchmark::State& state) { train_active_bench(state, planners::Choice::sample); }

BENCHMARK(BM_TrainTeacher)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK(BM_TrainActiveTeacher)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK(BM_TrainActiveSampled)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK(BM_TrainMix)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK(BM_TrainAugmentedOffline)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK(BM_TrainAugmentedOnTheFly)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK(BM_Inference)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK(BM_BeamSearch)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK(BM_BeamSearchActive)->Arg(4)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK(BM_RolloutShape)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
