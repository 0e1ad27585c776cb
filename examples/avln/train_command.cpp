// `avln train follower`: trains the EnvDrop follower on R2R-format files over object-annotation
// observations, validating with the official evaluator; a run folder holds the checkpoints and log.
#include <avln/detail/json.hpp>
#include <avln/evaluation/evaluator.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/tokenizer.hpp>
#include <avln/policy/instruction_encoder.hpp>
#include <avln/policy/observation_spec.hpp>
#include <avln/policy/runtime.hpp>
#include <avln/policy/trainer.hpp>
#include <avln/policy/training_run.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>

#include "commands.hpp"
#include "follower_jobs.hpp"
#include "learned_commands.hpp"

static_assert(avln::cli::TrainCliOptions{}.lr == avln::policy::kDefaultLearningRate,
              "avln train follower --lr defaults to the library's learning rate");

namespace avln::cli {
namespace {

std::string identity(const TrainCliOptions& o, const policy::FollowerConfig& c,
                     const policy::TrainOptions& t) {
  detail::JsonWriter w;
  auto list = [&w](const std::vector<std::string>& v) {
    w.raw("[");
    for (std::size_t i = 0; i < v.size(); ++i) (i ? w.raw(", ") : w).str(v[i]);
    w.raw("]");
  };
  w.raw("{").key("data").str(o.data).raw(", ").key("train");
  list(o.train);
  w.raw(", ").key("val");
  list(o.val);
  w.raw(", ").key("variant").str(o.variant).raw(", ").key("follower").raw(c.to_json()).raw(", ");
  w.key("options").raw(t.to_json()).raw(", ").key("vocabulary_size").num(c.vocabulary.size()).raw("}\n");
  return w.take();
}

}  // namespace

void train_follower(const TrainCliOptions& o) {
  policy::configure_process_runtime(o.threads);
  const std::filesystem::path data = o.data;
  std::vector<graph::Dataset> train_sets, val_sets;
  std::vector<std::string> names, train_scans;
  std::set<std::string> seen;
  auto add_scans = [&](const graph::Dataset& d, std::vector<std::string>* also) {
    for (const auto& s : d.scans()) {
      if (seen.insert(s).second) names.push_back(s);
      if (also && std::find(also->begin(), also->end(), s) == also->end()) also->push_back(s);
    }
  };
  for (const auto& f : o.train) add_scans(train_sets.emplace_back(graph::Dataset::load(f)), &train_scans);
  for (const auto& f : o.val) add_scans(val_sets.emplace_back(graph::Dataset::load(f)), nullptr);
  const auto scans = graph::ScanSet::load(data / "connectivity", names);
  std::vector<graph::Episode> train_episodes;
  std::vector<const graph::Dataset*> vocab_sources;
  for (const auto& d : train_sets) {
    d.validate(scans);
    vocab_sources.push_back(&d);
    train_episodes.insert(train_episodes.end(), d.episodes().begin(), d.episodes().end());
  }
  auto vocabulary =
      std::make_shared<const graph::Vocabulary>(graph::Vocabulary::build(vocab_sources, o.min_count));
  const auto spec = policy::ObservationSpec::from_data(data / "BBox", scans, train_scans, o.object_min_count);
  const auto observations = policy::build_observations(spec, data / "BBox", scans);

  policy::FollowerConfig config;
  config.vocabulary = vocabulary->tokens();
  config.feature_size = observations.features->feature_size();
  config.hidden = o.hidden;
  config.word_embedding = o.embedding;
  config.observations = spec;
  policy::TrainOptions t;
  t.batch = o.batch;
  t.seed = o.seed;
  t.feedback = parse_enum<policy::Feedback>(o.feedback).value();  // checked by the option
  t.ml_weight = o.ml_weight;
  t.reward = parse_enum<policy::RewardKind>(o.reward).value();
  t.learning_rate = o.lr;
  t.max_steps = o.max_steps;

  policy::Follower follower(config, policy::vocabulary_encoder(vocabulary, config.max_instruction_length),
                            o.seed);
  const std::size_t train_count = train_episodes.size();
  policy::FollowerTrainer trainer(follower, scans, *observations.features, std::move(train_episodes), t);
  std::vector<policy::ValidationSet> validation;
  std::vector<std::unique_ptr<evaluation::Evaluator>> evaluators;
  for (std::size_t i = 0; i < val_sets.size(); ++i) {
    val_sets[i].validate(scans);
    policy::check_observations(scans, *observations.features, val_sets[i].episodes(), o.val[i]);
    validation.push_back({std::filesystem::path(o.val[i]).stem().string(), val_sets[i].episodes()});
    evaluators.push_back(std::make_unique<evaluation::Evaluator>(
        scans, val_sets[i].episodes(),
        evaluation::Options{.variant = evaluation::resolve_variant(o.variant, val_sets[i], o.val[i])}));
  }
  const auto validator = [&](const policy::ValidationSet& set,
                             const std::vector<graph::EpisodeResult>& results) {
    for (std::size_t i = 0; i < validation.size(); ++i)
      if (&validation[i] == &set) {
        const auto s = evaluators[i]->evaluate(results, set.name).summary;
        return policy::ValidationScore{s.success_rate, s.spl};
      }
    return policy::ValidationScore{};
  };
  std::printf(
      "follower: %zu parameters, vocabulary %zu, features %d (%zu object words + 128 angle), %zu training "
      "episodes, %d thread(s)\n",
      follower.parameter_count(), vocabulary->size(), config.feature_size, observations.objects->dim(),
      train_count, o.threads);
  const auto summary = policy::run_training(trainer, validation, validator,
                                            {.dir = o.out,
                                             .iterations = o.iters,
                                             .validate_every = o.val_every,
                                             .resume = o.resume,
                                             .overwrite = o.overwrite,
                                             .identity = identity(o, config, t)},
                                            std::cout);
  std::printf("done: %lld iterations in %.1f s; best %s SR %.3f at iteration %lld (%s)\n", summary.iterations,
              summary.seconds, validation.empty() ? "-" : validation[0].name.c_str(),
              summary.best_success_rate, summary.best_iteration,
              (std::filesystem::path(o.out) / "best.pt").string().c_str());
}

void add_train_command(CLI::App& app) {
  auto* cmd = add_learned_subcommand(app, "train");
  cmd->require_subcommand(1);
  auto o = std::make_shared<TrainCliOptions>();
  auto* f = cmd->add_subcommand("follower", "the EnvDrop follower: imitation, A2C or their mixture");
  f->add_option("--data", o->data, "folder with connectivity/ and BBox/")->required();
  f->add_option("--train", o->train, "R2R-format training files")->required();
  f->add_option("--val", o->val, "R2R-format validation files (the first picks the best checkpoint)");
  f->add_option("--out", o->out, "run folder")->required();
  f->add_option("--iters", o->iters, "total iterations")->check(CLI::PositiveNumber);
  f->add_option("--batch", o->batch, "episodes per iteration")->check(CLI::PositiveNumber);
  f->add_option("--seed", o->seed, "seed of parameters, data order, dropout and sampling");
  f->add_flag("--resume", o->resume, "continue the run in --out");
  f->add_flag("--overwrite", o->overwrite, "replace a run in --out");
  f->add_option("--feedback", o->feedback, "teacher | sample | mix")
      ->check(CLI::IsMember({"teacher", "sample", "mix"}));
  f->add_option("--ml-weight", o->ml_weight, "imitation weight in mix");
  f->add_option("--reward", o->reward, "paper | envdrop")->check(CLI::IsMember({"paper", "envdrop"}));
  f->add_option("--lr", o->lr, "Adam learning rate (default 1e-3, policy::kDefaultLearningRate)");
  f->add_option("--val-every", o->val_every, "iterations between validations")->check(CLI::PositiveNumber);
  f->add_option("--threads", o->threads, "libtorch CPU threads")->check(CLI::PositiveNumber);
  f->add_option("--hidden", o->hidden, "decoder hidden size (even)");
  f->add_option("--embedding", o->embedding, "word embedding size");
  f->add_option("--min-count", o->min_count, "instruction vocabulary cut-off");
  f->add_option("--object-min-count", o->object_min_count, "object vocabulary cut-off (training scans)");
  f->add_option("--max-steps", o->max_steps, "moves per episode");
  f->add_option(
       "--variant", o->variant,
       "validation id rules: auto (mp when every path has 3 instructions, else envdrop) | mp | envdrop")
      ->check(CLI::IsMember({"auto", "mp", "envdrop"}));
  f->callback([o] { train_follower(*o); });
}

}  // namespace avln::cli
