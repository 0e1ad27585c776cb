#include <avln/detail/json.hpp>
#include <avln/graph/io.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/planners/seeded_random.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/trainer.hpp>
#include <sstream>

#include "follower_net.hpp"

namespace avln::policy {
namespace {

const char* name(Feedback f) {
  return f == Feedback::teacher ? "teacher" : f == Feedback::sample ? "sample" : "mix";
}
const char* name(RewardKind r) { return r == RewardKind::paper ? "paper" : "envdrop"; }

// What a rollout records per step, aligned with the follower's StepRecords.
struct StepData {
  std::vector<int> actions, teachers;
  std::vector<double> rewards;
};

class RolloutRecorder : public planners::NavigatorVisitor {
 public:
  RolloutRecorder(const graph::ScanSet& scans, const TrainOptions& options)
      : scans_(scans), options_(options) {}
  std::vector<StepData> steps;

  void on_step(int, std::span<const planners::StepObservation> observations,
               std::span<const planners::Logits>, std::span<const int> actions) override {
    StepData data;
    for (std::size_t j = 0; j < observations.size(); ++j) {
      const auto& obs = observations[j];
      data.actions.push_back(actions[j]);
      data.teachers.push_back(obs.teacher_action);
      data.rewards.push_back(reward(obs, actions[j]));
    }
    steps.push_back(std::move(data));
  }

 private:
  double reward(const planners::StepObservation& obs, int action) const {
    const bool paper = options_.reward == RewardKind::paper;
    if (action == obs.stop_action()) {
      const double bonus = paper ? 3.0 : 2.0;
      return obs.distance_to_goal < options_.success_distance ? bonus : -bonus;
    }
    const auto& paths = scans_.paths(obs.scan->name());
    const double after =
        paths.distance((*obs.candidates)[action].viewpoint, obs.scan->index(obs.episode->goal()));
    const double change = obs.distance_to_goal - after;
    if (paper) return change;
    return change > 0 ? 1.0 : change < 0 ? -1.0 : 0.0;
  }

  const graph::ScanSet& scans_;
  const TrainOptions& options_;
};

}  // namespace

void check_observations(const graph::ScanSet& scans, const planners::ObservationSource& observations,
                        std::span<const graph::Episode> episodes, const std::string& source) {
  for (const auto& e : episodes) {
    if (!scans.contains(e.scan)) throw Error(source, e.instr_id, "unknown scan " + e.scan);
    const auto& scan = scans.scan(e.scan);
    const auto start = scan.find(e.start());
    if (!start) throw Error(source, e.instr_id, "unknown viewpoint " + e.start());
    if (!observations.has(scan, *start))
      throw Error(source, e.instr_id,
                  "no observations for scan " + e.scan + " (viewpoint " + e.start() + ")");
  }
}

std::string TrainOptions::to_json() const {
  avln::detail::JsonWriter w;
  w.raw("{").key("batch").num(batch).raw(",").key("seed").num(seed).raw(",");
  w.key("feedback").str(name(feedback)).raw(",").key("ml_weight").num(ml_weight).raw(",");
  w.key("reward").str(name(reward)).raw(",").key("learning_rate").num(learning_rate).raw(",");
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
  auto number = [&](const char* key) {
    return avln::detail::number<Error>(field(key), source, std::string("options ") + key);
  };
  auto integer = [&](const char* key) {
    return avln::detail::integer<Error>(field(key), source, std::string("options ") + key);
  };
  auto text = [&](const char* key) {
    return avln::detail::string<Error>(field(key), source, std::string("options ") + key);
  };
  TrainOptions o;
  o.batch = static_cast<int>(integer("batch"));
  o.seed = static_cast<std::uint64_t>(integer("seed"));
  const auto feedback = text("feedback");
  if (feedback == "teacher")
    o.feedback = Feedback::teacher;
  else if (feedback == "sample")
    o.feedback = Feedback::sample;
  else if (feedback == "mix")
    o.feedback = Feedback::mix;
  else
    throw Error(source, "options feedback", "unknown feedback '" + feedback + "'");
  o.ml_weight = number("ml_weight");
  const auto reward = text("reward");
  if (reward == "paper")
    o.reward = RewardKind::paper;
  else if (reward == "envdrop")
    o.reward = RewardKind::envdrop;
  else
    throw Error(source, "options reward", "unknown reward '" + reward + "'");
  o.learning_rate = number("learning_rate");
  o.gradient_clip = number("gradient_clip");
  o.gamma = number("gamma");
  o.entropy_weight = number("entropy_weight");
  o.success_distance = number("success_distance");
  o.max_steps = static_cast<int>(integer("max_steps"));
  return o;
}

struct FollowerTrainer::State {
  Follower* follower;
  const graph::ScanSet* scans;
  const planners::ObservationSource* observations;
  std::vector<graph::Episode> train;
  TrainOptions options;
  std::unique_ptr<torch::optim::Adam> adam;
  std::mt19937_64 data_rng;
  std::vector<std::int64_t> order;  // shuffled episode indices of the current pass
  std::size_t position = 0;
  long long iteration = 0;

  std::vector<graph::Episode> next_batch() {
    std::vector<graph::Episode> batch;
    while (batch.size() < static_cast<std::size_t>(options.batch)) {
      if (position == order.size()) {  // new pass: Fisher-Yates with our own bounded draw
        order.resize(train.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::int64_t>(i);
        for (std::size_t i = order.size(); i > 1; --i)
          std::swap(order[i - 1], order[planners::uniform_below(data_rng, i)]);
        position = 0;
      }
      batch.push_back(train[static_cast<std::size_t>(order[position++])]);
    }
    return batch;
  }

  // Runs a recorded rollout; returns what the visitor saw, the follower's records stay in impl.records.
  std::vector<StepData> rollout(std::span<const graph::Episode> batch, planners::Choice choice,
                                std::uint64_t seed) {
    auto& impl = follower->impl();
    impl.recording = true;
    RolloutRecorder recorder(*scans, options);
    planners::Navigator nav(*scans, *follower,
                            {.choice = choice, .max_steps = options.max_steps, .seed = seed}, observations);
    try {
      nav.run(batch, &recorder);
    } catch (...) {
      impl.recording = false;
      throw;
    }
    impl.recording = false;
    return std::move(recorder.steps);
  }

  torch::Tensor imitation(const std::vector<StepData>& steps, std::size_t batch_size) {
    auto& records = follower->impl().records;
    torch::Tensor loss = torch::zeros({});
    for (std::size_t t = 0; t < steps.size(); ++t) {
      const auto target =
          torch::tensor(std::vector<std::int64_t>(steps[t].teachers.begin(), steps[t].teachers.end()));
      loss = loss + torch::nn::functional::cross_entropy(
                        records[t].logits, target,
                        torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kSum));
    }
    return loss / static_cast<double>(batch_size);
  }

  torch::Tensor a2c(const std::vector<StepData>& steps, std::size_t batch_size) {
    auto& impl = follower->impl();
    auto& records = impl.records;
    // Discounted returns per slot, backwards; an episode cut by the step limit bootstraps with 0.
    std::vector<std::vector<double>> returns(steps.size());
    std::vector<double> running(batch_size, 0.0);
    for (std::size_t t = steps.size(); t-- > 0;) {
      const auto slots = records[t].slots.accessor<std::int64_t, 1>();
      returns[t].resize(steps[t].rewards.size());
      for (std::size_t j = 0; j < steps[t].rewards.size(); ++j) {
        auto& r = running[static_cast<std::size_t>(slots[static_cast<std::int64_t>(j)])];
        r = steps[t].rewards[j] + options.gamma * r;
        returns[t][j] = r;
      }
    }
    torch::Tensor loss = torch::zeros({});
    double total = 0;
    for (std::size_t t = 0; t < steps.size(); ++t) {
      const auto& rec = records[t];
      const auto log_probs = torch::log_softmax(rec.logits, 1);
      const auto action =
          torch::tensor(std::vector<std::int64_t>(steps[t].actions.begin(), steps[t].actions.end()));
      const auto chosen = log_probs.gather(1, action.unsqueeze(1)).squeeze(1);
      const auto finite = log_probs.masked_fill(torch::isinf(log_probs), 0.0);
      const auto entropy = -(finite.exp() * finite).sum(1);
      const auto value = impl.value(rec.h);
      const auto ret = torch::tensor(returns[t], torch::kFloat);
      const auto advantage = (ret - value).detach();
      loss = loss + (-chosen * advantage).sum() + 0.5 * (ret - value).pow(2).sum() -
             options.entropy_weight * entropy.sum();
      total += static_cast<double>(steps[t].actions.size());
    }
    return loss / std::max(total, 1.0);
  }
};

FollowerTrainer::FollowerTrainer(Follower& follower, const graph::ScanSet& scans,
                                 const planners::ObservationSource& observations,
                                 std::vector<graph::Episode> train, TrainOptions options)
    : state_(std::make_unique<State>()) {
  if (train.empty()) throw Error("", "training set", "has no episodes");
  for (const auto& e : train)
    if (!e.has_goal()) throw Error(e.instr_id, "goal", "training needs episodes with goals");
  if (options.batch < 1) throw Error("", "batch", "must be positive");
  check_observations(scans, observations, train, "training set");
  if (observations.feature_size() != follower.config().feature_size)
    throw Error("", "observations",
                "feature size " + std::to_string(observations.feature_size()) +
                    " differs from the follower's " + std::to_string(follower.config().feature_size));
  auto& s = *state_;
  s.follower = &follower;
  s.scans = &scans;
  s.observations = &observations;
  s.train = std::move(train);
  s.options = options;
  s.data_rng.seed(options.seed);
  s.adam = std::make_unique<torch::optim::Adam>(follower.impl().net->parameters(),
                                                torch::optim::AdamOptions(options.learning_rate));
  torch::manual_seed(options.seed);
}

FollowerTrainer::~FollowerTrainer() = default;
long long FollowerTrainer::iteration() const noexcept { return state_->iteration; }
const TrainOptions& FollowerTrainer::options() const noexcept { return state_->options; }
Follower& FollowerTrainer::follower() noexcept { return *state_->follower; }
const graph::ScanSet& FollowerTrainer::scans() const noexcept { return *state_->scans; }
const planners::ObservationSource& FollowerTrainer::observations() const noexcept {
  return *state_->observations;
}

IterationLosses FollowerTrainer::step() {
  auto& s = *state_;
  auto& impl = s.follower->impl();
  const auto batch = s.next_batch();
  s.follower->set_training(true);
  IterationLosses out;
  torch::Tensor loss = torch::zeros({});
  if (s.options.feedback != Feedback::sample) {
    const auto steps = s.rollout(batch, planners::Choice::teacher, 0);
    const auto il = s.imitation(steps, batch.size());
    out.imitation = il.item<double>();
    loss = loss + il * (s.options.feedback == Feedback::teacher ? 1.0 : s.options.ml_weight);
  }
  if (s.options.feedback != Feedback::teacher) {
    const std::uint64_t seed =
        s.options.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(s.iteration);
    const auto steps = s.rollout(batch, planners::Choice::sample, seed);
    const auto rl = s.a2c(steps, batch.size());
    out.a2c = rl.item<double>();
    loss = loss + rl;
  }
  s.adam->zero_grad();
  loss.backward();
  for (auto* module : std::initializer_list<torch::nn::Module*>{
           impl.net->encoder.get(), impl.net->decoder.get(), impl.net->critic.get()})
    torch::nn::utils::clip_grad_norm_(module->parameters(), s.options.gradient_clip);
  s.adam->step();
  impl.records.clear();
  s.follower->set_training(false);
  out.total = loss.item<double>();
  ++s.iteration;
  return out;
}

double FollowerTrainer::imitation_loss(std::span<const graph::Episode> episodes) {
  auto& s = *state_;
  const bool was_training = s.follower->training();
  s.follower->set_training(false);
  const torch::NoGradGuard no_grad;
  const auto steps = s.rollout(episodes, planners::Choice::teacher, 0);
  const double loss = s.imitation(steps, episodes.size()).item<double>();
  s.follower->impl().records.clear();
  s.follower->set_training(was_training);
  return loss;
}

void FollowerTrainer::save_checkpoint(const std::filesystem::path& file) const {
  const auto& s = *state_;
  torch::serialize::OutputArchive archive;
  detail::write_follower(archive, s.follower->impl());
  torch::serialize::OutputArchive optimizer;
  s.adam->save(optimizer);
  archive.write("trainer/optimizer", optimizer);
  archive.write("trainer/options", c10::IValue(s.options.to_json()));
  archive.write("trainer/iteration", c10::IValue(static_cast<std::int64_t>(s.iteration)));
  std::ostringstream rng;
  rng << s.data_rng;
  archive.write("trainer/data_rng", c10::IValue(rng.str()));
  archive.write("trainer/order", torch::tensor(s.order, torch::kLong));
  archive.write("trainer/position", c10::IValue(static_cast<std::int64_t>(s.position)));
  auto generator = at::detail::getDefaultCPUGenerator();
  {
    std::lock_guard<std::mutex> lock(generator.mutex());
    archive.write("trainer/torch_rng", generator.get_state());
  }
  graph::write_text_file_atomic(file, detail::archive_bytes(archive));
}

void FollowerTrainer::load_checkpoint(const std::filesystem::path& file) {
  auto& s = *state_;
  const std::string path = file.string();
  torch::serialize::InputArchive archive;
  detail::read_archive(archive, graph::read_text_file(file), path);
  const auto stored = detail::read_follower_config(archive, path);
  const auto& mine = s.follower->config();
  if (stored.vocabulary != mine.vocabulary)
    throw Error(path, "vocabulary",
                "the checkpoint's vocabulary (" + std::to_string(stored.vocabulary.size()) +
                    " tokens) differs from this run's (" + std::to_string(mine.vocabulary.size()) +
                    " tokens)");
  if (stored.to_json() != mine.to_json())
    throw Error(
        path, "follower config",
        "the checkpoint holds a model of another size: " + stored.to_json() + " vs " + mine.to_json());
  if (stored.observations != mine.observations)
    throw Error(path, "observations",
                "the checkpoint was trained on other observations: " + stored.observations);
  const auto options = TrainOptions::from_json(detail::read_string(archive, "trainer/options", path), path);
  if (!(options == s.options))
    throw Error(path, "training options",
                "the checkpoint was trained with " + options.to_json() + ", not " + s.options.to_json());
  detail::read_parameters(archive, s.follower->impl().net, path);
  try {
    torch::serialize::InputArchive optimizer;
    archive.read("trainer/optimizer", optimizer);
    s.adam->load(optimizer);
    c10::IValue value;
    archive.read("trainer/iteration", value);
    s.iteration = value.toInt();
    archive.read("trainer/position", value);
    s.position = static_cast<std::size_t>(value.toInt());
    std::istringstream rng(detail::read_string(archive, "trainer/data_rng", path));
    rng >> s.data_rng;
    torch::Tensor order, generator_state;
    archive.read("trainer/order", order);
    s.order.assign(order.data_ptr<std::int64_t>(), order.data_ptr<std::int64_t>() + order.numel());
    archive.read("trainer/torch_rng", generator_state);
    auto generator = at::detail::getDefaultCPUGenerator();
    std::lock_guard<std::mutex> lock(generator.mutex());
    generator.set_state(generator_state);
  } catch (const c10::Error& e) {
    throw Error(path, "trainer state", std::string("unreadable: ") + e.what_without_backtrace());
  }
  if (s.position > s.order.size()) throw Error(path, "trainer/position", "beyond the stored data order");
  for (auto i : s.order)
    if (i < 0 || static_cast<std::size_t>(i) >= s.train.size())
      throw Error(path, "trainer/order", "refers to episodes this training set does not have");
}

}  // namespace avln::policy
