// `avln demo`: the main job. On a world folder in the real formats (by default the embedded
// synthetic world, generated on first use), prints the graph statistics, runs the baseline agents on
// the validation splits and prints their official metrics side by side.
#include <avln/evaluation/comparison_table.hpp>
#include <avln/evaluation/results.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/graph_stats.hpp>
#include <avln/planners/baseline_agents.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "input_folder.hpp"
#include "learned_commands.hpp"
#ifdef AVLN_WITH_POLICY
#include "follower_jobs.hpp"
#endif

namespace avln::cli {
namespace {

struct DemoOptions {
  std::string out = "out/demo";
  std::string world;
  std::uint64_t seed = 1;
  long long follower_iterations = 1500;  // 0: baselines only
};

void print_world(const graph::ScanSet& scans) {
  std::vector<graph::GraphStats> per_scan;
  for (std::size_t i = 0; i < scans.size(); ++i)
    per_scan.push_back(graph::compute_stats(scans.scan_at(i), scans.paths_at(i)));
  const auto t = graph::combine_stats(per_scan);
  std::printf("world %s: %zu scans, %zu viewpoints, %zu edges, mean degree %.2f, median edge %.2f m\n",
              scans.directory().string().c_str(), scans.size(), t.nodes, t.edges, t.mean_degree(),
              t.edge_length_quantile(0.5));
}

#ifdef AVLN_WITH_POLICY
// Trains the EnvDrop follower by imitation on the world's train split for a few minutes on one
// thread, then adds its rows (best checkpoint by val_seen SR) to the table.
void train_and_run_follower(const DemoOptions& o, const std::filesystem::path& world,
                            std::vector<evaluation::ComparisonRow>& rows) {
  const std::filesystem::path out = o.out;
  TrainCliOptions train;
  train.data = world.string();
  train.train = {(world / "R2R" / "R2R_train.json").string()};
  train.val = {(world / "R2R" / "R2R_val_seen.json").string()};
  train.out = (out / "follower").string();
  train.iters = o.follower_iterations;
  train.val_every = std::max(1LL, o.follower_iterations / 6);
  train.feedback = "teacher";
  train.seed = o.seed;
  train.overwrite = true;
  std::printf("training the follower (%lld iterations, imitation; progress below)\n", train.iters);
  train_follower(train);
  for (const std::string split : {"val_seen", "val_unseen"}) {
    RunCliOptions run;
    run.checkpoint = (out / "follower" / "best.pt").string();
    run.data = world.string();
    run.episodes = (world / "R2R" / ("R2R_" + split + ".json")).string();
    run.out = (out / "results" / ("follower_" + split + ".json")).string();
    run.overwrite = true;  // the demo's folder is its own: each demo replaces the last one's results
    if (const auto summary = run_checkpoint(run)) rows.push_back({"follower", split, *summary});
  }
}
#endif

void run_demo(const DemoOptions& o) {
  const std::filesystem::path out = o.out;
  const std::filesystem::path world = o.world.empty() ? out / "world" : std::filesystem::path(o.world);
  if (o.world.empty() && !std::filesystem::exists(world / "connectivity" / "scans.txt")) {
    const auto synthetic = graph::SyntheticWorld::generate({});
    synthetic.write(world);
    std::printf("generated the default synthetic world (seed %llu) in %s\n",
                static_cast<unsigned long long>(graph::SyntheticWorldOptions{}.seed), world.string().c_str());
  }
  if (!o.world.empty()) require_folder(o.world, "--world");
  const auto scans = graph::ScanSet::load(world / "connectivity");
  print_world(scans);
  std::vector<evaluation::ComparisonRow> rows;
  for (const std::string split : {"val_seen", "val_unseen"}) {
    const auto file = world / "R2R" / ("R2R_" + split + ".json");
    if (!std::filesystem::exists(file)) continue;
    const auto dataset = graph::Dataset::load(file);
    dataset.validate(scans);
    const evaluation::Evaluator evaluator(scans, dataset.episodes());
    for (const auto kind :
         {planners::BaselineKind::stop, planners::BaselineKind::shortest, planners::BaselineKind::random}) {
      const auto results = planners::run_baseline(kind, scans, dataset.episodes(), o.seed);
      const std::string name(avln::enum_name(kind));
      evaluation::write_results(out / "results" / (name + "_" + split + ".json"), results);
      rows.push_back({name, split, evaluator.evaluate(results, file.string()).summary});
    }
  }
#ifdef AVLN_WITH_POLICY
  if (o.follower_iterations > 0) train_and_run_follower(o, world, rows);
#else
  if (o.follower_iterations > 0)
    std::printf("the follower is not built (this build has no libtorch): baselines only\n");
#endif
  std::fputs(evaluation::comparison_table(rows).c_str(), stdout);
  std::printf("results in %s\n", (out / "results").string().c_str());
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  auto* cmd = add_learned_subcommand(app, "demo");
  cmd->add_option("--out", options->out, "output folder (world, results)");
  cmd->add_option("--world", options->world, "use this world folder (connectivity/, R2R/R2R_*.json) instead");
  cmd->add_option("--seed", options->seed, "seed of the random agent and of the follower's training");
  cmd->add_option("--follower-iterations", options->follower_iterations,
                  "imitation iterations of the follower (0: baselines only; needs the libtorch build)");
  cmd->callback([options] { run_demo(*options); });
}

}  // namespace avln::cli
