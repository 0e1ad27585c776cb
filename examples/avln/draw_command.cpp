// `avln draw`: the top-down plan of one episode (graph, ground truth, the agent's trajectory from a
// results file) as SVG or PNG (examples/avln/pictures/include/avln/pictures/episode_plan.hpp).
#include <avln/evaluation/results.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/pictures/episode_plan.hpp>
#include <avln/pictures/picture_file.hpp>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "input_folder.hpp"
#include "output_path.hpp"
#include "results_name.hpp"

namespace avln::cli {
namespace {

struct DrawOptions {
  std::string connectivity;
  std::string episodes;
  std::string results;
  std::string instr_id;
  std::string out;
  std::string label;
  bool overwrite = false;
};

void run_draw(const DrawOptions& o) {
  pictures::picture_format(o.out, "--out");  // an unsupported extension fails before anything is read
  refuse_existing_output(o.out, o.overwrite, "--out");
  require_folder(o.connectivity, "--connectivity");
  const auto dataset = graph::Dataset::load(o.episodes);
  const graph::Episode* episode = nullptr;
  for (const auto& e : dataset.episodes())
    if (e.instr_id == o.instr_id) episode = &e;
  if (!episode) throw avln::Error(o.episodes, "instr_id " + o.instr_id, "no such episode");
  if (!episode->has_goal())
    throw avln::Error(o.episodes, "instr_id " + o.instr_id, "episode has no goal (test split)");
  graph::Trajectory trajectory;
  if (!o.results.empty()) {
    bool found = false;
    for (auto& r : evaluation::read_results(o.results))
      if (r.instr_id == o.instr_id) {
        trajectory = std::move(r.trajectory);
        found = true;
        break;
      }
    if (!found) throw avln::Error(o.results, "instr_id " + o.instr_id, "no trajectory for this episode");
  }
  const auto scans = graph::ScanSet::load(o.connectivity, {episode->scan}, 1, graph::Distances::on_demand);
  const auto picture =
      pictures::episode_plan(scans.scan(episode->scan), *episode,
                             {.trajectory = o.results.empty() ? nullptr : &trajectory,
                              .trajectory_label = o.label.empty() ? results_name(o.results) : o.label,
                              .source = o.results,
                              .paths = &scans.paths(episode->scan)});
  pictures::write_picture(picture, o.out);
  std::printf("%s: %s (scan %s)\n", o.out.c_str(), o.instr_id.c_str(), episode->scan.c_str());
}

}  // namespace

void add_draw_command(CLI::App& app) {
  auto o = std::make_shared<DrawOptions>();
  auto* cmd =
      app.add_subcommand("draw", "draw an episode's plan: graph, ground truth, trajectory (SVG or PNG)");
  cmd->add_option("--connectivity", o->connectivity, "folder of <scan>_connectivity.json files")->required();
  cmd->add_option("--episodes", o->episodes, "R2R-format dataset file with the episode")->required();
  cmd->add_option("--results", o->results, "results JSON (.gz ok) with the agent's trajectory");
  cmd->add_option("--instr-id", o->instr_id, "the episode, <path_id>_<k>")->required();
  cmd->add_option("--label", o->label,
                  "the trajectory's name in the legend (default: the results file name)");
  cmd->add_option("--out", o->out, "the picture: .svg, or .png (cairo)")->required();
  cmd->add_flag("--overwrite", o->overwrite, "replace an existing output");
  cmd->callback([o] { run_draw(*o); });
}

}  // namespace avln::cli
