// `avln eval`: the official R2R evaluation (MP or EnvDrop id rules) of a results file, or of the shards'
// files of one run together, with nDTW/SDTW/CLS.
#include <avln/evaluation/error.hpp>
#include <avln/evaluation/evaluator.hpp>
#include <avln/evaluation/report.hpp>
#include <avln/evaluation/results.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/scan_set.hpp>
#include <cstdio>
#include <future>
#include <memory>
#include <unordered_set>

#include "commands.hpp"
#include "input_folder.hpp"
#include "output_path.hpp"
#include "results_files.hpp"

namespace avln::cli {
namespace {

struct EvalOptions {
  std::string connectivity;
  std::vector<std::string> episodes;
  std::vector<std::string> results;  // several: the shards of one run, scored as one (results_files.hpp)
  std::string variant = "mp";
  std::string per_item;
  bool no_dedupe = false;
  bool allow_jumps = false;
  bool json = false;
  bool overwrite = false;
};

void print_table(const evaluation::Summary& s, const EvalOptions& o, const std::string& source) {
  std::printf("%s: %zu episodes scored (%s rules%s)\n", source.c_str(), s.num_scored, o.variant.c_str(),
              o.no_dedupe ? ", nDTW/CLS without de-duplication" : "");
  for (const auto& field : evaluation::summary_fields())
    std::printf("  %-28s %10.6f\n", std::string(field.label).c_str(), s.*field.value);
}

// The merged files scored as one; a trajectory's error names its own file.
evaluation::Evaluation evaluate(const evaluation::Evaluator& evaluator, const MergedResults& merged,
                                const std::vector<std::string>& files) {
  try {
    return evaluator.evaluate(merged.results, merged.source);
  } catch (const evaluation::Error&) {
    if (files.size() < 2) throw;
    // Found again with each entry's own file (scored as evaluate() scores it: first occurrences of
    // expected ids); a missing id is the merged set's error.
    std::unordered_set<std::string> expected(evaluator.expected_ids().begin(),
                                             evaluator.expected_ids().end());
    for (std::size_t i = 0; i < merged.results.size(); ++i) {
      const auto& r = merged.results[i];
      if (expected.erase(r.instr_id)) evaluator.score(r.instr_id, r.trajectory, files[merged.file_of[i]]);
    }
    throw;
  }
}

void run_eval(EvalOptions o) {
  // `--episodes A B RESULTS`: the greedy --episodes list swallows the positional RESULTS.
  // Several results files go before --episodes or after "--".
  if (o.results.empty() && o.episodes.size() >= 2) {
    o.results = {o.episodes.back()};
    o.episodes.pop_back();
  }
  if (o.results.empty()) throw evaluation::Error("", "RESULTS", "missing the results file argument");
  refuse_existing_output(o.per_item, o.overwrite, "--per-item");
  require_folder(o.connectivity, "--connectivity");
  // The results files are read while the episodes and scans load; their errors still come after theirs.
  auto read = std::async(std::launch::async, [&o] { return read_results_files(o.results); });
  std::vector<graph::Episode> episodes;
  std::vector<std::string> scan_names;
  std::unordered_set<std::string> seen;
  for (const auto& file : o.episodes) {
    const auto data = graph::Dataset::load(file);
    for (const auto& name : data.scans()) {
      if (seen.insert(name).second) scan_names.push_back(name);
    }
    episodes.insert(episodes.end(), data.episodes().begin(), data.episodes().end());
  }
  // The evaluator reads the distance rows of the viewpoints it scores only.
  const auto scans = graph::ScanSet::load(o.connectivity, scan_names, 0, graph::Distances::on_demand);
  const evaluation::Evaluator evaluator(scans, episodes,
                                        {.variant = evaluation::parse_variant(o.variant),
                                         .dedupe = !o.no_dedupe,
                                         .allow_jumps = o.allow_jumps});
  const auto merged = merge_results(o.results, read.get(), episodes);
  const auto out = evaluate(evaluator, merged, o.results);
  for (const auto& warning : out.warnings) std::fprintf(stderr, "avln: warning: %s\n", warning.c_str());
  if (!o.per_item.empty()) evaluation::write_per_item(o.per_item, out.episodes);
  if (o.json) {
    std::printf("%s\n", evaluation::summary_to_json(out.summary).c_str());
  } else {
    print_table(out.summary, o, merged.source);
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  auto* cmd = app.add_subcommand(
      "eval", "score a results file (or a run's shards together): SR, OSR, NE, TL, SPL, nDTW, SDTW, CLS");
  cmd->add_option("--connectivity", options->connectivity, "folder of <scan>_connectivity.json files")
      ->required();
  cmd->add_option("--episodes", options->episodes, "R2R-format dataset file(s) with the ground truth")
      ->required()
      ->expected(1, -1);
  cmd->add_option("results", options->results,
                  "results JSON (.gz ok): list of {instr_id, trajectory} or dict; several (the shards of "
                  "avln run --shard, before --episodes or after --) are merged and scored as one, in the "
                  "episodes' order, an id in two files being an error")
      ->expected(1, -1);
  cmd->add_option("--variant", options->variant,
                  "id rules: mp (ids _0.._2, official) or envdrop (every instruction)")
      ->check(CLI::IsMember({"mp", "envdrop"}));
  cmd->add_option("--per-item", options->per_item, "write per-episode metrics (JSON list, .gz ok)");
  cmd->add_flag("--overwrite", options->overwrite, "replace an existing --per-item file");
  cmd->add_flag("--no-dedupe", options->no_dedupe, "nDTW/CLS on every trajectory entry, repeats included");
  cmd->add_flag("--allow-jumps", options->allow_jumps, "charge a non-adjacent move its geodesic length");
  cmd->add_flag("--json", options->json,
                "print the summary as JSON (the metrics-file object) instead of the table");
  cmd->callback([options] { run_eval(*options); });
}

}  // namespace avln::cli
