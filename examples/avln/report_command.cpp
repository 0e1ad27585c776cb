// `avln report`: a static HTML page with the metrics of several results files side by side and their
// episodes, filterable, each with its plans (examples/avln/pictures/include/avln/pictures/html_report.hpp).
#include <fmt/format.h>

#include <avln/evaluation/evaluator.hpp>
#include <avln/evaluation/results.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/progress.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/pictures/html_report.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <unordered_map>

#include "commands.hpp"
#include "input_folder.hpp"
#include "output_path.hpp"
#include "results_name.hpp"

namespace avln::cli {
namespace {

struct ReportOptions {
  std::string connectivity;
  std::string episodes;
  std::vector<std::string> results;
  std::vector<std::string> names;
  std::string out;
  std::string variant = "mp";
  std::size_t max_episodes = 0;
  bool quiet = false;
  bool overwrite = false;
};

// The episode of an expected id; under mp rules an id "<path>_2" of a path with fewer instructions
// has none: it gets the path's first episode under that id, without an instruction.
graph::Episode episode_of(const std::string& id,
                          const std::unordered_map<std::string, const graph::Episode*>& by_id,
                          const std::unordered_map<long long, const graph::Episode*>& by_path) {
  if (const auto it = by_id.find(id); it != by_id.end()) return *it->second;
  const auto path_id = std::stoll(id.substr(0, id.rfind('_')));
  graph::Episode e = *by_path.at(path_id);
  e.instr_id = id;
  e.instruction.clear();
  return e;
}

void run_report(const ReportOptions& o) {
  refuse_existing_output(o.out, o.overwrite, "--out");
  if (o.results.empty()) throw avln::Error("", "RESULTS", "missing the results file argument(s)");
  if (!o.names.empty() && o.names.size() != o.results.size())
    throw avln::Error("", "--names",
                      fmt::format("{} names for {} results files", o.names.size(), o.results.size()));
  require_folder(o.connectivity, "--connectivity");
  const auto dataset = graph::Dataset::load(o.episodes);
  const auto scans = graph::ScanSet::load(o.connectivity, dataset.scans(), 0, graph::Distances::on_demand);
  const evaluation::Evaluator evaluator(scans, dataset.episodes(),
                                        {.variant = evaluation::parse_variant(o.variant)});

  std::vector<pictures::ReportRun> runs;
  for (std::size_t i = 0; i < o.results.size(); ++i) {
    pictures::ReportRun run{.name = o.names.empty() ? results_name(o.results[i]) : o.names[i],
                            .file = o.results[i]};
    run.results = evaluation::read_results(run.file);
    run.evaluation = evaluator.evaluate(run.results, o.results[i]);
    for (const auto& w : run.evaluation.warnings) std::fprintf(stderr, "avln: warning: %s\n", w.c_str());
    runs.push_back(std::move(run));
  }
  std::unordered_map<std::string, const graph::Episode*> by_id;
  std::unordered_map<long long, const graph::Episode*> by_path;
  for (const auto& e : dataset.episodes()) {
    by_id.emplace(e.instr_id, &e);
    by_path.emplace(e.path_id, &e);
  }
  std::vector<graph::Episode> episodes;
  for (const auto& id : evaluator.expected_ids()) {
    if (o.max_episodes && episodes.size() == o.max_episodes) break;
    episodes.push_back(episode_of(id, by_id, by_path));
  }
  const std::size_t listed = episodes.size();
  graph::Progress progress(std::cerr, graph::progress_style(stderr, o.quiet), "episodes", listed, 5.0);
  pictures::write_report({.scans = scans,
                          .episodes = std::move(episodes),
                          .runs = std::move(runs),
                          .subtitle = fmt::format("{}: {} episodes scored ({} rules), {} listed",
                                                  std::filesystem::path(o.episodes).filename().string(),
                                                  evaluator.expected_ids().size(), o.variant, listed),
                          .on_episode = [&](std::size_t done) { progress.update(done); }},
                         o.out);
  progress.finish();
  if (o.quiet) return;
  std::printf("%s: %zu episodes, %zu results file(s)\n",
              (std::filesystem::path(o.out) / "index.html").c_str(), listed, o.results.size());
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  auto* cmd =
      app.add_subcommand("report", "a static HTML report: metrics side by side, episodes with their plans");
  cmd->add_option("--connectivity", o->connectivity, "folder of <scan>_connectivity.json files")->required();
  cmd->add_option("--episodes", o->episodes, "R2R-format dataset file with the ground truth")->required();
  cmd->add_option("results", o->results, "results JSON files (.gz ok), one column each")->expected(1, -1);
  cmd->add_option("--names", o->names, "column names, one per results file (default: the file names)")
      ->delimiter(',');
  cmd->add_option("--out", o->out, "the report folder (index.html, pictures/)")->required();
  cmd->add_option("--variant", o->variant,
                  "id rules: mp (ids _0.._2, official) or envdrop (every instruction)")
      ->check(CLI::IsMember({"mp", "envdrop"}));
  cmd->add_option("--max-episodes", o->max_episodes, "list only the first N scored episodes (0 = all)");
  cmd->add_flag("--quiet", o->quiet, "no progress and no summary (errors and warnings only)");
  cmd->add_flag("--overwrite", o->overwrite, "replace an existing report folder");
  cmd->callback([o] { run_report(*o); });
}

}  // namespace avln::cli
