// The speaker's commands: `avln train speaker` (a run folder like the follower's, best.pt by BLEU-4 on
// the first --val file), `avln speaker bleu` (corpus BLEU-4 of a checkpoint on an R2R file) and
// `avln speak` (back-translation: R2R-format routes in, the same routes with instructions out).
#include <avln/detail/json.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/r2r_json.hpp>
#include <avln/graph/io.hpp>
#include <avln/graph/progress.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/observation_spec.hpp>
#include <avln/policy/speaker_trainer.hpp>
#include <avln/policy/training_run.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "data_parallel_options.hpp"
#include "learned_commands.hpp"
#include "output_path.hpp"
#include "thread_options.hpp"
#include "training_data.hpp"

namespace avln::cli {
namespace {

struct SpeakerCliOptions {
  std::string data, out;
  std::vector<std::string> train, val;
  long long iters = 4000;
  int batch = 16;
  std::uint64_t seed = 1;
  double lr = policy::SpeakerTrainOptions{}.learning_rate;
  long long val_every = 500;
  int threads = 1;
  bool reproducible_threads = false;
  int hidden = 256, embedding = 128;
  double dropout = 0.5, feature_dropout = 0.3;
  std::size_t min_count = 5, object_min_count = 5;
  bool resume = false, overwrite = false, quiet = false;
  DataParallelCliOptions parallel;
};

void train_speaker(const SpeakerCliOptions& o) {
  if (launch_local_ranks(o.parallel)) return;
  const auto group = join_group(o.parallel);
  const bool quiet = o.quiet || !o.parallel.reports();
  configure_threads(o.threads, o.reproducible_threads);
  const std::filesystem::path data = o.data;
  TrainingData d(data, o.train, o.val, "auto");
  std::vector<const graph::Dataset*> sources;
  for (const auto& set : d.train_sets) sources.push_back(&set);
  const auto vocabulary = graph::Vocabulary::build(sources, o.min_count);
  policy::SpeakerConfig config;
  config.vocabulary = vocabulary.tokens();
  config.hidden = o.hidden;
  config.word_embedding = o.embedding;
  config.dropout = o.dropout;
  config.feature_dropout = o.feature_dropout;
  config.observations =
      policy::ObservationSpec::from_data(data / "BBox", d.scans, d.train_scans, o.object_min_count);
  const auto observations = policy::build_observations(config.observations, data / "BBox", d.scans);
  config.feature_size = observations.features->feature_size();
  policy::Speaker speaker(config, o.seed);
  const policy::SpeakerTrainOptions t{.batch = o.batch, .seed = o.seed, .learning_rate = o.lr};
  policy::SpeakerTrainer trainer(speaker, d.scans, *observations.features, d.train_episodes, t);
  d.check_validation(*observations.features, o.val);
  detail::JsonWriter id;
  id.raw("{").key("model").str("speaker").raw(", ").key("data").str(o.data).raw(", ").key("train").raw("[");
  for (std::size_t i = 0; i < o.train.size(); ++i) (i ? id.raw(", ") : id).str(o.train[i]);
  id.raw("], ").key("val").raw("[");
  for (std::size_t i = 0; i < o.val.size(); ++i) (i ? id.raw(", ") : id).str(o.val[i]);
  id.raw("], ").key("speaker").raw(config.to_json()).raw(", ").key("options").raw(t.to_json());
  id.raw(", ").key("vocabulary_size").num(config.vocabulary.size()).raw("}\n");
  if (!quiet)
    std::printf(
        "speaker: %zu parameters, vocabulary %zu, features %d, %zu training instructions, %d thread(s)\n",
        speaker.parameter_count(), config.vocabulary.size(), config.feature_size, d.train_episodes.size(),
        o.threads);
  if (!quiet && group)
    std::printf("data-parallel: %d ranks share each batch of %d\n", group->size(), o.batch);
  const policy::SetValidator bleu = [&](const policy::ValidationSet& set) {
    const auto s = policy::speaker_bleu(speaker, d.scans, *observations.features, set.episodes, 64);
    const double loss = policy::speaker_loss(speaker, d.scans, *observations.features, set.episodes, 64);
    return std::vector<policy::Metric>{{"bleu", "BLEU", s.bleu}, {"loss", "loss", loss}};
  };
  const auto summary = policy::run_training(trainer, d.validation, bleu,
                                            {.dir = o.out,
                                             .iterations = o.iters,
                                             .validate_every = o.val_every,
                                             .resume = o.resume,
                                             .overwrite = o.overwrite,
                                             .identity = id.take(),
                                             .progress_style = graph::progress_style(stdout, quiet),
                                             .group = group.get()},
                                            std::cout);
  if (!quiet)
    std::printf("done: %lld iterations in %.1f s; best %s BLEU %.4f at iteration %lld (%s)\n",
                summary.iterations, summary.seconds,
                d.validation.empty() ? "-" : d.validation[0].name.c_str(), summary.best_score,
                summary.best_iteration, (std::filesystem::path(o.out) / "best.pt").string().c_str());
}

// A speaker checkpoint with the observations it was trained on, over the scans of `scan_names`.
struct LoadedSpeaker {
  policy::Speaker speaker;
  graph::ScanSet scans;
  policy::BuiltObservations observations;
};

LoadedSpeaker load_speaker(const std::string& checkpoint, const std::filesystem::path& data,
                           const std::vector<std::string>& scan_names) {
  auto speaker = policy::Speaker::load(checkpoint);
  auto scans = graph::ScanSet::load(data / "connectivity", scan_names);
  auto observations = policy::build_observations(speaker.config().observations, data / "BBox", scans);
  if (observations.features->feature_size() != speaker.config().feature_size)
    throw policy::Error(checkpoint, "observations", "feature size differs from the checkpoint's");
  return {std::move(speaker), std::move(scans), std::move(observations)};
}

struct BleuCliOptions {
  std::string checkpoint, data, episodes;
  bool json = false;
  int threads = 1;
  bool reproducible_threads = false;
};

void speaker_bleu(const BleuCliOptions& o) {
  configure_threads(o.threads, o.reproducible_threads);
  const auto dataset = graph::Dataset::load(o.episodes);
  auto m = load_speaker(o.checkpoint, o.data, dataset.scans());
  dataset.validate(m.scans);
  policy::check_observations(m.scans, *m.observations.features, dataset.episodes(), o.episodes);
  const auto s = policy::speaker_bleu(m.speaker, m.scans, *m.observations.features, dataset.episodes(), 64);
  if (o.json) {
    detail::JsonWriter w;
    w.raw("{").key("bleu").num(s.bleu).raw(", ").key("precisions").raw("[");
    for (std::size_t n = 0; n < s.precisions.size(); ++n) (n ? w.raw(", ") : w).num(s.precisions[n]);
    w.raw("], ").key("brevity_penalty").num(s.brevity_penalty).raw(", ");
    w.key("hypothesis_length")
        .num(s.hypothesis_length)
        .raw(", ")
        .key("reference_length")
        .num(s.reference_length);
    w.raw("}\n");
    std::fputs(w.take().c_str(), stdout);
    return;
  }
  std::printf("BLEU-4 %.4f  (precisions %.4f %.4f %.4f %.4f, brevity penalty %.4f, %zu / %zu words)\n",
              s.bleu, s.precisions[0], s.precisions[1], s.precisions[2], s.precisions[3], s.brevity_penalty,
              s.hypothesis_length, s.reference_length);
}

struct SpeakCliOptions {
  std::string checkpoint, data, routes, out;
  std::uint64_t seed = 1;
  bool sample = false;
  int count = 1;
  int max_length = 0;
  std::size_t batch = 64;
  int threads = 1;
  bool reproducible_threads = false;
  bool allow_any_path = false, overwrite = false, quiet = false;
};

// Throws policy::Error naming the routes file and the path_id for a path that is not a shortest path.
void check_shortest(const graph::ScanSet& scans, const graph::PathRecord& r, const std::string& file) {
  if (r.path.size() < 2)
    throw policy::Error(file, "path_id " + std::to_string(r.path_id),
                        "the route has no goal (a single viewpoint)");
  const auto& scan = scans.scan(r.scan);
  std::vector<graph::VertexId> path;
  for (const auto& id : r.path) path.push_back(*scan.find(id));  // known: the routes were validated
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += scan.edge_length(path[i - 1], path[i]);
  const double shortest = scans.paths(r.scan).distance(path.front(), path.back());
  if (length > shortest + 1e-6 * std::max(1.0, shortest))
    throw policy::Error(file, "path_id " + std::to_string(r.path_id),
                        "not a shortest path (" + std::to_string(length) + " m, the shortest is " +
                            std::to_string(shortest) + " m; --allow-any-path accepts it)");
}

void speak(const SpeakCliOptions& o) {
  refuse_existing_output(o.out, o.overwrite, "--out");
  if (o.count < 1) throw policy::Error("", "--count", std::to_string(o.count) + ": must be at least 1");
  if (o.count > 1 && !o.sample)
    throw policy::Error("", "--count", "several instructions per route need --sample");
  configure_threads(o.threads, o.reproducible_threads);
  const auto routes = graph::Dataset::load(o.routes);
  auto m = load_speaker(o.checkpoint, o.data, routes.scans());
  routes.validate(m.scans);
  if (!o.allow_any_path)
    for (const auto& r : routes.paths()) check_shortest(m.scans, r, o.routes);
  std::vector<graph::PathRecord> out(routes.paths().begin(), routes.paths().end());
  for (auto& r : out) r.instructions.clear();
  graph::Progress progress(std::cerr, graph::progress_style(stderr, o.quiet), "routes", out.size());
  std::size_t done = 0;
  m.speaker.set_training(false);
  for (std::size_t b = 0; b < out.size(); b += o.batch) {
    const std::size_t end = std::min(b + o.batch, out.size());
    std::vector<planners::RouteObservation> observed;
    std::vector<graph::Episode> episodes;
    for (std::size_t i = b; i < end; ++i) {
      const auto& r = out[i];
      episodes.push_back({.instr_id = std::to_string(r.path_id),
                          .path_id = r.path_id,
                          .scan = r.scan,
                          .path = r.path,
                          .heading = r.heading,
                          .instruction = {}});
      observed.push_back(planners::observe_route(m.scans, *m.observations.features, episodes.back()));
    }
    for (int k = 0; k < o.count; ++k) {
      std::vector<std::string> keys;
      for (const auto& e : episodes) keys.push_back(e.instr_id + "_" + std::to_string(k));
      const auto words = m.speaker.generate(
          observed, {.sample = o.sample, .seed = o.seed, .max_length = o.max_length}, keys);
      for (std::size_t i = 0; i < words.size(); ++i)
        out[b + i].instructions.push_back(m.speaker.decode(words[i]));
    }
    done = end;
    progress.update(done);
  }
  progress.finish();
  graph::write_text_file_atomic(o.out, graph::r2r_json(out));
  if (!o.quiet) std::printf("%zu routes, %d instruction(s) each -> %s\n", out.size(), o.count, o.out.c_str());
}

}  // namespace

void add_train_speaker_command(CLI::App& train) {
  auto o = std::make_shared<SpeakerCliOptions>();
  auto* s = train.add_subcommand("speaker", "EnvDrop's speaker: instructions from routes (teacher forcing)");
  s->add_option("--data", o->data, "folder with connectivity/ and BBox/")->required();
  s->add_option("--train", o->train, "R2R-format training files")->required();
  s->add_option("--val", o->val, "R2R-format validation files (the first picks best.pt by BLEU-4)");
  s->add_option("--out", o->out, "run folder")->required();
  s->add_option("--iters", o->iters, "total iterations")->check(CLI::PositiveNumber);
  s->add_option("--batch", o->batch, "instructions per iteration")->check(CLI::PositiveNumber);
  s->add_option("--seed", o->seed, "seed of parameters, data order and dropout");
  s->add_option("--lr", o->lr, "Adam learning rate (default 1e-3)");
  s->add_option("--val-every", o->val_every, "iterations between validations")->check(CLI::PositiveNumber);
  add_thread_options(s, &o->threads, &o->reproducible_threads);
  s->add_option("--hidden", o->hidden, "hidden size (even)");
  s->add_option("--embedding", o->embedding, "word embedding size");
  s->add_option("--dropout", o->dropout, "dropout")->check(CLI::Range(0.0, 0.99));
  s->add_option("--feature-dropout", o->feature_dropout, "dropout of the visual columns")
      ->check(CLI::Range(0.0, 0.99));
  s->add_option("--min-count", o->min_count, "instruction vocabulary cut-off");
  s->add_option("--object-min-count", o->object_min_count, "object vocabulary cut-off (training scans)");
  s->add_flag("--resume", o->resume, "continue the run in --out");
  s->add_flag("--overwrite", o->overwrite, "replace a run in --out");
  s->add_flag("--quiet", o->quiet, "no progress and no summary (errors only)");
  add_data_parallel_options(*s, o->parallel);
  s->callback([o] { train_speaker(*o); });
}

void add_speaker_commands(CLI::App& app) {
  auto* cmd = add_learned_subcommand(app, "speaker");
  cmd->require_subcommand(1);
  auto b = std::make_shared<BleuCliOptions>();
  auto* bleu = cmd->add_subcommand("bleu", "corpus BLEU-4 of a speaker's greedy instructions on an R2R file");
  bleu->add_option("--checkpoint", b->checkpoint, "speaker checkpoint")->required();
  bleu->add_option("--data", b->data, "folder with connectivity/ and BBox/")->required();
  bleu->add_option("--episodes", b->episodes, "R2R-format file (its instructions are the references)")
      ->required();
  bleu->add_flag("--json", b->json, "print JSON");
  add_thread_options(bleu, &b->threads, &b->reproducible_threads);
  bleu->callback([b] { speaker_bleu(*b); });

  auto o = std::make_shared<SpeakCliOptions>();
  auto* s = add_learned_subcommand(app, "speak");
  s->add_option("--checkpoint", o->checkpoint, "speaker checkpoint")->required();
  s->add_option("--data", o->data, "folder with connectivity/ and BBox/")->required();
  s->add_option("--routes", o->routes, "R2R-format routes (avln routes sample)")->required();
  s->add_option("--out", o->out, "R2R-format file with the instructions")->required();
  s->add_option("--seed", o->seed, "seed of --sample");
  s->add_flag("--sample", o->sample, "sample each word instead of the argmax");
  s->add_option("--count", o->count, "instructions per route (with --sample)");
  s->add_option("--max-length", o->max_length, "words per instruction at most (default: the speaker's)")
      ->check(CLI::NonNegativeNumber);
  s->add_option("--batch", o->batch, "routes per batch")->check(CLI::PositiveNumber);
  add_thread_options(s, &o->threads, &o->reproducible_threads);
  s->add_flag("--allow-any-path", o->allow_any_path, "accept routes that are not shortest paths");
  s->add_flag("--overwrite", o->overwrite, "replace an existing --out");
  s->add_flag("--quiet", o->quiet, "no progress and no summary");
  s->callback([o] { speak(*o); });
}

}  // namespace avln::cli
