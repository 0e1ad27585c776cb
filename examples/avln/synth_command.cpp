// `avln synth`: generates a synthetic world in the real file formats and prints a summary; with
// --stats (or --stats-of DIR for any data folder, e.g. the real one) prints its statistics table.
#include <fmt/format.h>

#include <avln/graph/data/world_stats.hpp>
#include <avln/graph/error.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <memory>

#include "commands.hpp"
#include "output_path.hpp"

namespace avln::cli {

void add_synth_command(CLI::App& app) {
  struct Args {
    graph::SyntheticWorldOptions options;
    std::string out;
    bool overwrite = false;
    bool stats = false;
    std::vector<std::string> stats_of;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("synth", "generate a synthetic world (connectivity, BBox, R2R, geometry)");
  auto& o = args->options;
  cmd->add_option("--out", args->out, "output folder (mirrors the shared data layout)");
  cmd->add_option("--seed", o.seed, "random seed (same seed, same bytes)")->capture_default_str();
  cmd->add_option("--houses", o.houses, "houses in all")->capture_default_str();
  cmd->add_option("--unseen", o.unseen_houses, "held-out houses (val_unseen, test)")->capture_default_str();
  cmd->add_option("--paths-per-house", o.train_paths_per_house, "training paths per training house")
      ->capture_default_str();
  cmd->add_option("--val-seen-per-house", o.val_seen_paths_per_house, "val_seen paths per training house")
      ->capture_default_str();
  cmd->add_option("--val-unseen-per-house", o.val_unseen_paths_per_house,
                  "val_unseen paths per held-out house")
      ->capture_default_str();
  cmd->add_option("--test-per-house", o.test_paths_per_house, "test paths per held-out house")
      ->capture_default_str();
  cmd->add_option("--instructions", o.instructions_per_path, "instructions per path")->capture_default_str();
  cmd->add_option("--min-rooms", o.min_rooms, "fewest rooms per house")->capture_default_str();
  cmd->add_option("--max-rooms", o.max_rooms, "most rooms per house")->capture_default_str();
  cmd->add_option("--two-floor-fraction", o.two_floor_fraction, "share of houses with an upper floor")
      ->capture_default_str();
  cmd->add_option("--spacing", o.viewpoint_spacing, "metres between viewpoints in a room")
      ->capture_default_str();
  cmd->add_option("--max-edge", o.max_edge_length, "longest navigation edge (m)")->capture_default_str();
  cmd->add_flag("--stats", args->stats, "also print the statistics of the generated world");
  cmd->add_flag("--overwrite", args->overwrite, "replace an existing world folder");
  cmd->add_option("--stats-of", args->stats_of, "print the statistics of these data folders (no generation)");
  cmd->callback([args] {
    std::vector<std::pair<std::string, graph::WorldStats>> columns;
    if (!args->stats_of.empty()) {
      for (const auto& dir : args->stats_of) columns.push_back({dir, graph::compute_world_stats(dir)});
      fmt::print("{}", graph::format_world_stats(columns));
      return;
    }
    if (args->out.empty()) throw graph::Error("avln synth", "--out", "an output folder is required");
    refuse_existing_output(args->out, args->overwrite, "--out");
    const auto world = graph::SyntheticWorld::generate(args->options);
    world.write(args->out);
    const auto& s = world.summary();
    fmt::print("houses {} ({} training, {} held out), viewpoints {}, edges {}, objects {}\n", s.houses,
               s.houses - s.unseen_houses, s.unseen_houses, s.viewpoints, s.edges, s.objects);
    for (const auto& [split, paths] : s.paths)
      fmt::print("{}: {} paths, {} instructions\n", split, paths, s.instructions.at(split));
    fmt::print("written to {}\n", args->out);
    if (args->stats) {
      columns.push_back({"synthetic", graph::compute_world_stats(args->out)});
      fmt::print("{}", graph::format_world_stats(columns));
    }
  });
}

}  // namespace avln::cli
