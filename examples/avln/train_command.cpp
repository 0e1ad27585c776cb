// `avln train follower`: trains the EnvDrop follower on R2R-format files over object-annotation
// observations, validating with the official evaluator; a run folder holds the checkpoints and log.
// `avln train active`: trains the active agent (docs/agent.md 3, 5) from a follower checkpoint over a
// curriculum of exploration lengths, one run folder per stage.
#include <avln/detail/json.hpp>
#include <avln/evaluation/evaluator.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/tokenizer.hpp>
#include <avln/policy/active_trainer.hpp>
#include <avln/policy/back_translation.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/instruction_encoder.hpp>
#include <avln/policy/observation_spec.hpp>
#include <avln/policy/trainer.hpp>
#include <avln/policy/training_run.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <set>

#include "commands.hpp"
#include "follower_jobs.hpp"
#include "learned_commands.hpp"
#include "thread_options.hpp"
#include "training_data.hpp"

static_assert(avln::cli::TrainCliOptions{}.lr == avln::policy::kDefaultLearningRate,
              "avln train follower --lr defaults to the library's learning rate");

namespace avln::cli {
namespace {

void json_list(detail::JsonWriter& w, const std::vector<std::string>& v) {
  w.raw("[");
  for (std::size_t i = 0; i < v.size(); ++i) (i ? w.raw(", ") : w).str(v[i]);
  w.raw("]");
}

std::string identity(const TrainCliOptions& o, const policy::FollowerConfig& c,
                     const policy::TrainOptions& t) {
  detail::JsonWriter w;
  w.raw("{").key("data").str(o.data).raw(", ").key("train");
  json_list(w, o.train);
  w.raw(", ").key("val");
  json_list(w, o.val);
  w.raw(", ").key("variant").str(o.variant).raw(", ").key("follower").raw(c.to_json()).raw(", ");
  if (!o.init.empty()) w.key("init").str(o.init).raw(", ");
  if (!o.augment.empty()) {
    w.key("augment");
    json_list(w, o.augment);
    w.raw(", ").key("augment_ml_weight").num(o.augment_ml_weight).raw(", ");
    if (!o.augment_speaker.empty()) w.key("augment_speaker").str(o.augment_speaker).raw(", ");
  }
  w.key("options").raw(t.to_json()).raw(", ").key("vocabulary_size").num(c.vocabulary.size()).raw("}\n");
  return w.take();
}

struct ActiveCliOptions {
  std::string follower, data;
  std::string init;  // an active agent's checkpoint to start from (fine-tuning, pre-exploration)
  std::vector<std::string> train, val;
  std::vector<std::string> augment;  // back-translated R2R files
  double augment_ml_weight = 0.6;
  std::string out;
  std::string curriculum = "1,2,3,4";
  long long iters = 2000;  // per stage
  int batch = 16;
  std::uint64_t seed = 1;
  bool resume = false, overwrite = false;
  std::string feedback = "mix";
  double ml_weight = 0.2;
  std::string reward = "paper";
  double lr = policy::kDefaultLearningRate;
  long long val_every = 200;
  int threads = 1;
  bool reproducible_threads = false;
  std::string explorer = "paper";
  int knowledge = -1;  // -1: the follower's hidden size
  std::string exploration_imitation = "teacher-path";
  std::string exploration_reward = "paper";
  std::string imitation_exploration = "sample";
  double step_reward = -0.1;
  std::size_t object_min_count = 5;
  int max_steps = 35;
  std::string variant = "auto";
  bool quiet = false;
  DataParallelCliOptions parallel;
};

// "1,2,3,4" as lengths; throws avln::Error naming --curriculum for an entry that is not an integer.
std::vector<int> parse_curriculum(const std::string& text) {
  std::vector<int> out;
  for (std::size_t b = 0; b <= text.size();) {
    const std::size_t e = std::min(text.find(',', b), text.size());
    const std::string item = text.substr(b, e - b);
    std::size_t used = 0;
    int value = 0;
    try {
      value = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = std::string::npos;
    }
    if (item.empty() || used != item.size())
      throw avln::Error("", "--curriculum", "'" + text + "': entry '" + item + "' is not an integer");
    out.push_back(value);
    b = e + 1;
  }
  try {
    policy::check_curriculum(out);
  } catch (const policy::Error& e) {
    throw avln::Error("", "--curriculum", e.what());
  }
  return out;
}

// Throws policy::Error naming `checkpoint` unless the follower's observations are those the data and
// the training scans give (the object vocabulary of --object-min-count).
void check_follower_observations(const policy::FollowerConfig& config, const std::string& checkpoint,
                                 const std::filesystem::path& data, const TrainingData& d,
                                 std::size_t object_min_count) {
  const auto from_data =
      policy::ObservationSpec::from_data(data / "BBox", d.scans, d.train_scans, object_min_count);
  if (from_data.vocabulary != config.observations.vocabulary)
    throw policy::Error(
        checkpoint, "observations",
        "the follower was trained on " + std::to_string(config.observations.vocabulary.size()) +
            " object words, --data and --train give " + std::to_string(from_data.vocabulary.size()) +
            " with --object-min-count " + std::to_string(object_min_count) + " (other observations)");
}

// The share of an augmentation file's words that the follower's vocabulary may lack: a speaker writes
// words of its own vocabulary, so more than this means a speaker trained on other data.
constexpr double kMaxUnknownAugmentWords = 0.02;

// Throws policy::Error naming the file unless nearly every word of each augmentation file is in
// `vocabulary`.
void check_augmentation_words(const graph::Vocabulary& vocabulary, const TrainingData& d,
                              const std::vector<std::string>& files) {
  for (std::size_t f = 0; f < d.augment_sets.size(); ++f) {
    std::size_t words = 0, unknown = 0;
    std::string example;
    for (const auto& e : d.augment_sets[f].episodes())
      for (const auto& token : graph::split_sentence(e.instruction)) {
        ++words;
        if (vocabulary.id(token) != graph::Vocabulary::kUnk) continue;
        ++unknown;
        if (example.empty()) example = token;
      }
    if (words > 0 && static_cast<double>(unknown) > kMaxUnknownAugmentWords * static_cast<double>(words))
      throw policy::Error(files[f], "--augment",
                          std::to_string(unknown) + " of its " + std::to_string(words) +
                              " words are not in the follower's vocabulary (e.g. '" + example +
                              "'): a speaker of another vocabulary?");
  }
}

// The speaker of `avln train follower --augment-speaker` with its observations over the run's scans
// (the follower's own when the specs agree).
struct AugmentSpeaker {
  policy::Speaker speaker;
  policy::BuiltObservations own;  // empty when the follower's observations serve
  const planners::ObservationSource* observations = nullptr;
};

AugmentSpeaker augment_speaker(policy::Speaker speaker, const std::string& file,
                               const policy::FollowerConfig& follower,
                               const policy::BuiltObservations& follower_observations,
                               const std::filesystem::path& data, const graph::ScanSet& scans) {
  policy::check_back_translation(speaker, follower, file);
  AugmentSpeaker out{std::move(speaker), {}, follower_observations.features.get()};
  if (!(out.speaker.config().observations == follower.observations)) {
    out.own = policy::build_observations(out.speaker.config().observations, data / "BBox", scans);
    out.observations = out.own.features.get();
  }
  if (out.observations->feature_size() != out.speaker.config().feature_size)
    throw policy::Error(file, "observations", "feature size differs from the checkpoint's");
  return out;
}

}  // namespace

void train_follower(const TrainCliOptions& o) {
  if (!o.augment_speaker.empty() && o.augment.empty())
    throw policy::Error("", "--augment-speaker", "needs --augment (the routes it writes instructions for)");
  if (launch_local_ranks(o.parallel)) return;
  const auto group = join_group(o.parallel);
  const bool quiet = o.quiet || !o.parallel.reports();
  configure_threads(o.threads, o.reproducible_threads);
  std::optional<policy::Speaker> speaker;
  if (!o.augment_speaker.empty()) speaker = policy::Speaker::load(o.augment_speaker);
  const std::filesystem::path data = o.data;
  TrainingData d(data, o.train, o.val, o.variant, o.augment);
  policy::FollowerConfig config;
  std::shared_ptr<const graph::Vocabulary> vocabulary;
  if (!o.init.empty()) {  // the sizes, vocabulary and observations of the given follower
    config = policy::Follower::load(o.init, {}).config();
    vocabulary = policy::follower_vocabulary(config, o.init);
    check_follower_observations(config, o.init, data, d, o.object_min_count);
  } else {
    std::vector<const graph::Dataset*> vocab_sources;
    for (const auto& set : d.train_sets) vocab_sources.push_back(&set);
    vocabulary =
        std::make_shared<const graph::Vocabulary>(graph::Vocabulary::build(vocab_sources, o.min_count));
    config.vocabulary = vocabulary->tokens();
    config.hidden = o.hidden;
    config.word_embedding = o.embedding;
    config.feature_dropout = o.feature_dropout;
    config.environment_dropout = o.environment_dropout;
    config.dropout = o.dropout;
    config.observations =
        policy::ObservationSpec::from_data(data / "BBox", d.scans, d.train_scans, o.object_min_count);
    config.observations.view_encoding = parse_enum<policy::ViewEncoding>(o.view_encoding).value();
    config.observations.graph_features = o.graph_features;
  }
  const auto observations = policy::build_observations(config.observations, data / "BBox", d.scans);
  config.feature_size = observations.features->feature_size();
  policy::TrainOptions t;
  t.batch = o.batch;
  t.seed = o.seed;
  t.feedback = parse_enum<policy::Feedback>(o.feedback).value();  // checked by the option
  t.ml_weight = o.ml_weight;
  t.reward = parse_enum<policy::RewardKind>(o.reward).value();
  t.learning_rate = o.lr;
  t.max_steps = o.max_steps;

  std::optional<AugmentSpeaker> on_the_fly;
  if (speaker)
    on_the_fly.emplace(
        augment_speaker(std::move(*speaker), o.augment_speaker, config, observations, data, d.scans));
  else
    check_augmentation_words(*vocabulary, d, o.augment);
  const auto encode = policy::vocabulary_encoder(vocabulary, config.max_instruction_length);
  policy::Follower follower =
      o.init.empty() ? policy::Follower(config, encode, o.seed) : policy::Follower::load(o.init, encode);
  const std::size_t train_count = d.train_episodes.size();
  if (!o.augment.empty() && d.augment_episodes.empty())
    throw policy::Error(o.augment.front(), "--augment", "no episodes in the augmentation files");
  policy::Augmentation augmentation{.episodes = d.augment_episodes, .ml_weight = o.augment_ml_weight};
  if (on_the_fly)
    augmentation.speaker = {.speaker = &on_the_fly->speaker, .observations = on_the_fly->observations};
  policy::FollowerTrainer trainer(follower, d.scans, *observations.features, d.train_episodes, t,
                                  std::move(augmentation));
  d.check_validation(*observations.features, o.val);
  if (!quiet)
    std::printf(
        "follower: %zu parameters, vocabulary %zu, features %d (%zu object words as %s + %d angle + %d "
        "graph), "
        "%zu training episodes%s%s, %d thread(s)\n",
        follower.parameter_count(), vocabulary->size(), config.feature_size, observations.objects->dim(),
        std::string(enum_name(config.observations.view_encoding)).c_str(), config.angle_size,
        config.observations.graph_size(), train_count,
        d.augment_episodes.empty()
            ? ""
            : (" (+ " + std::to_string(d.augment_episodes.size()) + " augmented)").c_str(),
        on_the_fly ? (", instructions written on the fly by " + o.augment_speaker).c_str() : "", o.threads);
  if (!quiet && group)
    std::printf("data-parallel: %d ranks share each batch of %d\n", group->size(), o.batch);
  const auto summary = policy::run_training(trainer, d.validation, d.validator(),
                                            {.dir = o.out,
                                             .iterations = o.iters,
                                             .validate_every = o.val_every,
                                             .resume = o.resume,
                                             .overwrite = o.overwrite,
                                             .identity = identity(o, config, t),
                                             .progress_style = graph::progress_style(stdout, quiet),
                                             .group = group.get()},
                                            std::cout);
  if (quiet) return;
  std::printf("done: %lld iterations in %.1f s; best %s SR %.3f at iteration %lld (%s)\n", summary.iterations,
              summary.seconds, d.validation.empty() ? "-" : d.validation[0].name.c_str(), summary.best_score,
              summary.best_iteration, (std::filesystem::path(o.out) / "best.pt").string().c_str());
}

namespace {

void train_active(const ActiveCliOptions& o) {
  const auto lengths = parse_curriculum(o.curriculum);
  if (launch_local_ranks(o.parallel)) return;
  const auto group = join_group(o.parallel);
  const bool quiet = o.quiet || !o.parallel.reports();
  configure_threads(o.threads, o.reproducible_threads);
  const std::filesystem::path data = o.data;
  // Load once to read the config, then with the encoder of the stored vocabulary.
  const auto config = policy::Follower::load(o.follower, {}).config();
  const auto vocabulary = policy::follower_vocabulary(config, o.follower);
  const auto encode =
      policy::vocabulary_encoder(vocabulary, static_cast<std::size_t>(config.max_instruction_length));
  TrainingData d(data, o.train, o.val, o.variant, o.augment);
  if (!o.augment.empty() && d.augment_episodes.empty())
    throw policy::Error(o.augment.front(), "--augment", "no episodes in the augmentation files");
  check_follower_observations(config, o.follower, data, d, o.object_min_count);
  check_augmentation_words(*vocabulary, d, o.augment);
  const auto observations = policy::build_observations(config.observations, data / "BBox", d.scans);
  policy::ExplorerConfig explorer;
  explorer.kind = parse_enum<policy::ExplorerKind>(o.explorer).value();  // checked by the option
  explorer.knowledge = o.knowledge > 0 ? o.knowledge : config.hidden;
  auto agent = o.init.empty() ? policy::ActiveAgent::from_follower(o.follower, encode, explorer, o.seed)
                              : policy::ActiveAgent::load(o.init, encode);
  if (!o.init.empty()) {
    if (agent.follower_config().to_json() != config.to_json() ||
        agent.follower_config().vocabulary != config.vocabulary ||
        !(agent.follower_config().observations == config.observations))
      throw policy::Error(o.init, "--init", "its follower is not the one of --follower " + o.follower);
    explorer = agent.explorer_config();
  }

  policy::ActiveTrainOptions t;
  t.navigation.batch = o.batch;
  t.navigation.seed = o.seed;
  t.navigation.feedback = parse_enum<policy::Feedback>(o.feedback).value();  // checked by the option
  t.navigation.ml_weight = o.ml_weight;
  t.navigation.reward = parse_enum<policy::RewardKind>(o.reward).value();
  t.navigation.learning_rate = o.lr;
  t.navigation.max_steps = o.max_steps;
  t.exploration_imitation = parse_enum<policy::ExplorationImitation>(o.exploration_imitation).value();
  t.exploration_reward = parse_enum<policy::ExplorationReward>(o.exploration_reward).value();
  t.exploration_step_reward = o.step_reward;
  t.imitation_exploration = parse_enum<planners::Choice>(o.imitation_exploration).value();
  t.max_exploration_steps = lengths.back();
  d.check_validation(*observations.features, o.val);

  detail::JsonWriter id;
  id.raw("{").key("follower_checkpoint").str(o.follower).raw(", ").key("data").str(o.data).raw(", ");
  if (!o.init.empty()) id.key("init").str(o.init).raw(", ");
  id.key("train");
  json_list(id, o.train);
  id.raw(", ").key("val");
  json_list(id, o.val);
  id.raw(", ").key("variant").str(o.variant).raw(", ").key("follower").raw(config.to_json()).raw(", ");
  if (!o.augment.empty()) {
    id.key("augment");
    json_list(id, o.augment);
    id.raw(", ").key("augment_ml_weight").num(o.augment_ml_weight).raw(", ");
  }
  id.key("explorer").raw(explorer.to_json()).raw(", ").key("options").raw(t.to_json()).raw("}");
  if (!quiet)
    std::printf(
        "active agent: %zu parameters (follower %s, explorer knowledge %d), features %d, %zu training "
        "episodes, "
        "curriculum %s, %lld iterations per stage, %d thread(s)\n",
        agent.parameter_count(), o.follower.c_str(), explorer.knowledge, config.feature_size,
        d.train_episodes.size(), o.curriculum.c_str(), o.iters, o.threads);
  if (!quiet && group)
    std::printf("data-parallel: %d ranks share each batch of %d\n", group->size(), o.batch);
  const auto summaries =
      policy::run_curriculum(agent, encode, d.scans, *observations.features, d.train_episodes, t, lengths,
                             d.validation, d.validator(),
                             {.dir = o.out,
                              .iterations = o.iters,
                              .validate_every = o.val_every,
                              .resume = o.resume,
                              .overwrite = o.overwrite,
                              .identity = id.take(),
                              .progress_style = graph::progress_style(stdout, quiet),
                              .group = group.get()},
                             std::cout, {.episodes = d.augment_episodes, .ml_weight = o.augment_ml_weight});
  for (std::size_t i = 0; i < summaries.size() && !quiet; ++i)
    std::printf("done: stage S=%d, %lld iterations in %.1f s; best %s SR %.3f at iteration %lld\n",
                lengths[i], summaries[i].iterations, summaries[i].seconds,
                d.validation.empty() ? "-" : d.validation[0].name.c_str(), summaries[i].best_score,
                summaries[i].best_iteration);
}

void add_active_command(CLI::App& train) {
  auto o = std::make_shared<ActiveCliOptions>();
  auto* a = train.add_subcommand("active",
                                 "the active agent from a trained follower, over an exploration curriculum");
  a->add_option("--follower", o->follower, "follower checkpoint (its best.pt)")->required();
  a->add_option("--init", o->init,
                "start from this active agent's checkpoint (trained from --follower), e.g. to fine-tune it "
                "on pre-exploration routes");
  a->add_option("--data", o->data, "folder with connectivity/ and BBox/")->required();
  a->add_option("--train", o->train, "R2R-format training files")->required();
  a->add_option("--augment", o->augment,
                "back-translated R2R-format files (avln speak): their batches alternate with --train's");
  a->add_option("--augment-ml-weight", o->augment_ml_weight,
                "imitation weight of the augmented batches in mix feedback (EnvDrop 0.6)");
  a->add_option("--val", o->val,
                "R2R-format validation files (the first picks each stage's best checkpoint)");
  a->add_option("--out", o->out, "run folder (one steps-<S> folder per stage)")->required();
  a->add_option("--curriculum", o->curriculum,
                "increasing maximum exploration lengths, one stage each, each warm-started from the previous "
                "stage's best (default 1,2,3,4)");
  a->add_option("--iters", o->iters, "iterations per stage")->check(CLI::PositiveNumber);
  a->add_option("--batch", o->batch, "episodes per iteration")->check(CLI::PositiveNumber);
  a->add_option("--seed", o->seed, "seed of the explorer's parameters, data order, dropout and sampling");
  a->add_flag("--resume", o->resume, "continue the run in --out");
  a->add_flag("--overwrite", o->overwrite, "replace a run in --out");
  a->add_flag("--quiet", o->quiet, "no progress and no summary (errors only)");
  a->add_option("--feedback", o->feedback, "teacher | sample | mix")
      ->check(CLI::IsMember({"teacher", "sample", "mix"}));
  a->add_option("--ml-weight", o->ml_weight, "imitation weight in mix");
  a->add_option("--reward", o->reward, "paper | envdrop (navigation reward)")
      ->check(CLI::IsMember({"paper", "envdrop"}));
  a->add_option("--lr", o->lr, "Adam learning rate (default 3e-4, policy::kDefaultLearningRate)");
  a->add_option("--val-every", o->val_every, "iterations between validations")->check(CLI::PositiveNumber);
  add_thread_options(a, &o->threads, &o->reproducible_threads);
  a->add_option(
       "--explorer", o->explorer,
       "paper (knowledge LSTM, the default) | released (a second decoder from the follower's, and an MLP)")
      ->check(CLI::IsMember({"paper", "released"}));
  a->add_option("--knowledge", o->knowledge,
                "paper: size of the explorer's knowledge state; released: width of its MLP (default: the "
                "follower's hidden size)")
      ->check(CLI::PositiveNumber);
  a->add_option("--exploration-imitation", o->exploration_imitation,
                "teacher-path (the paper) | every-step (the released code)")
      ->check(CLI::IsMember({"teacher-path", "every-step"}));
  a->add_option("--exploration-reward", o->exploration_reward,
                "paper (r^nv after - r^nv before, spread over the steps) | released (A20's round reward)")
      ->check(CLI::IsMember({"paper", "released"}));
  a->add_option("--imitation-exploration", o->imitation_exploration,
                "how the imitation rollout explores: teacher (forced: the teacher's direction and path) | "
                "sample | argmax (the agent's own choices, teacher targets)")
      ->check(CLI::IsMember({"teacher", "sample", "argmax"}));
  a->add_option("--step-reward", o->step_reward, "exploration reward per step, beta (default -0.1)");
  a->add_option("--object-min-count", o->object_min_count,
                "object vocabulary cut-off the follower was trained with (checked against the data)");
  a->add_option("--max-steps", o->max_steps, "moves per episode");
  a->add_option(
       "--variant", o->variant,
       "validation id rules: auto (mp when every path has 3 instructions, else envdrop) | mp | envdrop")
      ->check(CLI::IsMember({"auto", "mp", "envdrop"}));
  add_data_parallel_options(*a, o->parallel);
  a->callback([o] { train_active(*o); });
}

}  // namespace

void add_train_command(CLI::App& app) {
  auto* cmd = add_learned_subcommand(app, "train");
  cmd->require_subcommand(1);
  auto o = std::make_shared<TrainCliOptions>();
  auto* f = cmd->add_subcommand("follower", "the EnvDrop follower: imitation, A2C or their mixture");
  f->add_option("--data", o->data, "folder with connectivity/ and BBox/")->required();
  f->add_option("--init", o->init,
                "start from this follower checkpoint's weights (its sizes, vocabulary and observations; "
                "--object-min-count must give the same)");
  f->add_option("--train", o->train, "R2R-format training files")->required();
  f->add_option("--augment", o->augment,
                "back-translated R2R-format files (avln speak): their batches alternate with --train's");
  f->add_option("--augment-ml-weight", o->augment_ml_weight,
                "imitation weight of the augmented batches in mix feedback (EnvDrop 0.6)");
  f->add_option(
      "--augment-speaker", o->augment_speaker,
      "speaker checkpoint: back-translate --augment's routes on the fly, each augmented batch under "
      "one environmental-dropout mask shared with the follower (EnvDrop's recipe)");
  f->add_option("--val", o->val, "R2R-format validation files (the first picks the best checkpoint)");
  f->add_option("--out", o->out, "run folder")->required();
  f->add_option("--iters", o->iters, "total iterations")->check(CLI::PositiveNumber);
  f->add_option("--batch", o->batch, "episodes per iteration")->check(CLI::PositiveNumber);
  f->add_option("--seed", o->seed, "seed of parameters, data order, dropout and sampling");
  f->add_flag("--resume", o->resume, "continue the run in --out");
  f->add_flag("--overwrite", o->overwrite, "replace a run in --out");
  f->add_flag("--quiet", o->quiet, "no progress and no summary (errors only)");
  f->add_option("--feedback", o->feedback, "teacher | sample | mix")
      ->check(CLI::IsMember({"teacher", "sample", "mix"}));
  f->add_option("--ml-weight", o->ml_weight, "imitation weight in mix");
  f->add_option("--reward", o->reward, "paper | envdrop")->check(CLI::IsMember({"paper", "envdrop"}));
  f->add_option("--lr", o->lr, "Adam learning rate (default 3e-4, policy::kDefaultLearningRate)");
  f->add_option("--val-every", o->val_every, "iterations between validations")->check(CLI::PositiveNumber);
  add_thread_options(f, &o->threads, &o->reproducible_threads);
  f->add_option("--hidden", o->hidden, "decoder hidden size (even)");
  f->add_option("--embedding", o->embedding, "word embedding size");
  f->add_option("--min-count", o->min_count, "instruction vocabulary cut-off");
  f->add_option("--object-min-count", o->object_min_count, "object vocabulary cut-off (training scans)");
  f->add_option(
       "--view-encoding", o->view_encoding,
       "bag (object-word columns as they are) | tied_words (the instruction embeddings of the words)")
      ->check(CLI::IsMember({"bag", "tied_words"}));
  f->add_flag("--graph-features,!--no-graph-features", o->graph_features,
              "give each candidate its step length, height change, onward neighbours and visited flag "
              "(default on)");
  f->add_option("--feature-dropout", o->feature_dropout, "dropout of the view vectors' visual columns")
      ->check(CLI::Range(0.0, 0.99));
  f->add_option("--env-dropout", o->environment_dropout,
                "environmental dropout of the object words: one mask per building and batch")
      ->check(CLI::Range(0.0, 0.99));
  f->add_option("--max-steps", o->max_steps, "moves per episode");
  f->add_option(
       "--variant", o->variant,
       "validation id rules: auto (mp when every path has 3 instructions, else envdrop) | mp | envdrop")
      ->check(CLI::IsMember({"auto", "mp", "envdrop"}));
  f->add_option("--dropout", o->dropout, "the follower's dropout (encoder, attention and decoder inputs)")
      ->check(CLI::Range(0.0, 0.99));
  add_data_parallel_options(*f, o->parallel);
  f->callback([o] { train_follower(*o); });
  add_active_command(*cmd);
  add_train_speaker_command(*cmd);
}

}  // namespace avln::cli
