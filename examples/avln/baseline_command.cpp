// `avln baseline`: runs the stop, shortest-path or random agent over an R2R-format file and writes an
// official-format results file.
#include <avln/evaluation/results.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/planners/baseline_agents.hpp>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "input_folder.hpp"
#include "output_path.hpp"
#include "shard.hpp"

namespace avln::cli {
namespace {

struct BaselineOptions {
  std::string agent = "shortest";
  std::string connectivity;
  std::string episodes;
  std::string out;
  std::uint64_t seed = 1;
  bool overwrite = false;
  std::string shard;  // "I/N" (shard.hpp); empty: every episode
};

void run_baseline_command(const BaselineOptions& o) {
  const auto kind = planners::parse_baseline_kind(o.agent);
  const auto shard = o.shard.empty() ? std::nullopt : std::optional<Shard>(parse_shard(o.shard));
  refuse_existing_output(o.out, o.overwrite, "--out");
  require_folder(o.connectivity, "--connectivity");
  const auto dataset = graph::Dataset::load(o.episodes);
  const auto scans = graph::ScanSet::load(o.connectivity, dataset.scans());
  dataset.validate(scans);
  const auto part = shard_episodes(dataset, shard, o.episodes);
  if (shard) std::printf("%s\n", shard_line(*shard, dataset, part).c_str());
  // The random agent skips the draws of the episodes before the shard: its trajectories are the
  // unsharded run's.
  const auto results = planners::run_baseline(kind, scans, part.episodes, o.seed, part.first);
  evaluation::write_results(o.out, results);
  std::printf("%s agent: %zu trajectories written to %s\n", o.agent.c_str(), results.size(), o.out.c_str());
}

}  // namespace

void add_baseline_command(CLI::App& app) {
  auto options = std::make_shared<BaselineOptions>();
  auto* cmd = app.add_subcommand("baseline", "run a baseline agent (stop, shortest, random) on an R2R file");
  cmd->add_option("--agent", options->agent, "stop | shortest | random")->required();
  cmd->add_option("--connectivity", options->connectivity, "folder of <scan>_connectivity.json files")
      ->required();
  cmd->add_option("--episodes", options->episodes, "R2R-format file")->required();
  cmd->add_option("--out", options->out, "results file to write (.gz compresses)")->required();
  cmd->add_flag("--overwrite", options->overwrite, "replace an existing output");
  cmd->add_option("--seed", options->seed, "seed of the random agent");
  cmd->add_option("--shard", options->shard,
                  "only shard I of N (I from 1), split as avln run --shard splits (contiguous blocks "
                  "of paths in file order); the random agent's shards are the unsharded run's trajectories")
      ->type_name("I/N");
  cmd->callback([options] { run_baseline_command(*options); });
}

}  // namespace avln::cli
