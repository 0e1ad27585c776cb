// `avln run`: a trained follower or active agent (checkpoint) on R2R-format episodes, writing official
// results; with exploration (--explore, or an active agent), planners::ActiveNavigator and its statistics;
// with --beam N, planners::BeamSearch (an active agent explores at each expansion), the best route and the
// honest trajectory (search walk included).
#include <algorithm>
#include <avln/detail/json.hpp>
#include <avln/evaluation/error.hpp>
#include <avln/evaluation/evaluator.hpp>
#include <avln/evaluation/results.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/io.hpp>
#include <avln/planners/active_navigator.hpp>
#include <avln/planners/beam_search.hpp>
#include <avln/planners/exploration_stats.hpp>
#include <avln/planners/route_ranking.hpp>
#include <avln/policy/active_agent.hpp>
#include <avln/policy/checkpoint_kind.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/instruction_encoder.hpp>
#include <avln/policy/observation_spec.hpp>
#include <avln/policy/speaker_route_scorer.hpp>
#include <avln/policy/trainer.hpp>
#include <avln/policy/training_run.hpp>
#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "follower_jobs.hpp"
#include "learned_commands.hpp"
#include "output_path.hpp"
#include "shard.hpp"
#include "thread_options.hpp"

namespace avln::cli {
namespace {

// The exploring navigator's options from --explore and its companions; nullopt for the plain navigator
// (a follower without --explore). An active agent's checkpoint explores with its learned gate unless
// --explore says otherwise. Throws policy::Error naming the option for a bad value.
std::optional<planners::ActiveOptions> active_options(const RunCliOptions& o, bool active_checkpoint) {
  if (o.explore_steps < 1)
    throw policy::Error("", "--explore-steps", std::to_string(o.explore_steps) + ": must be at least 1");
  const std::string explore = o.explore.empty() && active_checkpoint ? "learned" : o.explore;
  if (explore.empty()) {
    if (!o.stats.empty())
      throw policy::Error("", "--stats", "needs --explore (or an active agent's checkpoint)");
    return std::nullopt;
  }
  planners::ActiveOptions a;
  a.navigation = {.choice = planners::Choice::argmax, .max_steps = o.max_steps};
  a.gate = parse_enum<planners::ExplorationGate>(explore).value();  // checked by the option
  if (a.gate == planners::ExplorationGate::learned && !active_checkpoint)
    throw policy::Error(o.checkpoint, "--explore learned",
                        "needs an active agent's checkpoint (avln train active); a follower explores with "
                        "all, entropy, teacher or never");
  a.max_exploration_steps = o.explore_steps;
  a.mover = parse_enum<planners::Mover>(o.mover).value();
  a.count_stop_step_exploration = !o.drop_stop_step_exploration;
  if (a.gate == planners::ExplorationGate::entropy) {
    a.thresholds = planners::EntropyThresholds::parse(o.thresholds, "--thresholds");
    a.thresholds.require_steps(o.max_steps, "--thresholds");
  }
  return a;
}

// The beam search's options from --beam, or nullopt without it; checked before anything is run or
// written. Throws policy::Error naming the option.
std::optional<planners::BeamOptions> beam_options(const RunCliOptions& o, bool active_checkpoint) {
  if (!o.beam_given) {
    if (!o.candidates_out.empty()) throw policy::Error("", "--candidates-out", "needs --beam");
    if (!o.speaker.empty()) throw policy::Error("", "--speaker", "needs --beam");
    return std::nullopt;
  }
  if (o.beam < 1) throw policy::Error("", "--beam", std::to_string(o.beam) + ": must be at least 1");
  if (!(o.alpha >= 0 && o.alpha <= 1))
    throw policy::Error("", "--alpha", std::to_string(o.alpha) + ": must be in [0, 1]");
  if (o.speaker.empty() && (o.alpha_given || !o.alpha_from.empty() || !o.alpha_out.empty()))
    throw policy::Error("",
                        o.alpha_given ? "--alpha" : (o.alpha_from.empty() ? "--alpha-out" : "--alpha-from"),
                        "needs --speaker");
  if (o.alpha_given && !o.alpha_from.empty())
    throw policy::Error("", "--alpha", "give --alpha or --alpha-from, not both");
  if (!o.stats.empty())
    throw policy::Error("", "--stats",
                        "the exploration statistics are the exploring navigator's, not --beam's");
  if (!active_checkpoint && !o.explore.empty())
    throw policy::Error("", "--beam",
                        "a follower's look-ahead (--explore) gathers no knowledge and cannot follow the "
                        "search's forks; beam search explores with an active agent's checkpoint");
  return planners::BeamOptions{.candidates = o.beam, .max_steps = o.max_steps};
}

// The model of a checkpoint, loaded with the encoder of its stored vocabulary: a follower, or an
// active agent (the follower's network and the learned explorer).
struct Model {
  std::optional<policy::Follower> follower;
  std::optional<policy::ActiveAgent> agent;

  const policy::FollowerConfig& config() const {
    return agent ? agent->follower_config() : follower->config();
  }
  planners::Scorer& scorer() { return agent ? static_cast<planners::Scorer&>(*agent) : *follower; }
};

Model load_model(const std::string& checkpoint, bool active) {
  // Loaded once to read the config, then again with the encoder of the stored vocabulary.
  auto encoder = [&checkpoint](const policy::FollowerConfig& config) {
    return policy::vocabulary_encoder(policy::follower_vocabulary(config, checkpoint),
                                      static_cast<std::size_t>(config.max_instruction_length));
  };
  Model m;
  if (active) {
    m.agent = policy::ActiveAgent::load(checkpoint,
                                        encoder(policy::ActiveAgent::load(checkpoint, {}).follower_config()));
  } else {
    m.follower = policy::Follower::load(checkpoint, encoder(policy::Follower::load(checkpoint, {}).config()));
  }
  return m;
}

// The speaker that rescores the beam's routes, with its own observations over the run's scans.
struct BeamSpeaker {
  policy::Speaker speaker;
  policy::BuiltObservations observations;
};

BeamSpeaker load_beam_speaker(const std::string& checkpoint, const std::filesystem::path& data,
                              const graph::ScanSet& scans) {
  auto speaker = policy::Speaker::load(checkpoint);
  auto observations = policy::build_observations(speaker.config().observations, data / "BBox", scans);
  if (observations.features->feature_size() != speaker.config().feature_size)
    throw policy::Error(checkpoint, "observations", "feature size differs from the checkpoint's");
  return {std::move(speaker), std::move(observations)};
}

// What a beam search runs: the model, with an active agent the exploration at each expansion, and the
// search's options.
struct BeamSetup {
  Model* model = nullptr;
  std::optional<planners::BeamExploration> exploration;
  planners::BeamOptions options;
};

// An active agent's beam exploration from the exploring navigator's options.
planners::BeamExploration beam_exploration(const planners::ActiveOptions& a) {
  return {.gate = a.gate,
          .choice = a.exploration_choice,
          .max_exploration_steps = a.max_exploration_steps,
          .thresholds = a.thresholds,
          .seed = a.exploration_seed};
}

// The routes of a beam search over `episodes`, rescored by the speaker when there is one.
std::vector<planners::BeamResult> search(const BeamSetup& setup, const graph::ScanSet& scans,
                                         const planners::ObservationSource& features,
                                         std::span<const graph::Episode> episodes, std::size_t batch,
                                         BeamSpeaker* speaker) {
  Model& model = *setup.model;
  std::optional<planners::BeamSearch> beam;
  if (model.agent) {
    model.agent->set_training(false);
    beam.emplace(scans, *model.agent, *model.agent, *setup.exploration, setup.options, &features);
  } else {
    model.follower->set_training(false);
    beam.emplace(scans, *model.follower, setup.options, &features);
  }
  auto found = beam->run_all(episodes, batch);
  if (speaker) {
    policy::SpeakerRouteScorer scorer(speaker->speaker, scans, *speaker->observations.features);
    for (std::size_t i = 0; i < found.size(); ++i) planners::rescore(found[i], scorer, episodes[i]);
  }
  return found;
}

// The alpha of --alpha-from: the sweep's best SR on that file's episodes.
planners::AlphaChoice sweep_on(const std::string& file, const BeamSetup& setup, const graph::ScanSet& scans,
                               const planners::ObservationSource& features, std::size_t batch,
                               BeamSpeaker& speaker) {
  const auto val = graph::Dataset::load(file);
  val.validate(scans);
  policy::check_observations(scans, features, val.episodes(), file);
  const auto found = search(setup, scans, features, val.episodes(), batch, &speaker);
  std::vector<std::vector<double>> distances;
  for (std::size_t i = 0; i < found.size(); ++i) {
    const auto& e = val.episodes()[i];
    if (!e.has_goal())
      throw policy::Error(file, "instr_id " + e.instr_id, "--alpha-from needs episodes with goals");
    const auto& scan = scans.scan(e.scan);
    const auto goal = *scan.find(e.goal());
    auto& d = distances.emplace_back();
    for (const auto& c : found[i].candidates) d.push_back(scans.paths(e.scan).distance(c.end(), goal));
  }
  return planners::sweep_alpha(found, distances);
}

// Beam search over the model; the honest trajectories of the best routes by alpha (0 without a speaker:
// the listener's ranking).
std::vector<graph::EpisodeResult> run_beam(const BeamSetup& setup, const graph::ScanSet& scans,
                                           const planners::ObservationSource& features,
                                           std::span<const graph::Episode> episodes, const RunCliOptions& o,
                                           BeamSpeaker* speaker, double alpha, std::string& summary) {
  const auto found = search(setup, scans, features, episodes, o.batch, speaker);
  std::vector<graph::EpisodeResult> results;
  results.reserve(found.size());
  double candidates = 0, expansions = 0, explored = 0, walk = 0;
  for (const auto& r : found) {
    results.push_back(
        {r.instr_id, planners::submitted_trajectory(r, planners::choose(r, alpha), scans.scan(r.scan))});
    candidates += static_cast<double>(r.candidates.size());
    expansions += r.expansions;
    explored += r.explored_directions;
    walk += graph::geodesic_length(scans.paths(r.scan), r.search_walk);
  }
  const double n = std::max<double>(1.0, static_cast<double>(found.size()));
  char line[240];
  std::snprintf(line, sizeof line, "beam %d: %.2f routes and %.1f expansions per episode",
                setup.options.candidates, candidates / n, expansions / n);
  summary = line;
  if (setup.exploration) {
    std::snprintf(line, sizeof line, ", %.1f directions explored per episode", explored / n);
    summary += line;
  }
  std::snprintf(line, sizeof line, ", search walk %.2f m per episode, alpha %.2f", walk / n, alpha);
  summary += line;
  if (!o.candidates_out.empty())
    graph::write_text_file_atomic(o.candidates_out, planners::beam_candidates_json(found, scans) + "\n");
  return results;
}

}  // namespace

std::optional<evaluation::Summary> run_checkpoint(const RunCliOptions& o) {
  std::optional<Shard> shard;
  if (!o.shard.empty()) {
    shard = parse_shard(o.shard);
    if (!o.stats.empty())
      throw policy::Error("", "--stats",
                          "the exploration statistics are the whole episode list's; run without --shard");
  }
  refuse_existing_output(o.out, o.overwrite, "--out");
  refuse_existing_output(o.stats, o.overwrite, "--stats");
  refuse_existing_output(o.candidates_out, o.overwrite, "--candidates-out");
  refuse_existing_output(o.alpha_out, o.overwrite, "--alpha-out");
  configure_threads(o.threads, o.reproducible_threads);
  const bool active_checkpoint = policy::checkpoint_kind(o.checkpoint) == "active";
  // Checked before anything is run or written.
  const auto beam = beam_options(o, active_checkpoint);
  const auto active = active_options(o, active_checkpoint);
  const std::filesystem::path data = o.data;
  const auto dataset = graph::Dataset::load(o.episodes);
  // The shard's episodes; the whole file is still loaded and checked, so that every shard refuses a
  // bad file alike.
  const auto part = shard_episodes(dataset, shard, o.episodes);
  const std::span<const graph::Episode> episodes = part.episodes;
  auto scan_names = dataset.scans();
  if (!o.alpha_from.empty())
    for (const auto& name : graph::Dataset::load(o.alpha_from).scans())
      if (std::find(scan_names.begin(), scan_names.end(), name) == scan_names.end())
        scan_names.push_back(name);
  const auto scans = graph::ScanSet::load(data / "connectivity", scan_names);
  dataset.validate(scans);
  bool goals = !dataset.episodes().empty();
  for (const auto& e : dataset.episodes()) goals = goals && e.has_goal();
  const auto variant = evaluation::resolve_variant(o.variant, dataset, o.episodes);
  Model model = load_model(o.checkpoint, active_checkpoint);
  const auto observations = policy::build_observations(model.config().observations, data / "BBox", scans);
  if (observations.features->feature_size() != model.config().feature_size)
    throw policy::Error(o.checkpoint, "observations", "feature size differs from the checkpoint's");
  policy::check_observations(scans, *observations.features, dataset.episodes(), o.episodes);
  if (shard) std::printf("%s\n", shard_line(*shard, dataset, part).c_str());
  const auto start = std::chrono::steady_clock::now();
  std::vector<graph::EpisodeResult> results;
  std::optional<planners::ExplorationStats> stats;
  std::string beam_line;
  std::optional<BeamSpeaker> speaker;
  if (beam && !o.speaker.empty()) speaker = load_beam_speaker(o.speaker, data, scans);
  if (beam) {
    BeamSetup setup{&model, std::nullopt, *beam};
    if (model.agent) setup.exploration = beam_exploration(*active);
    double alpha = speaker ? o.alpha : 0.0;
    if (!o.alpha_from.empty()) {
      const auto chosen = sweep_on(o.alpha_from, setup, scans, *observations.features, o.batch, *speaker);
      alpha = chosen.alpha;
      std::printf("alpha %.2f: SR %.4f on %s (sweep of 0..1 by 0.01)\n", chosen.alpha, chosen.success_rate,
                  o.alpha_from.c_str());
    }
    if (!o.alpha_out.empty()) {
      detail::JsonWriter w;
      w.raw("{").key("alpha").num(alpha);
      if (!o.alpha_from.empty()) w.raw(", ").key("from").str(o.alpha_from);
      w.raw("}\n");
      graph::write_text_file_atomic(o.alpha_out, w.take());
    }
    results = run_beam(setup, scans, *observations.features, episodes, o, speaker ? &*speaker : nullptr,
                       alpha, beam_line);
  } else if (!active) {
    results =
        policy::run_follower(*model.follower, scans, *observations.features, episodes, o.batch, o.max_steps);
  } else {
    if (model.agent) model.agent->set_training(false);
    if (model.follower) model.follower->set_training(false);
    std::optional<planners::LookaheadExplorer> lookahead;
    if (model.follower) lookahead.emplace(*model.follower);
    planners::ExplorationPolicy& explorer =
        model.agent ? static_cast<planners::ExplorationPolicy&>(*model.agent) : *lookahead;
    planners::ActiveNavigator nav(scans, model.scorer(), explorer, *active, observations.features.get());
    const auto runs = nav.run_all(episodes, o.batch);
    for (const auto& run : runs) results.push_back(run.result);
    stats = planners::exploration_stats(runs, episodes, scans);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  evaluation::write_results(o.out, results);
  std::printf("%zu episodes in %.2f s (%.1f episodes/s) -> %s\n", results.size(), seconds,
              static_cast<double>(results.size()) / seconds, o.out.c_str());
  if (!beam_line.empty()) std::printf("%s\n", beam_line.c_str());
  if (stats) {
    stats->print(stdout);
    if (!o.stats.empty()) graph::write_text_file_atomic(o.stats, stats->to_json() + "\n");
  }
  if (goals) {
    // The variant is the whole file's, so that every shard's summary follows the same id rules.
    const evaluation::Evaluator ev(scans, part.episodes, {.variant = variant});
    const auto s = ev.evaluate(results, o.out).summary;
    std::printf("SR %.4f  SPL %.4f  NE %.3f  TL %.3f  OSR %.4f (%s rules, %zu scored)\n", s.success_rate,
                s.spl, s.nav_error, s.length, s.oracle_success_rate,
                std::string(avln::enum_name(variant)).c_str(), s.num_scored);
    return s;
  }
  return std::nullopt;
}

void add_run_command(CLI::App& app) {
  auto o = std::make_shared<RunCliOptions>();
  auto* cmd = add_learned_subcommand(app, "run");
  cmd->add_option("--checkpoint", o->checkpoint,
                  "follower or active-agent checkpoint (best.pt or checkpoint.pt of a run)")
      ->required();
  cmd->add_option("--data", o->data, "folder with connectivity/ and BBox/")->required();
  cmd->add_option("--episodes", o->episodes, "R2R-format file")->required();
  cmd->add_option("--out", o->out, "results JSON (official format)")->required();
  cmd->add_flag("--overwrite", o->overwrite, "replace existing --out and --stats files");
  cmd->add_option("--shard", o->shard,
                  "run only shard I of N (I from 1): contiguous blocks of the file's paths, each with "
                  "all its instructions, in file order, the first P mod N blocks one path longer (P paths, "
                  "N <= P); the N results files together are the unsharded run's (avln eval takes them "
                  "together); not with --stats")
      ->type_name("I/N");
  cmd->add_option("--batch", o->batch, "episodes per lock-step batch")->check(CLI::PositiveNumber);
  add_thread_options(cmd, &o->threads, &o->reproducible_threads);
  cmd->add_option("--max-steps", o->max_steps, "moves per episode");
  cmd->add_option("--variant", o->variant,
                  "evaluation id rules for the summary: auto (mp when every path has 3 instructions, else "
                  "envdrop) | mp | envdrop")
      ->check(CLI::IsMember({"auto", "mp", "envdrop"}));
  cmd->add_option("--explore", o->explore,
                  "explore before each move: " + enum_choices<planners::ExplorationGate>() +
                      " (default: learned for an active agent, the plain navigator for a follower)")
      ->check(CLI::IsMember({"learned", "all", "entropy", "teacher", "never"}));
  cmd->add_option("--explore-steps", o->explore_steps, "S: exploration viewpoints per direction at most");
  cmd->add_option("--mover", o->mover, "how the body walks the plan: " + enum_choices<planners::Mover>())
      ->check(CLI::IsMember({"lazy", "go-back", "released"}));
  cmd->add_option("--thresholds", o->thresholds,
                  "entropy gate, per navigation step; a trailing ... repeats the last (default: the released "
                  "notebook's)");
  cmd->add_flag("--drop-stop-step-exploration", o->drop_stop_step_exploration,
                "leave the exploration of the stopping step out of the walk (the released code)");
  cmd->add_option("--stats", o->stats, "write the exploration statistics (JSON)");
  auto* beam = cmd->add_option("--beam", o->beam,
                               "beam search (EnvDrop's route collection) for N routes per episode, then the "
                               "listener's best (or by --speaker); an active agent explores at each "
                               "expansion (--explore, --explore-steps); the results hold the search walk "
                               "too (honest TL)");
  cmd->add_option("--candidates-out", o->candidates_out,
                  "with --beam: write every route found (instr_id, path, listener mean, end) as JSON");
  cmd->add_option("--speaker", o->speaker,
                  "with --beam: rescore the routes, alpha * mean speaker + (1 - alpha) * mean listener "
                  "log-probability");
  auto* alpha = cmd->add_option("--alpha", o->alpha, "speaker weight in [0, 1] (default 0.5)");
  cmd->add_option("--alpha-from", o->alpha_from,
                  "R2R-format validation file: the alpha of best SR there (0..1 by 0.01); with --shard "
                  "every shard sweeps the whole file (the same alpha)");
  cmd->add_option("--alpha-out", o->alpha_out, "write the alpha used (JSON)");
  cmd->callback([o, beam, alpha] {
    o->beam_given = beam->count() > 0;
    o->alpha_given = alpha->count() > 0;
    run_checkpoint(*o);
  });
}

}  // namespace avln::cli
