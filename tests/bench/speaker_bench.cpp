// Speaker speed on the embedded synthetic world with the real data's shapes: teacher-forced training
// iterations per second through policy::SpeakerTrainer (route observation, forward, backward, gradient
// clipping, Adam step), the network's part of it alone (through policy/src's private headers), and
// greedy instructions per second (Speaker::generate), on 1 libtorch thread.
// Shapes: 449 feature columns (321 visual + 128 angle), routes of 5-7 steps (the synthetic world's
// training routes of that length), instructions of 24-32 random words (26-34 tokens with <BOS> and
// <EOS>) over a vocabulary of 919 tokens, the speaker's default sizes. The PyTorch peer is
// tests/bench/python/speaker_reference.py (same model, sizes, batch and shapes).
// Usage: build/tests/bench/speaker_bench [--benchmark_filter=Train]
#include <benchmark/benchmark.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/tokenizer.hpp>
#include <avln/graph/panorama.hpp>
#include <avln/planners/route_observation.hpp>
#include <avln/policy/runtime.hpp>
#include <avln/policy/speaker_trainer.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "speaker_internal.hpp"
#include "speaker_routes.hpp"

namespace {

using namespace avln;

constexpr int kVisual = 321;  // feature columns before the 128 angle columns
constexpr std::size_t kVocabulary = bench::kSpeakerVocabulary;
constexpr std::size_t kStoredViews = 400;  // distinct panoramas of the feature store
constexpr int kTrainBatch = 16;
constexpr int kGenerateBatch = 64;
constexpr int kGenerateWords = 30;  // words per greedy instruction at most (a trained speaker's)

// A store of pseudo-random visual features (one panorama per (scan, viewpoint) hash slot) with the
// angle features of the agent's heading: the lookup a precomputed feature file gives (the model's cost
// does not depend on the values).
class StoredFeatures final : public planners::ObservationSource {
 public:
  StoredFeatures() : store_(kStoredViews * graph::kViewCount * kVisual) {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<float> unit(0.f, 1.f);
    for (auto& x : store_) x = unit(rng);
  }
  int feature_size() const override { return kVisual + graph::kAngleFeatureSize; }
  bool has(const graph::Scan&, graph::VertexId) const override { return true; }
  void fill(planners::StepObservation& obs) const override {
    const int f = feature_size();
    const auto slot =
        (std::hash<std::string>{}(obs.scan->name()) ^ (obs.viewpoint * 0x9E3779B97F4A7C15ull)) % kStoredViews;
    const float* views = store_.data() + slot * graph::kViewCount * kVisual;
    obs.panorama.resize(graph::kViewCount, f);
    for (int i = 0; i < graph::kViewCount; ++i) {
      std::copy(views + i * kVisual, views + (i + 1) * kVisual, obs.panorama.row(i).data());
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

 private:
  std::vector<float> store_;
};

struct World {
  World() {
    const auto dir = std::filesystem::temp_directory_path() / "avln_speaker_bench_world";
    graph::SyntheticWorld::generate({.seed = 1}).write(dir);
    scans = std::make_unique<graph::ScanSet>(graph::ScanSet::load(dir / "connectivity"));
    bench::SpeakerRoutes routes(graph::Dataset::load(dir / "R2R" / "R2R_train.json"));
    vocabulary = std::move(routes.vocabulary);
    train = std::move(routes.train);
  }
  policy::Speaker speaker() const {
    policy::SpeakerConfig c;
    c.vocabulary = vocabulary;
    c.feature_size = features.feature_size();
    c.observations.hash_dims = kVisual;  // the spec's visual width (the bench's features are not stored)
    return policy::Speaker(c, 1);
  }
  std::unique_ptr<graph::ScanSet> scans;
  std::vector<std::string> vocabulary;
  std::vector<graph::Episode> train;
  StoredFeatures features;
};

const World& world() {
  static const World w;
  return w;
}

// One SpeakerTrainer::step per iteration: 16 routes observed, teacher-forced cross-entropy, backward,
// gradient clipping at 40, Adam.
void BM_SpeakerTrain(benchmark::State& state) {
  policy::configure_process_runtime(1);
  const auto& w = world();
  auto s = w.speaker();
  policy::SpeakerTrainer t(s, *w.scans, w.features, w.train, {.batch = kTrainBatch});
  t.step();  // warm-up
  for (auto _ : state) benchmark::DoNotOptimize(t.step());
  state.counters["it/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["parameters"] = static_cast<double>(s.parameter_count());
}

// The route observation part of a training iteration alone (16 routes through observe_route).
void BM_SpeakerObserveRoutes(benchmark::State& state) {
  const auto& w = world();
  std::size_t next = 0;
  for (auto _ : state)
    for (int i = 0; i < kTrainBatch; ++i, next = (next + 1) % w.train.size())
      benchmark::DoNotOptimize(planners::observe_route(*w.scans, w.features, w.train[next]));
  state.counters["batches/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The network's part of BM_SpeakerTrain on 8 batches observed beforehand (the same tensors as the
// trainer's): teacher-forced logits, cross-entropy (ignore_index <PAD>), backward, clipping, Adam.
void BM_SpeakerTrainNetwork(benchmark::State& state) {
  policy::configure_process_runtime(1);
  const auto& w = world();
  auto s = w.speaker();
  auto& net = policy::detail::speaker_net(s);
  struct Batch {
    policy::detail::RouteBatch routes;
    torch::Tensor tokens;
  };
  std::vector<Batch> batches;
  for (std::size_t b = 0; b + kTrainBatch <= w.train.size() && batches.size() < 8; b += kTrainBatch) {
    std::vector<planners::RouteObservation> routes;
    std::vector<std::vector<std::int64_t>> tokens;
    for (std::size_t i = b; i < b + kTrainBatch; ++i) {
      routes.push_back(planners::observe_route(*w.scans, w.features, w.train[i]));
      tokens.push_back(s.encode(w.train[i].instruction));
    }
    batches.push_back(
        {policy::detail::route_batch(routes, s.config().feature_size),
         policy::detail::token_batch(tokens, static_cast<std::int64_t>(kVocabulary), s.vocabulary().bos())});
  }
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(1e-3));
  s.set_training(true);
  auto step = [&](const Batch& b) {
    const auto logits = net->teacher_logits(b.routes, b.tokens);
    const auto targets = b.tokens.narrow(1, 1, b.tokens.size(1) - 1);
    const auto loss = torch::nn::functional::cross_entropy(
        logits.reshape({-1, logits.size(2)}), targets.reshape({-1}),
        torch::nn::functional::CrossEntropyFuncOptions().ignore_index(graph::Vocabulary::kPad));
    adam.zero_grad();
    loss.backward();
    torch::nn::utils::clip_grad_norm_(net->parameters(), 40);
    adam.step();
    return loss.item<double>();
  };
  std::size_t next = 0;
  step(batches[next++]);  // warm-up
  for (auto _ : state) benchmark::DoNotOptimize(step(batches[next++ % batches.size()]));
  state.counters["it/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Greedy instructions of 64 observed routes (evaluation mode, <UNK> banned), 30 words each: the
// untrained speaker's <EOS> is pushed out of reach (its projection bias at -1e4; an untrained argmax
// says the same word for every route and may say <EOS> for all of them at any step), so every batch
// runs the 30 decoder steps of a trained speaker's instruction. The peer does the same.
void BM_SpeakerGenerate(benchmark::State& state) {
  policy::configure_process_runtime(1);
  const auto& w = world();
  auto s = w.speaker();
  {
    const torch::NoGradGuard no_grad;
    policy::detail::speaker_net(s)->projection->bias[graph::Vocabulary::kEos].fill_(-1e4);
  }
  std::vector<planners::RouteObservation> routes;
  for (int i = 0; i < kGenerateBatch; ++i)
    routes.push_back(planners::observe_route(*w.scans, w.features, w.train[static_cast<std::size_t>(i)]));
  const policy::GenerateOptions options{.max_length = kGenerateWords};
  std::size_t words = 0;
  benchmark::DoNotOptimize(s.generate(routes, options));  // warm-up
  for (auto _ : state)
    for (const auto& instruction : s.generate(routes, options)) words += instruction.size();
  const auto n = static_cast<double>(state.iterations() * routes.size());
  state.counters["instructions/s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["words/instruction"] = static_cast<double>(words) / n;
}

// Routes of 5, 6 and 7 steps, mean steps per route and tokens per instruction of the training set
// (inputs of the Python peer: its --length-weights).
void BM_SpeakerShape(benchmark::State& state) {
  const auto& w = world();
  const auto s = w.speaker();
  double steps = 0, tokens = 0, of_length[3] = {0, 0, 0};
  for (auto _ : state) {
    steps = tokens = of_length[0] = of_length[1] = of_length[2] = 0;
    for (const auto& e : w.train) {
      steps += static_cast<double>(e.path.size());
      of_length[e.path.size() - 5] += 1;
      tokens += static_cast<double>(s.encode(e.instruction).size());
    }
  }
  const auto n = static_cast<double>(w.train.size());
  state.counters["routes_5"] = of_length[0];
  state.counters["routes_6"] = of_length[1];
  state.counters["routes_7"] = of_length[2];
  state.counters["steps_per_route"] = steps / n;
  state.counters["tokens_per_instruction"] = tokens / n;
}

BENCHMARK(BM_SpeakerTrain)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK(BM_SpeakerTrainNetwork)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK(BM_SpeakerObserveRoutes)->Unit(benchmark::kMillisecond)->MinTime(1);
BENCHMARK(BM_SpeakerGenerate)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK(BM_SpeakerShape)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
