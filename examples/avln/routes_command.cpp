// `avln routes sample|stats`: R2R-protocol route sampling (augmentation, pre-exploration) and route
// file statistics side by side.
#include <fmt/format.h>

#include <algorithm>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/io.hpp>
#include <avln/graph/progress.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/route_sampler.hpp>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "commands.hpp"
#include "input_folder.hpp"
#include "output_path.hpp"

namespace avln::cli {
namespace {

namespace fs = std::filesystem;

struct SampleOptions {
  std::string connectivity;
  std::string scans = "all";
  std::string r2r;
  std::string preset;
  std::string out;
  std::vector<std::string> exclude;
  std::vector<std::string> match;
  bool no_match = false;
  std::optional<long long> count;  // every candidate when not given
  std::uint64_t seed = 0;
  long long first_path_id = 0;
  planners::RouteBounds bounds;
  bool quiet = false;
  bool overwrite = false;
};

std::vector<std::string> scans_of_r2r(const fs::path& file) { return graph::Dataset::load(file).scans(); }

// "all", a text file with one scan name per line, or an R2R-format JSON file (its scans).
std::vector<std::string> resolve_scans(const std::string& spec, const fs::path& connectivity) {
  if (spec == "all") return graph::list_scans(connectivity);
  if (fs::path(spec).extension() == ".json" || spec.ends_with(".json.gz")) return scans_of_r2r(spec);
  std::vector<std::string> names;
  std::istringstream lines(graph::read_text_file(spec));
  for (std::string line; std::getline(lines, line);) {
    line.erase(std::remove_if(line.begin(), line.end(), [](unsigned char c) { return std::isspace(c); }),
               line.end());
    if (!line.empty()) names.push_back(line);
  }
  return names;
}

void run_sample(SampleOptions o) {
  refuse_existing_output(o.out, o.overwrite, "--out");
  const auto started = std::chrono::steady_clock::now();
  if (o.count && *o.count <= 0)
    throw planners::Error("avln routes sample", "--count",
                          "must be a positive number of routes, got " + std::to_string(*o.count));
  require_folder(o.connectivity, "--connectivity");
  const fs::path r2r = o.r2r.empty() ? fs::path(o.connectivity).parent_path() / "R2R" : fs::path(o.r2r);
  std::vector<std::string> names;
  if (o.preset == "augment") {
    names = scans_of_r2r(r2r / "R2R_train.json");
    if (o.match.empty() && !o.no_match) o.match.push_back((r2r / "R2R_train.json").string());
    for (const char* split : {"R2R_train.json", "R2R_val_seen.json", "R2R_val_unseen.json"})
      if (fs::exists(r2r / split)) o.exclude.push_back((r2r / split).string());
  } else {
    if (o.preset == "pre-explore")
      for (const auto& entry : fs::directory_iterator(r2r))
        if (entry.path().extension() == ".json") o.exclude.push_back(entry.path().string());
    names = resolve_scans(o.scans, o.connectivity);
  }
  if (names.empty()) throw planners::Error(o.scans, "scan list", "empty: name at least one scan");
  planners::RouteExclusions exclusions;
  for (const auto& file : o.exclude) exclusions.add_file(file);
  const auto scans = graph::ScanSet::load(o.connectivity, names);
  const std::size_t count = o.count ? static_cast<std::size_t>(*o.count) : planners::kAllRoutes;
  graph::Progress progress(std::cerr, graph::progress_style(stderr, o.quiet), "scan steps", 2 * names.size(),
                           5.0);
  planners::RouteSamplerOptions options{o.bounds, o.seed, std::nullopt,
                                        [&](std::size_t done, std::size_t) { progress.update(done); }};
  if (!o.match.empty()) {
    const std::vector<fs::path> files(o.match.begin(), o.match.end());
    options.match = planners::RouteDistribution::load(files);
  }
  const auto sample = planners::sample_routes(scans, names, count, exclusions, options);
  progress.finish(fmt::format("{} routes", sample.routes.size()));
  graph::write_text_file_atomic(o.out, planners::routes_json(scans, sample.routes, o.first_path_id));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (o.count && sample.short_of_request())
    std::fprintf(stderr, "avln: warning: %zu routes requested, the scans supply only %zu: wrote them all\n",
                 sample.requested, sample.available);
  if (o.quiet) return;
  std::string matched = o.match.empty() ? "uniform" : "matching";
  for (const auto& file : o.match) matched += " " + fs::path(file).filename().string();
  std::printf("wrote %zu routes over %zu scans to %s (%zu excluded routes, %zu candidates, %s) in %.2f s\n",
              sample.routes.size(), names.size(), o.out.c_str(), exclusions.size(), sample.available,
              matched.c_str(), seconds);
}

void run_stats(const std::vector<std::string>& files) {
  std::vector<planners::RouteStats> stats;
  std::set<std::size_t> edges;
  for (const auto& f : files) {
    stats.push_back(planners::route_stats(graph::Dataset::load(f).paths()));
    for (auto [e, n] : stats.back().edges) edges.insert(e);
  }
  std::printf("%-14s", "");
  for (const auto& f : files) std::printf(" %16s", fs::path(f).filename().string().substr(0, 16).c_str());
  std::printf("\n%-14s", "routes");
  for (const auto& s : stats) std::printf(" %16zu", s.routes);
  for (std::size_t e : edges) {
    std::printf("\n%-14s", fmt::format("edges {}", e).c_str());
    for (const auto& s : stats) {
      std::size_t n = 0;
      for (auto [k, c] : s.edges)
        if (k == e) n = c;
      std::printf(" %15.1f%%",
                  s.routes ? 100.0 * static_cast<double>(n) / static_cast<double>(s.routes) : 0.0);
    }
  }
  const char* labels[] = {"length q1 (m)", "length median", "length q3 (m)"};
  for (int q = 0; q < 3; ++q) {
    std::printf("\n%-14s", labels[q]);
    for (const auto& s : stats) {
      if (s.with_distance) {
        std::printf(" %16.2f", s.quartiles[q]);
      } else {
        std::printf(" %16s", "-");
      }
    }
  }
  std::printf("\n");
}

}  // namespace

void add_routes_command(CLI::App& app) {
  auto* routes = app.add_subcommand("routes", "sample R2R-protocol routes, compare route files");
  routes->require_subcommand(1);

  auto o = std::make_shared<SampleOptions>();
  auto* sample = routes->add_subcommand("sample", "sample start/goal shortest-path routes in R2R format");
  sample->add_option("--connectivity", o->connectivity, "connectivity folder")->required();
  sample->add_option("--scans", o->scans, "all, a file of scan names, or an R2R JSON file (its scans)");
  sample->add_option_function<long long>(
      "--count", [o](long long count) { o->count = count; }, "routes to sample (default: every candidate)");
  sample->add_option("--out", o->out, "output R2R JSON (.gz compresses)")->required();
  sample->add_option("--seed", o->seed, "random seed");
  sample->add_option("--exclude", o->exclude, "R2R files whose (scan, start, goal) are never sampled");
  auto* match = sample->add_option(
      "--match", o->match,
      "R2R files whose (edges, length decile) histogram the sample follows (augment: R2R_train.json)");
  sample->add_flag("--no-match", o->no_match, "uniform sampling, also with --preset augment")
      ->excludes(match);
  sample->add_option("--min-edges", o->bounds.min_edges, "fewest edges (4)");
  sample->add_option("--max-edges", o->bounds.max_edges, "most edges (6)");
  sample->add_option("--min-length", o->bounds.min_length, "shortest route in metres (5)");
  sample->add_option("--first-path-id", o->first_path_id, "path_id of the first route (0)");
  sample->add_flag("--quiet", o->quiet, "no progress and no summary (errors and warnings only)");
  sample->add_flag("--overwrite", o->overwrite, "replace an existing output");
  sample->add_option("--r2r", o->r2r, "R2R folder for presets (default: <connectivity>/../R2R)");
  sample
      ->add_option("--preset", o->preset,
                   "augment: the train scans, excluding train/val routes, matching train; pre-explore: "
                   "--scans, excluding "
                   "every R2R file's routes")
      ->check(CLI::IsMember({"augment", "pre-explore"}));
  sample->callback([o] { run_sample(*o); });

  auto files = std::make_shared<std::vector<std::string>>();
  auto* stats =
      routes->add_subcommand("stats", "edges histogram and length quartiles of route files, side by side");
  stats->add_option("files", *files, "R2R-format files")->required();
  stats->callback([files] { run_stats(*files); });
}

}  // namespace avln::cli
