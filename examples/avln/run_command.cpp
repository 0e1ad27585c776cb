// `avln run`: a trained follower (checkpoint) on R2R-format episodes, writing official results.
#include <algorithm>
#include <avln/evaluation/error.hpp>
#include <avln/evaluation/evaluator.hpp>
#include <avln/evaluation/results.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/instruction_encoder.hpp>
#include <avln/policy/observation_spec.hpp>
#include <avln/policy/runtime.hpp>
#include <avln/policy/trainer.hpp>
#include <avln/policy/training_run.hpp>
#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "follower_jobs.hpp"
#include "learned_commands.hpp"

namespace avln::cli {
namespace {

// The id rules the episodes fit. MP's rules score "<path_id>_0".."_2" of every path, so they fit R2R's
// three instructions per path; with any other count "auto" scores every instruction (EnvDrop's rules)
// and an explicit "mp" is refused before the run.
evaluation::Variant scoring_variant(const graph::Dataset& dataset, const RunCliOptions& o) {
  const auto& paths = dataset.paths();
  const auto odd =
      std::find_if(paths.begin(), paths.end(), [](const auto& p) { return p.instructions.size() != 3; });
  if (o.variant == "auto") return odd == paths.end() ? evaluation::Variant::mp : evaluation::Variant::envdrop;
  const auto variant = evaluation::parse_variant(o.variant);
  if (variant == evaluation::Variant::mp && odd != paths.end())
    throw evaluation::Error(o.episodes, "path_id " + std::to_string(odd->path_id),
                            std::to_string(odd->instructions.size()) +
                                " instruction(s), but MP's rules score ids _0.._2 of every path (use "
                                "--variant auto or envdrop)");
  return variant;
}

}  // namespace

std::optional<evaluation::Summary> run_follower(const RunCliOptions& o) {
  policy::configure_process_runtime(o.threads);
  const std::filesystem::path data = o.data;
  const auto dataset = graph::Dataset::load(o.episodes);
  const auto scans = graph::ScanSet::load(data / "connectivity", dataset.scans());
  dataset.validate(scans);
  bool goals = !dataset.episodes().empty();
  for (const auto& e : dataset.episodes()) goals = goals && e.has_goal();
  const auto variant = scoring_variant(dataset, o);
  // Load once to read the config, then again with the encoder of the stored vocabulary.
  auto follower = policy::Follower::load(o.checkpoint, {});
  auto vocabulary = policy::follower_vocabulary(follower.config(), o.checkpoint);
  follower = policy::Follower::load(
      o.checkpoint, policy::vocabulary_encoder(
                        vocabulary, static_cast<std::size_t>(follower.config().max_instruction_length)));
  const auto observations = policy::build_observations(follower.config().observations, data / "BBox", scans);
  if (observations.features->feature_size() != follower.config().feature_size)
    throw policy::Error(o.checkpoint, "observations", "feature size differs from the follower's");
  policy::check_observations(scans, *observations.features, dataset.episodes(), o.episodes);
  const auto start = std::chrono::steady_clock::now();
  const auto results =
      policy::run_follower(follower, scans, *observations.features, dataset.episodes(), o.batch, o.max_steps);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  evaluation::write_results(o.out, results);
  std::printf("%zu episodes in %.2f s (%.1f episodes/s) -> %s\n", results.size(), seconds,
              static_cast<double>(results.size()) / seconds, o.out.c_str());
  if (goals) {
    const evaluation::Evaluator ev(scans, dataset.episodes(), {.variant = variant});
    const auto s = ev.evaluate(results, o.out).summary;
    const std::string rules(avln::enum_name(variant));
    std::printf("SR %.4f  SPL %.4f  NE %.3f  TL %.3f  OSR %.4f (%s rules, %zu scored)\n", s.success_rate,
                s.spl, s.nav_error, s.length, s.oracle_success_rate, rules.c_str(), s.num_scored);
    return s;
  }
  return std::nullopt;
}

void add_run_command(CLI::App& app) {
  auto o = std::make_shared<RunCliOptions>();
  auto* cmd = add_learned_subcommand(app, "run");
  cmd->add_option("--checkpoint", o->checkpoint, "follower checkpoint (best.pt or checkpoint.pt of a run)")
      ->required();
  cmd->add_option("--data", o->data, "folder with connectivity/ and BBox/")->required();
  cmd->add_option("--episodes", o->episodes, "R2R-format file")->required();
  cmd->add_option("--out", o->out, "results JSON (official format)")->required();
  cmd->add_option("--batch", o->batch, "episodes per lock-step batch")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", o->threads, "libtorch CPU threads")->check(CLI::PositiveNumber);
  cmd->add_option("--max-steps", o->max_steps, "moves per episode");
  cmd->add_option("--variant", o->variant,
                  "evaluation id rules for the summary: auto (mp when every path has 3 instructions, else "
                  "envdrop) | mp | envdrop")
      ->check(CLI::IsMember({"auto", "mp", "envdrop"}));
  cmd->callback([o] { run_follower(*o); });
}

}  // namespace avln::cli
