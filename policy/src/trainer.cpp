// FollowerTrainer: batches, rollouts through the recorder, the optimizer step, resumable checkpoints.
#include <avln/detail/json.hpp>
#include <avln/graph/seeded_random.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/trainer.hpp>
#include <avln/policy/training_run.hpp>
#include <sstream>

#include "adam_state.hpp"
#include "checkpoint.hpp"
#include "data_parallel.hpp"
#include "follower_internal.hpp"
#include "losses.hpp"
#include "speaker_internal.hpp"
#include "training_progress.hpp"
#include "view_encoding.hpp"

namespace avln::policy {

void check_observations(const graph::ScanSet& scans, const planners::ObservationSource& observations,
                        std::span<const graph::Episode> episodes, const std::string& source) {
  for (const auto& e : episodes) {
    const std::string item = "instr_id " + e.instr_id;
    if (!scans.contains(e.scan)) throw Error(source, item, "unknown scan " + e.scan);
    const auto& scan = scans.scan(e.scan);
    const auto start = scan.find(e.start());
    if (!start) throw Error(source, item, "unknown viewpoint " + e.start());
    if (!observations.has(scan, *start))
      throw Error(source, item, "no observations for scan " + e.scan + " (viewpoint " + e.start() + ")");
  }
}

std::string TrainOptions::to_json() const {
  avln::detail::JsonWriter w;
  w.raw("{").key("batch").num(batch).raw(",").key("seed").num(seed).raw(",");
  w.key("feedback").str(enum_name(feedback)).raw(",").key("ml_weight").num(ml_weight).raw(",");
  w.key("reward").str(enum_name(reward)).raw(",").key("learning_rate").num(learning_rate).raw(",");
  w.key("gradient_clip").num(gradient_clip).raw(",").key("gamma").num(gamma).raw(",");
  w.key("entropy_weight").num(entropy_weight).raw(",").key("success_distance").num(success_distance).raw(",");
  w.key("max_steps").num(max_steps).raw("}");
  return w.take();
}

TrainOptions TrainOptions::from_json(const std::string& json, const std::string& source) {
  simdjson::dom::parser parser;
  const auto obj =
      avln::detail::object<Error>(avln::detail::parse_json<Error>(parser, json, source), source, "options");
  auto field = [&](const char* key) { return avln::detail::field<Error>(obj, key, source, "options"); };
  auto item = [](const char* key) { return std::string("options ") + key; };
  auto number = [&](const char* key) { return avln::detail::number<Error>(field(key), source, item(key)); };
  auto integer = [&](const char* key) {
    return static_cast<int>(avln::detail::integer<Error>(field(key), source, item(key)));
  };
  auto text = [&](const char* key) { return avln::detail::string<Error>(field(key), source, item(key)); };
  auto choice = [&]<class E>(const char* key, E) {
    const auto name = text(key);
    const auto value = parse_enum<E>(name);
    if (!value) throw Error(source, item(key), "unknown '" + name + "' (expected " + enum_choices<E>() + ")");
    return *value;
  };
  TrainOptions o;
  o.batch = integer("batch");
  if (field("seed").get(o.seed)) throw Error(source, item("seed"), "expected an unsigned 64-bit integer");
  o.feedback = choice("feedback", Feedback{});
  o.ml_weight = number("ml_weight");
  o.reward = choice("reward", RewardKind{});
  o.learning_rate = number("learning_rate");
  o.gradient_clip = number("gradient_clip");
  o.gamma = number("gamma");
  o.entropy_weight = number("entropy_weight");
  o.success_distance = number("success_distance");
  o.max_steps = integer("max_steps");
  return o;
}

struct FollowerTrainer::State {
  Follower* follower;
  const graph::ScanSet* scans;
  const planners::ObservationSource* observations;
  std::vector<graph::Episode> train;
  TrainOptions options;
  Augmentation augment;
  std::unique_ptr<torch::optim::Adam> adam;
  detail::TrainingProgress progress;
  detail::StepRecorder recorder;

  State(Follower& f, const graph::ScanSet& sc, const planners::ObservationSource& o,
        std::vector<graph::Episode> t, TrainOptions opt, Augmentation a)
      : follower(&f),
        scans(&sc),
        observations(&o),
        train(std::move(t)),
        options(opt),
        augment(std::move(a)),
        adam(std::make_unique<torch::optim::Adam>(detail::FollowerAccess::net(f)->parameters(),
                                                  torch::optim::AdamOptions(opt.learning_rate))),
        progress(detail::augmented_progress(opt.seed, augment)) {}

  // One rollout; the follower's tensors land in `recorder` (attached by the caller's scope).
  std::vector<detail::StepTargets> rollout(std::span<const graph::Episode> batch, planners::Choice choice,
                                           std::uint64_t seed) {
    detail::RolloutTargets targets(*scans, options);
    planners::Navigator nav(*scans, *follower,
                            {.choice = choice, .max_steps = options.max_steps, .seed = seed}, observations);
    nav.run(batch, &targets);
    return std::move(targets.steps);
  }
};

FollowerTrainer::FollowerTrainer(Follower& follower, const graph::ScanSet& scans,
                                 const planners::ObservationSource& observations,
                                 std::vector<graph::Episode> train, TrainOptions options,
                                 Augmentation augment) {
  if (train.empty()) throw Error("", "training set", "has no episodes");
  for (const auto* set : {&train, &augment.episodes})
    for (const auto& e : *set)
      if (!e.has_goal())
        throw Error(set == &train ? "training set" : "augmentation set", "instr_id " + e.instr_id,
                    "training needs episodes with goals");
  if (options.batch < 1) throw Error("", "batch", "must be positive");
  check_observations(scans, observations, train, "training set");
  check_observations(scans, observations, augment.episodes, "augmentation set");
  if (observations.feature_size() != follower.config().feature_size)
    throw Error("", "observations",
                "feature size " + std::to_string(observations.feature_size()) +
                    " differs from the follower's " + std::to_string(follower.config().feature_size));
  if (const auto& bt = augment.speaker; bt.speaker) {
    if (augment.episodes.empty() || !bt.observations || bt.max_words < 1)
      throw Error("", "augmentation speaker", "needs routes, its observations and max_words >= 1");
    check_back_translation(*bt.speaker, follower.config(), "augmentation speaker");
    check_observations(scans, *bt.observations, augment.episodes, "augmentation set");
  }
  state_ =
      std::make_unique<State>(follower, scans, observations, std::move(train), options, std::move(augment));
}

FollowerTrainer::~FollowerTrainer() = default;
long long FollowerTrainer::iteration() const noexcept { return state_->progress.iteration; }
const TrainOptions& FollowerTrainer::options() const noexcept { return state_->options; }
Follower& FollowerTrainer::follower() noexcept { return *state_->follower; }
const graph::ScanSet& FollowerTrainer::scans() const noexcept { return *state_->scans; }
const planners::ObservationSource& FollowerTrainer::observations() const noexcept {
  return *state_->observations;
}

IterationLosses FollowerTrainer::step() {
  auto& s = *state_;
  auto& net = detail::FollowerAccess::net(*s.follower);
  const auto saved = s.progress;
  struct ClearBatchMask {
    Follower& follower;
    ~ClearBatchMask() { follower.set_batch_mask({}); }
  } clear_mask{*s.follower};
  try {
    detail::RankStep rank(process_group(), s.options.seed, s.progress.iteration);
    auto [batch, ml_weight, augmented] =
        detail::next_iteration_batch(s.progress, s.train, s.augment, s.options.batch, s.options.ml_weight);
    batch = rank.shard(std::move(batch));
    const detail::GeneratorStreamScope stream(rank.dropout_stream(s.progress.dropout_rng));
    if (augmented && s.augment.speaker.speaker) {  // on the fly: one mask for the speaker and the follower
      const auto drawn =
          detail::environment_mask(static_cast<std::int64_t>(s.follower->config().observations.visual_size()),
                                   s.follower->config().feature_dropout);
      std::vector<float> mask(drawn.data_ptr<float>(), drawn.data_ptr<float>() + drawn.numel());
      batch = back_translate(s.augment.speaker, *s.scans, batch, mask);
      s.follower->set_batch_mask(std::move(mask));
    }
    IterationLosses out;
    torch::Tensor loss = torch::zeros({});
    if (s.options.feedback != Feedback::sample) {
      const detail::RecordingScope recording(*s.follower, s.recorder, true);
      const auto steps = s.rollout(batch, planners::Choice::teacher, 0);
      const auto il = detail::imitation_loss(s.recorder.steps, steps, batch.size());
      out.imitation = il.item<double>();
      loss = loss + il * (s.options.feedback == Feedback::teacher ? 1.0 : ml_weight);
    }
    if (s.options.feedback != Feedback::teacher) {
      const detail::RecordingScope recording(*s.follower, s.recorder, true);
      const auto steps =
          s.rollout(batch, planners::Choice::sample,
                    rank.sampling_seed(detail::sampling_seed(s.options.seed, s.progress.iteration)));
      const auto rl = detail::a2c_loss(
          s.recorder.steps, steps, batch.size(), [&net](const torch::Tensor& h) { return net->value(h); },
          s.options.gamma, s.options.entropy_weight);
      out.a2c = rl.item<double>();
      loss = loss + rl;
    }
    s.adam->zero_grad();
    loss.backward();
    out.total = loss.item<double>();
    rank.average(*s.adam, static_cast<double>(batch.size()), out);
    for (auto* module :
         std::initializer_list<torch::nn::Module*>{net->encoder.get(), net->decoder.get(), net->critic.get()})
      torch::nn::utils::clip_grad_norm_(module->parameters(), s.options.gradient_clip);
    s.adam->step();
    ++s.progress.iteration;
    return out;
  } catch (...) {
    s.progress = saved;
    throw;
  }
}

double FollowerTrainer::imitation_loss(std::span<const graph::Episode> episodes) {
  auto& s = *state_;
  s.recorder.keep_graph = false;
  struct KeepGraph {
    detail::StepRecorder& recorder;
    ~KeepGraph() { recorder.keep_graph = true; }
  } restore{s.recorder};
  const detail::RecordingScope recording(*s.follower, s.recorder, false);
  const auto steps = s.rollout(episodes, planners::Choice::teacher, 0);
  return detail::imitation_loss(s.recorder.steps, steps, episodes.size()).item<double>();
}

void FollowerTrainer::save_checkpoint(const std::filesystem::path& file) const {
  const auto& s = *state_;
  detail::CheckpointWriter w("follower", s.follower->config().observations);
  detail::write_follower(w, *s.follower);
  detail::write_adam_state(w, *s.adam);
  w.string("trainer/options", s.options.to_json());
  detail::write_augmentation(w, s.augment);
  s.progress.write(w);
  w.save(file);
}

void FollowerTrainer::load_checkpoint(const std::filesystem::path& file) {
  auto& s = *state_;
  detail::CheckpointReader r(file, "follower");
  const std::string& path = r.file();
  detail::check_same_follower(path, detail::read_follower_config(r), s.follower->config());
  const auto options = TrainOptions::from_json(r.string("trainer/options"), path);
  if (!(options == s.options))
    throw Error(path, "training options",
                "the checkpoint was trained with " + options.to_json() + ", not " + s.options.to_json());
  detail::check_augmentation(r, s.augment);
  // Read everything before changing anything: a bad file leaves the trainer as it was.
  auto progress = detail::TrainingProgress::read(r, s.train.size(), s.augment.episodes.size());
  const auto install_optimizer = detail::read_adam_state(r, *s.adam);
  r.modules({{"follower", detail::FollowerAccess::net(*s.follower).ptr()}});
  install_optimizer();
  s.progress = std::move(progress);
}

void FollowerTrainer::save_model(const std::filesystem::path& file) const { state_->follower->save(file); }

std::vector<graph::EpisodeResult> FollowerTrainer::validate(std::span<const graph::Episode> episodes,
                                                            std::size_t batch) {
  auto& s = *state_;
  return run_follower(*s.follower, *s.scans, *s.observations, episodes, batch, s.options.max_steps);
}

namespace detail {

TrainingProgress::TrainingProgress(std::uint64_t seed)
    : data(seed), dropout_rng(seeded_generator_state(seed)) {}

std::uint64_t augment_seed(std::uint64_t seed) { return seed ^ 0xA5A5A5A55A5A5A5Aull; }

TrainingProgress augmented_progress(std::uint64_t seed, const Augmentation& augment) {
  TrainingProgress p(seed);
  if (!augment.episodes.empty()) p.augment.emplace(augment_seed(seed));
  return p;
}

IterationBatch next_iteration_batch(TrainingProgress& p, const std::vector<graph::Episode>& train,
                                    const Augmentation& augment, int size, double ml_weight) {
  if (p.augment && p.iteration % 2 == 1)
    return {p.augment->next_batch(augment.episodes, size), augment.ml_weight, true};
  return {p.next_batch(train, size), ml_weight, false};
}

namespace {

std::string augmentation_json(const Augmentation& a) {
  avln::detail::JsonWriter w;
  w.raw("{").key("episodes").num(a.episodes.size()).raw(",").key("ml_weight").num(a.ml_weight);
  if (a.speaker.speaker) {
    std::ostringstream hash;
    hash << std::hex << parameter_fingerprint(*a.speaker.speaker);
    w.raw(",").key("speaker").str(hash.str()).raw(",").key("max_words").num(a.speaker.max_words);
  }
  w.raw("}");
  return w.take();
}

}  // namespace

void write_augmentation(CheckpointWriter& w, const Augmentation& augment) {
  if (!augment.episodes.empty()) w.string("trainer/augment", augmentation_json(augment));
}

void check_augmentation(CheckpointReader& r, const Augmentation& augment) {
  if (augment.episodes.empty() || !r.contains("trainer/augment"))
    return;  // TrainingProgress::read checks presence
  const auto stored = r.string("trainer/augment");
  if (stored != augmentation_json(augment))
    throw Error(
        r.file(), "trainer/augment",
        "the checkpoint was trained with the augmentation " + stored + ", not " + augmentation_json(augment));
}

std::vector<graph::Episode> DataOrder::next_batch(const std::vector<graph::Episode>& episodes, int size) {
  std::vector<graph::Episode> batch;
  while (batch.size() < static_cast<std::size_t>(size)) {
    if (position == order.size()) {
      order.resize(episodes.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::int64_t>(i);
      for (std::size_t i = order.size(); i > 1; --i)
        std::swap(order[i - 1], order[graph::uniform_below(rng, i)]);
      position = 0;
    }
    batch.push_back(episodes[static_cast<std::size_t>(order[position++])]);
  }
  return batch;
}

void DataOrder::write(CheckpointWriter& w, const std::string& prefix) const {
  std::ostringstream text;
  text << rng;
  w.string(prefix + "data_rng", text.str());
  w.tensor(prefix + "order", torch::tensor(order, torch::kLong));
  w.integer(prefix + "position", static_cast<std::int64_t>(this->position));
}

DataOrder DataOrder::read(CheckpointReader& r, const std::string& prefix, std::size_t size) {
  const std::string& path = r.file();
  DataOrder d(0);
  const auto position = r.integer(prefix + "position");
  const auto order = r.tensor(prefix + "order");
  std::istringstream rng_text(r.string(prefix + "data_rng"));
  if (!(rng_text >> d.rng)) throw Error(path, prefix + "data_rng", "unreadable generator state");
  if (order.scalar_type() != torch::kLong || order.dim() != 1)
    throw Error(path, prefix + "order", "not a list of episode indices");
  d.order.assign(order.data_ptr<std::int64_t>(), order.data_ptr<std::int64_t>() + order.numel());
  if (position < 0 || static_cast<std::size_t>(position) > d.order.size())
    throw Error(path, prefix + "position", "beyond the stored data order");
  d.position = static_cast<std::size_t>(position);
  for (auto i : d.order)
    if (i < 0 || static_cast<std::size_t>(i) >= size)
      throw Error(path, prefix + "order", "refers to episodes this training set does not have");
  return d;
}

void TrainingProgress::write(CheckpointWriter& w) const {
  w.integer("trainer/iteration", iteration);
  data.write(w, "trainer/");
  if (augment) augment->write(w, "trainer/augment/");
  w.tensor("trainer/dropout_rng", dropout_rng);
}

TrainingProgress TrainingProgress::read(CheckpointReader& r, std::size_t train_size,
                                        std::size_t augment_size) {
  const std::string& path = r.file();
  TrainingProgress p(0);
  p.iteration = r.integer("trainer/iteration");
  p.data = DataOrder::read(r, "trainer/", train_size);
  if (augment_size > 0) {
    if (!r.contains("trainer/augment/data_rng"))
      throw Error(path, "trainer/augment", "the checkpoint was trained without augmentation");
    p.augment = DataOrder::read(r, "trainer/augment/", augment_size);
  } else if (r.contains("trainer/augment/data_rng")) {
    throw Error(path, "trainer/augment", "the checkpoint was trained with augmentation (give --augment)");
  }
  p.dropout_rng = r.tensor("trainer/dropout_rng");
  try {
    at::detail::createCPUGenerator().set_state(p.dropout_rng);
  } catch (const c10::Error&) {
    throw Error(path, "trainer/dropout_rng", "not a generator state");
  }
  return p;
}

void check_same_follower(const std::string& path, const FollowerConfig& stored, const FollowerConfig& mine) {
  if (stored.vocabulary != mine.vocabulary)
    throw Error(path, "vocabulary",
                "the checkpoint's vocabulary (" + std::to_string(stored.vocabulary.size()) +
                    " tokens) differs from this run's (" + std::to_string(mine.vocabulary.size()) +
                    " tokens)");
  if (stored.to_json() != mine.to_json())
    throw Error(
        path, "follower config",
        "the checkpoint holds a model of another size: " + stored.to_json() + " vs " + mine.to_json());
  if (!(stored.observations == mine.observations))
    throw Error(path, "observations",
                "the checkpoint was trained on other observations: " + stored.observations.to_json());
}

std::uint64_t sampling_seed(std::uint64_t seed, long long iteration) {
  return seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(iteration);
}

}  // namespace detail

}  // namespace avln::policy
