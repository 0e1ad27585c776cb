// ActiveTrainer: rollouts through planners::ActiveNavigator with the agent's recorder attached, the
// navigation and exploration losses, the optimizer step, resumable checkpoints.
#include <avln/detail/json.hpp>
#include <avln/planners/active_navigator.hpp>
#include <avln/policy/active_trainer.hpp>
#include <avln/policy/error.hpp>
#include <limits>

#include "active_internal.hpp"
#include "adam_state.hpp"
#include "checkpoint.hpp"
#include "data_parallel.hpp"
#include "losses.hpp"
#include "training_mode_scope.hpp"
#include "training_progress.hpp"

namespace avln::policy {
namespace {

constexpr const char* kKind = "active";

// One exploration decision: a row of a where() or explore() record, its action and reward.
struct Decision {
  bool where = false;
  std::size_t call = 0, row = 0;
  int action = 0;
  double reward = 0;
};

// What a rollout collects besides the agent's tensors: the navigation targets (as the follower's),
// the imitation targets of every where() and explore() row (-1: none), and the exploration decisions
// grouped by direction with their rewards (docs/agent.md 5.4).
class ActiveTargets final : public planners::ActiveNavigatorVisitor {
 public:
  ActiveTargets(const graph::ScanSet& scans, const ActiveTrainOptions& options)
      : navigation(scans, options.navigation), scans_(scans), options_(options) {}

  detail::RolloutTargets navigation;
  std::vector<std::vector<int>> where_teachers, explore_teachers;
  std::vector<std::vector<Decision>> directions;  // each ends with its last decision

  void on_step(int step, std::span<const planners::StepObservation> observations,
               std::span<const planners::Logits> logits, std::span<const int> actions) override {
    navigation.on_step(step, observations, logits, actions);
  }

  void on_where(std::span<const planners::DirectionQuery> queries, std::span<const planners::Logits>,
                std::span<const int> choices) override {
    const std::size_t call = where_teachers.size();
    auto& teachers = where_teachers.emplace_back();
    for (std::size_t j = 0; j < queries.size(); ++j) {
      const auto& q = queries[j];
      const auto& obs = *q.navigation;
      auto& slot = slot_state(obs.slot);
      if (q.round == 0) {  // the navigation rewards of this step, and its action before exploration
        slot.rewards.clear();
        slot.distances.clear();
        for (int a = 0; a <= obs.stop_action(); ++a) {
          slot.rewards.push_back(detail::navigation_reward(scans_, options_.navigation, obs, a));
          slot.distances.push_back(detail::distance_after(scans_, obs, a));
        }
        slot.stop = obs.stop_action();
        slot.before = planners::argmax_action(*q.navigation_logits);
      }
      teachers.push_back(q.teacher_action);
      slot.open = {{true, call, j, choices[j], 0.0}};
      if (choices[j] == obs.stop_action()) directions.push_back(std::move(slot.open));  // return 0
    }
  }

  void on_explore(std::span<const planners::ExplorationQuery> queries, std::span<const planners::Logits>,
                  std::span<const int> choices) override {
    const std::size_t call = explore_teachers.size();
    auto& teachers = explore_teachers.emplace_back();
    const bool every = options_.exploration_imitation == ExplorationImitation::every_step;
    for (std::size_t j = 0; j < queries.size(); ++j) {
      const auto& q = queries[j];
      teachers.push_back(every || q.on_teacher_path ? q.observation.teacher_action : -1);
      if (!q.last && choices[j] >= 0)
        slot_state(q.observation.slot).open.push_back({false, call, j, choices[j], 0.0});
    }
  }

  void on_fold(std::span<const planners::DirectionEnd> ends, std::span<const planners::Logits>,
               std::span<const planners::Logits> after) override {
    for (std::size_t j = 0; j < ends.size(); ++j) {
      auto& slot = slot_state(ends[j].slot);
      const int best = planners::argmax_action(after[j]);
      const double beta = options_.exploration_step_reward;
      const auto steps = static_cast<std::size_t>(ends[j].steps);
      if (options_.exploration_reward == ExplorationReward::paper) {
        const double gain = slot.rewards.at(static_cast<std::size_t>(best)) -
                            slot.rewards.at(static_cast<std::size_t>(slot.before));
        for (std::size_t i = 0; i < slot.open.size(); ++i)
          slot.open[i].reward = i < steps ? gain / static_cast<double>(steps) + beta : 0.0;
      } else {
        const double before = slot.distances.at(static_cast<std::size_t>(slot.before));
        const double now = slot.distances.at(static_cast<std::size_t>(best));
        const double radius = options_.navigation.success_distance;
        double round = (before > now ? 1.0 : 0.0) - (before < now ? 1.0 : 0.0) + beta;
        if (best == slot.stop) round += 3.0 * ((now < radius ? 1.0 : 0.0) - (now > radius ? 1.0 : 0.0));
        for (auto& d : slot.open) d.reward = round;
      }
      directions.push_back(std::move(slot.open));
      slot.open.clear();
    }
  }

 private:
  struct Slot {
    std::vector<double> rewards;    // r^nv of each action at this navigation step
    std::vector<double> distances;  // the goal distance after each action
    int before = 0;                 // the argmax action before the step's exploration
    int stop = 0;
    std::vector<Decision> open;  // the decisions of the direction in progress
  };
  Slot& slot_state(std::size_t slot) {
    if (slot >= slots_.size()) slots_.resize(slot + 1);
    return slots_[slot];
  }
  const graph::ScanSet& scans_;
  const ActiveTrainOptions& options_;
  std::vector<Slot> slots_;
};

void check_calls(std::size_t records, std::size_t targets, const std::string& what) {
  if (records != targets)
    throw Error("", "rollout",
                std::to_string(records) + " recorded " + what + " calls for " + std::to_string(targets) +
                    " navigator calls");
}

// The navigation records as the follower's StepRecords (rows padded with -infinity).
std::vector<detail::StepRecord> navigation_records(const detail::ActiveRecorder& recorder) {
  std::vector<detail::StepRecord> out;
  for (const auto& r : recorder.navigation) {
    std::int64_t width = 0;
    for (const auto& l : r.logits) width = std::max(width, l.size(0));
    std::vector<torch::Tensor> rows;
    for (const auto& l : r.logits)
      rows.push_back(
          torch::constant_pad_nd(l, {0, width - l.size(0)}, -std::numeric_limits<float>::infinity()));
    std::vector<std::int64_t> slots(r.slots.begin(), r.slots.end());
    out.push_back({torch::tensor(slots, torch::kLong), torch::stack(rows), r.h});
  }
  return out;
}

// Sum of CE(logits row, target) over the rows with a target.
torch::Tensor cross_entropy_rows(const torch::Tensor& logits, const std::vector<int>& targets) {
  std::vector<std::int64_t> rows, labels;
  for (std::size_t j = 0; j < targets.size(); ++j)
    if (targets[j] >= 0) {
      rows.push_back(static_cast<std::int64_t>(j));
      labels.push_back(targets[j]);
    }
  if (rows.empty()) return torch::zeros({});
  return torch::nn::functional::cross_entropy(
      logits.index_select(0, torch::tensor(rows, torch::kLong)), torch::tensor(labels, torch::kLong),
      torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kSum));
}

// The exploration imitation loss: where() and explore() cross-entropies, summed, per episode.
torch::Tensor exploration_imitation(const detail::ActiveRecorder& recorder, const ActiveTargets& targets,
                                    std::size_t batch_size) {
  check_calls(recorder.where.size(), targets.where_teachers.size(), "where()");
  check_calls(recorder.explore.size(), targets.explore_teachers.size(), "explore()");
  torch::Tensor loss = torch::zeros({});
  for (std::size_t c = 0; c < recorder.where.size(); ++c)
    loss = loss + cross_entropy_rows(recorder.where[c].logits, targets.where_teachers[c]);
  for (std::size_t c = 0; c < recorder.explore.size(); ++c)
    loss = loss + cross_entropy_rows(recorder.explore[c].logits, targets.explore_teachers[c]);
  return loss / static_cast<double>(batch_size);
}

// The exploration A2C loss over every decision of the rollout, per decision (active_trainer.hpp).
torch::Tensor exploration_a2c(const detail::ActiveRecorder& recorder, const ActiveTargets& targets,
                              detail::ExplorerNet& net, double gamma, double entropy_weight) {
  check_calls(recorder.where.size(), targets.where_teachers.size(), "where()");
  check_calls(recorder.explore.size(), targets.explore_teachers.size(), "explore()");
  // Returns per decision (they do not depend on the network), grouped by record.
  struct Rows {
    std::vector<std::int64_t> rows, actions;
    std::vector<double> returns;
  };
  std::vector<Rows> where(recorder.where.size()), explore(recorder.explore.size());
  std::size_t count = 0;
  for (const auto& direction : targets.directions) {
    double r = 0;
    for (std::size_t i = direction.size(); i-- > 0;) {
      const auto& d = direction[i];
      r = d.reward + gamma * r;
      auto& group = (d.where ? where : explore).at(d.call);
      group.rows.push_back(static_cast<std::int64_t>(d.row));
      group.actions.push_back(d.action);
      group.returns.push_back(r);
      ++count;
    }
  }
  torch::Tensor loss = torch::zeros({});
  auto add = [&](const torch::Tensor& logits, const torch::Tensor& h, const Rows& g) {
    if (g.rows.empty()) return;
    const auto rows = torch::tensor(g.rows, torch::kLong);
    const auto log_probs = torch::log_softmax(logits.index_select(0, rows), 1);
    const auto chosen = log_probs.gather(1, torch::tensor(g.actions, torch::kLong).unsqueeze(1)).squeeze(1);
    const auto finite = log_probs.masked_fill(torch::isinf(log_probs), 0.0);
    const auto entropy = -(finite.exp() * finite).sum(1);
    const auto v = net->value(h.index_select(0, rows));
    const auto ret = torch::tensor(g.returns, torch::kFloat);
    const auto advantage = (ret - v).detach();
    loss = loss + (-chosen * advantage).sum() + 0.5 * (ret - v).pow(2).sum() - entropy_weight * entropy.sum();
  };
  for (std::size_t c = 0; c < where.size(); ++c) add(recorder.where[c].logits, recorder.where[c].h, where[c]);
  for (std::size_t c = 0; c < explore.size(); ++c)
    add(recorder.explore[c].logits, recorder.explore[c].h, explore[c]);
  return loss / static_cast<double>(std::max<std::size_t>(count, 1));
}

// The options of a rollout: the navigation chosen by `navigation`, the gate and the exploration steps by
// `exploration`.
planners::ActiveOptions rollout_options(const ActiveTrainOptions& o, planners::Choice navigation,
                                        planners::Choice exploration, std::uint64_t seed) {
  planners::ActiveOptions a;
  a.navigation = {.choice = navigation, .max_steps = o.navigation.max_steps, .seed = seed};
  a.gate = planners::ExplorationGate::learned;
  a.exploration_choice = exploration;
  a.max_exploration_steps = o.max_exploration_steps;
  a.exploration_seed = seed ^ 0xD1B54A32D192ED03ull;
  return a;
}

}  // namespace

std::string ActiveTrainOptions::to_json() const {
  avln::detail::JsonWriter w;
  w.raw("{").key("navigation").raw(navigation.to_json()).raw(",");
  w.key("max_exploration_steps").num(max_exploration_steps).raw(",");
  w.key("exploration_imitation").str(enum_name(exploration_imitation)).raw(",");
  w.key("exploration_reward").str(enum_name(exploration_reward)).raw(",");
  w.key("imitation_exploration").str(enum_name(imitation_exploration)).raw(",");
  w.key("exploration_step_reward").num(exploration_step_reward).raw("}");
  return w.take();
}

ActiveTrainOptions ActiveTrainOptions::from_json(const std::string& json, const std::string& source) {
  simdjson::dom::parser parser;
  const auto obj =
      avln::detail::object<Error>(avln::detail::parse_json<Error>(parser, json, source), source, "options");
  auto field = [&](const char* key) { return avln::detail::field<Error>(obj, key, source, "options"); };
  auto item = [](const char* key) { return std::string("options ") + key; };
  ActiveTrainOptions o;
  const auto navigation = avln::detail::object<Error>(field("navigation"), source, item("navigation"));
  o.navigation = TrainOptions::from_json(std::string(simdjson::to_string(navigation)), source);
  o.max_exploration_steps = static_cast<int>(
      avln::detail::integer<Error>(field("max_exploration_steps"), source, item("max_exploration_steps")));
  auto choice = [&]<class E>(const char* key, E) {
    const auto name = avln::detail::string<Error>(field(key), source, item(key));
    const auto value = parse_enum<E>(name);
    if (!value) throw Error(source, item(key), "unknown '" + name + "' (expected " + enum_choices<E>() + ")");
    return *value;
  };
  o.exploration_imitation = choice("exploration_imitation", ExplorationImitation{});
  o.exploration_reward = choice("exploration_reward", ExplorationReward{});
  o.imitation_exploration = choice("imitation_exploration", planners::Choice{});
  o.exploration_step_reward =
      avln::detail::number<Error>(field("exploration_step_reward"), source, item("exploration_step_reward"));
  return o;
}

std::vector<graph::EpisodeResult> run_active(ActiveAgent& agent, const graph::ScanSet& scans,
                                             const planners::ObservationSource& observations,
                                             std::span<const graph::Episode> episodes, std::size_t batch,
                                             int max_steps, int max_exploration_steps) {
  const detail::TrainingModeScope evaluation(agent, false);
  planners::ActiveOptions options;
  options.navigation = {.choice = planners::Choice::argmax, .max_steps = max_steps};
  options.max_exploration_steps = max_exploration_steps;
  planners::ActiveNavigator nav(scans, agent, agent, options, &observations);
  std::vector<graph::EpisodeResult> out;
  for (auto& e : nav.run_all(episodes, batch)) out.push_back(std::move(e.result));
  return out;
}

struct ActiveTrainer::State {
  ActiveAgent* agent;
  const graph::ScanSet* scans;
  const planners::ObservationSource* observations;
  std::vector<graph::Episode> train;
  ActiveTrainOptions options;
  Augmentation augment;
  std::unique_ptr<torch::optim::Adam> adam;
  detail::TrainingProgress progress;
  detail::ActiveRecorder recorder;

  State(ActiveAgent& a, const graph::ScanSet& sc, const planners::ObservationSource& o,
        std::vector<graph::Episode> t, ActiveTrainOptions opt, Augmentation aug)
      : agent(&a),
        scans(&sc),
        observations(&o),
        train(std::move(t)),
        options(opt),
        augment(std::move(aug)),
        progress(detail::augmented_progress(opt.navigation.seed, augment)) {
    auto parameters = detail::FollowerAccess::net(detail::ActiveAccess::follower(a))->parameters();
    for (const auto& p : detail::ActiveAccess::explorer(a)->parameters()) parameters.push_back(p);
    adam = std::make_unique<torch::optim::Adam>(parameters,
                                                torch::optim::AdamOptions(opt.navigation.learning_rate));
  }

  // One rollout; the agent's tensors land in `recorder` (attached by the caller's scope).
  ActiveTargets rollout(std::span<const graph::Episode> batch, planners::Choice navigation,
                        planners::Choice exploration, std::uint64_t seed) {
    ActiveTargets targets(*scans, options);
    planners::ActiveNavigator nav(*scans, *agent, *agent,
                                  rollout_options(options, navigation, exploration, seed), observations);
    nav.run(batch, &targets);
    return targets;
  }

  // The teacher rollout's navigation and exploration imitation losses.
  // The teacher rollout's navigation and exploration imitation losses (exploration sampled with `seed`
  // under ActiveTrainOptions::imitation_exploration = sample).
  std::pair<torch::Tensor, torch::Tensor> imitation(std::span<const graph::Episode> batch,
                                                    std::uint64_t seed) {
    const auto targets = rollout(batch, planners::Choice::teacher, options.imitation_exploration, seed);
    return {detail::imitation_loss(navigation_records(recorder), targets.navigation.steps, batch.size()),
            exploration_imitation(recorder, targets, batch.size())};
  }
};

ActiveTrainer::ActiveTrainer(ActiveAgent& agent, const graph::ScanSet& scans,
                             const planners::ObservationSource& observations,
                             std::vector<graph::Episode> train, ActiveTrainOptions options,
                             Augmentation augment) {
  if (train.empty()) throw Error("", "training set", "has no episodes");
  for (const auto* set : {&train, &augment.episodes})
    for (const auto& e : *set)
      if (!e.has_goal())
        throw Error(set == &train ? "training set" : "augmentation set", "instr_id " + e.instr_id,
                    "training needs episodes with goals");
  if (options.navigation.batch < 1) throw Error("", "batch", "must be positive");
  if (options.max_exploration_steps < 1) throw Error("", "max exploration steps", "must be at least 1");
  if (augment.speaker.speaker)
    throw Error("", "augmentation set", "on-the-fly back-translation is implemented for the follower only");
  check_observations(scans, observations, train, "training set");
  check_observations(scans, observations, augment.episodes, "augmentation set");
  if (observations.feature_size() != agent.follower_config().feature_size)
    throw Error("", "observations",
                "feature size " + std::to_string(observations.feature_size()) + " differs from the agent's " +
                    std::to_string(agent.follower_config().feature_size));
  state_ = std::make_unique<State>(agent, scans, observations, std::move(train), options, std::move(augment));
}

ActiveTrainer::~ActiveTrainer() = default;
long long ActiveTrainer::iteration() const noexcept { return state_->progress.iteration; }
const ActiveTrainOptions& ActiveTrainer::options() const noexcept { return state_->options; }
ActiveAgent& ActiveTrainer::agent() noexcept { return *state_->agent; }

IterationLosses ActiveTrainer::step() {
  auto& s = *state_;
  const auto& nav_options = s.options.navigation;
  auto& follower = detail::FollowerAccess::net(detail::ActiveAccess::follower(*s.agent));
  auto& explorer = detail::ActiveAccess::explorer(*s.agent);
  const auto saved = s.progress;
  try {
    detail::RankStep rank(process_group(), nav_options.seed, s.progress.iteration);
    const auto next = detail::next_iteration_batch(s.progress, s.train, s.augment, nav_options.batch,
                                                   nav_options.ml_weight);
    const auto batch = rank.shard(next.episodes);
    const double ml_weight = next.ml_weight;
    const detail::GeneratorStreamScope stream(rank.dropout_stream(s.progress.dropout_rng));
    IterationLosses out;
    torch::Tensor loss = torch::zeros({});
    if (nav_options.feedback != Feedback::sample) {
      const detail::ActiveRecordingScope recording(*s.agent, s.recorder, true);
      const auto [navigation, exploration] = s.imitation(
          batch, rank.sampling_seed(~detail::sampling_seed(nav_options.seed, s.progress.iteration)));
      out.imitation = navigation.item<double>();
      out.exploration_imitation = exploration.item<double>();
      loss =
          loss + (navigation + exploration) * (nav_options.feedback == Feedback::teacher ? 1.0 : ml_weight);
    }
    if (nav_options.feedback != Feedback::teacher) {
      const detail::ActiveRecordingScope recording(*s.agent, s.recorder, true);
      const auto targets =
          s.rollout(batch, planners::Choice::sample, planners::Choice::sample,
                    rank.sampling_seed(detail::sampling_seed(nav_options.seed, s.progress.iteration)));
      const auto navigation = detail::a2c_loss(
          navigation_records(s.recorder), targets.navigation.steps, batch.size(),
          [&follower](const torch::Tensor& h) { return follower->value(h); }, nav_options.gamma,
          nav_options.entropy_weight);
      const auto exploration =
          exploration_a2c(s.recorder, targets, explorer, nav_options.gamma, nav_options.entropy_weight);
      out.a2c = navigation.item<double>();
      out.exploration_a2c = exploration.item<double>();
      loss = loss + navigation + exploration;
    }
    s.adam->zero_grad();
    loss.backward();
    out.total = loss.item<double>();
    rank.average(*s.adam, static_cast<double>(batch.size()), out);
    for (auto* module : std::initializer_list<torch::nn::Module*>{
             follower->encoder.get(), follower->decoder.get(), follower->critic.get(), explorer.get()})
      torch::nn::utils::clip_grad_norm_(module->parameters(), nav_options.gradient_clip);
    s.adam->step();
    ++s.progress.iteration;
    return out;
  } catch (...) {
    s.progress = saved;
    throw;
  }
}

double ActiveTrainer::imitation_loss(std::span<const graph::Episode> episodes) {
  auto& s = *state_;
  s.recorder.keep_graph = false;
  struct KeepGraph {
    detail::ActiveRecorder& recorder;
    ~KeepGraph() { recorder.keep_graph = true; }
  } restore{s.recorder};
  const detail::ActiveRecordingScope recording(*s.agent, s.recorder, false);
  const auto [navigation, exploration] = s.imitation(episodes, 0);
  return navigation.item<double>() + exploration.item<double>();
}

void ActiveTrainer::save_checkpoint(const std::filesystem::path& file) const {
  const auto& s = *state_;
  detail::CheckpointWriter w(kKind, s.agent->follower_config().observations);
  detail::write_active(w, *s.agent);
  detail::write_adam_state(w, *s.adam);
  w.string("trainer/options", s.options.to_json());
  detail::write_augmentation(w, s.augment);
  s.progress.write(w);
  w.save(file);
}

void ActiveTrainer::load_checkpoint(const std::filesystem::path& file) {
  auto& s = *state_;
  detail::CheckpointReader r(file, kKind);
  const std::string& path = r.file();
  detail::check_same_follower(path, detail::read_follower_config(r), s.agent->follower_config());
  const auto explorer = detail::read_explorer_config(r);
  if (!(explorer == s.agent->explorer_config()))
    throw Error(path, "explorer config",
                "the checkpoint holds another explorer: " + explorer.to_json() + " vs " +
                    s.agent->explorer_config().to_json());
  const auto options = ActiveTrainOptions::from_json(r.string("trainer/options"), path);
  if (!(options == s.options))
    throw Error(path, "training options",
                "the checkpoint was trained with " + options.to_json() + ", not " + s.options.to_json());
  // Read everything before changing anything: a bad file leaves the trainer as it was.
  detail::check_augmentation(r, s.augment);
  auto progress = detail::TrainingProgress::read(r, s.train.size(), s.augment.episodes.size());
  const auto install_optimizer = detail::read_adam_state(r, *s.adam);
  r.modules({{"follower", detail::FollowerAccess::net(detail::ActiveAccess::follower(*s.agent)).ptr()},
             {"explorer", detail::ActiveAccess::explorer(*s.agent).ptr()}});
  install_optimizer();
  s.progress = std::move(progress);
}

void ActiveTrainer::save_model(const std::filesystem::path& file) const { state_->agent->save(file); }

std::vector<graph::EpisodeResult> ActiveTrainer::validate(std::span<const graph::Episode> episodes,
                                                          std::size_t batch) {
  auto& s = *state_;
  return run_active(*s.agent, *s.scans, *s.observations, episodes, batch, s.options.navigation.max_steps,
                    s.options.max_exploration_steps);
}

void check_curriculum(const std::vector<int>& lengths) {
  std::string list;
  for (const int s : lengths) {
    if (!list.empty()) list += ',';
    list += std::to_string(s);
  }
  if (lengths.empty()) throw Error("", "curriculum", "no exploration length");
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    if (lengths[i] < 1) throw Error("", "curriculum", list + ": exploration lengths must be at least 1");
    if (i > 0 && lengths[i] <= lengths[i - 1])
      throw Error("", "curriculum", list + ": lengths must increase");
  }
}

std::vector<RunSummary> run_curriculum(
    ActiveAgent& agent, const InstructionEncoder& encode, const graph::ScanSet& scans,
    const planners::ObservationSource& observations, const std::vector<graph::Episode>& train,
    ActiveTrainOptions options, const std::vector<int>& lengths, const std::vector<ValidationSet>& validation,
    const Validator& validator, const RunOptions& run, std::ostream& progress, const Augmentation& augment) {
  check_curriculum(lengths);
  std::vector<RunSummary> out;
  std::filesystem::path start;
  for (const int length : lengths) {
    RunOptions stage = run;
    stage.dir = run.dir / ("steps-" + std::to_string(length));
    stage.resume = run.resume && std::filesystem::exists(stage.dir / "run.json");
    avln::detail::JsonWriter identity;
    identity.raw("{").key("max_exploration_steps").num(length).raw(", ").key("start").str(start.string());
    identity.raw(", ").key("run").raw(run.identity).raw("}\n");
    stage.identity = identity.take();
    // Ranks other than 0 have no folder: run_training hands them rank 0's state.
    if (!start.empty() && (!run.group || run.group->rank() == 0)) agent = ActiveAgent::load(start, encode);
    if (run.progress_style != graph::ProgressStyle::quiet)
      progress << "curriculum stage S=" << length << " in " << stage.dir.string() << ", from "
               << (start.empty() ? std::string("the given agent") : start.string()) << "\n";
    options.max_exploration_steps = length;
    ActiveTrainer trainer(agent, scans, observations, train, options, augment);
    out.push_back(run_training(trainer, validation, validator, stage, progress));
    // A stage that validated wrote best.pt (its first validation is a best); the rule, not the folder,
    // decides, so that every rank of a data-parallel run names the same start.
    start = stage.dir / (!validation.empty() && run.iterations > 0 ? "best.pt" : "checkpoint.pt");
  }
  return out;
}

}  // namespace avln::policy
