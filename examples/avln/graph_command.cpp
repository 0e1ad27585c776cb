// `avln graph stats`: per-scan and total statistics of the navigation graphs.
#include <fmt/format.h>

#include <avln/detail/json.hpp>
#include <avln/graph/graph_stats.hpp>
#include <avln/graph/scan_set.hpp>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "input_folder.hpp"

namespace avln::cli {
namespace {

struct GraphStatsOptions {
  std::string connectivity;
  std::vector<std::string> scans;
  bool json = false;
  bool per_scan = false;
};

void write_stats_json(detail::JsonWriter& w, const graph::GraphStats& s) {
  w.raw("{").key("name").str(s.name);
  w.raw(", ").key("viewpoints").num(s.viewpoints);
  w.raw(", ").key("included").num(s.included);
  w.raw(", ").key("nodes").num(s.nodes);
  w.raw(", ").key("edges").num(s.edges);
  w.raw(", ").key("components").num(s.components);
  w.raw(", ").key("isolated").num(s.isolated);
  w.raw(", ").key("mean_degree").num(s.mean_degree());
  w.raw(", ").key("degree_histogram").raw("{");
  bool first = true;
  for (auto [degree, count] : s.degree_histogram) {
    if (!first) w.raw(", ");
    first = false;
    w.key(std::to_string(degree)).num(count);
  }
  w.raw("}, ").key("edge_length").raw("{");
  const std::pair<const char*, double> quantiles[] = {
      {"min", 0.0}, {"p5", 0.05}, {"p25", 0.25}, {"median", 0.5}, {"p75", 0.75}, {"p95", 0.95}, {"max", 1.0}};
  for (std::size_t i = 0; i < std::size(quantiles); ++i) {
    if (i) w.raw(", ");
    w.key(quantiles[i].first).num(s.edge_length_quantile(quantiles[i].second));
  }
  double sum = 0;
  for (double l : s.edge_lengths) sum += l;
  w.raw(", ").key("mean").num(s.edge_lengths.empty() ? 0.0
                                                     : sum / static_cast<double>(s.edge_lengths.size()));
  w.raw("}, ").key("diameter").num(s.diameter);
  w.raw(", ").key("mean_distance").num(s.mean_distance).raw("}");
}

void print_table(const std::vector<graph::GraphStats>& rows, const graph::GraphStats& total, bool per_scan) {
  std::printf("%-14s %6s %6s %6s %6s %5s %4s %6s %7s %7s %7s %8s %8s\n", "scan", "vps", "incl", "nodes",
              "edges", "comp", "iso", "deg", "len.p5", "len.med", "len.p95", "diameter", "mean.d");
  auto row = [](const graph::GraphStats& s) {
    std::printf("%-14s %6zu %6zu %6zu %6zu %5zu %4zu %6.2f %7.3f %7.3f %7.3f %8.3f %8.3f\n", s.name.c_str(),
                s.viewpoints, s.included, s.nodes, s.edges, s.components, s.isolated, s.mean_degree(),
                s.edge_length_quantile(0.05), s.edge_length_quantile(0.5), s.edge_length_quantile(0.95),
                s.diameter, s.mean_distance);
  };
  if (per_scan)
    for (const auto& s : rows) row(s);
  row(total);
  std::printf("degree histogram:");
  for (auto [degree, count] : total.degree_histogram) std::printf(" %zu:%zu", degree, count);
  std::printf("\nedge length (m): min %.6f  max %.3f\n", total.edge_length_quantile(0),
              total.edge_length_quantile(1));
}

void run_graph_stats(const GraphStatsOptions& o) {
  require_folder(o.connectivity, "--connectivity");
  const auto scans = graph::ScanSet::load(o.connectivity, o.scans);
  std::vector<graph::GraphStats> rows;
  for (std::size_t i = 0; i < scans.size(); ++i)
    rows.push_back(graph::compute_stats(scans.scan_at(i), scans.paths_at(i)));
  const auto total = graph::combine_stats(rows);
  if (!o.json) {
    print_table(rows, total, o.per_scan || rows.size() <= 12);
    return;
  }
  detail::JsonWriter w;
  w.raw("{").key("scans").num(rows.size());
  w.raw(", ").key("nodes").num(total.nodes).raw(", ").key("edges").num(total.edges);
  w.raw(", ").key("total").raw("");
  write_stats_json(w, total);
  w.raw(", ").key("per_scan").raw("[");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i) w.raw(",\n");
    write_stats_json(w, rows[i]);
  }
  w.raw("]}\n");
  std::fputs(w.out().c_str(), stdout);
}

}  // namespace

void add_graph_command(CLI::App& app) {
  auto* graph_cmd = app.add_subcommand("graph", "navigation graph tools");
  graph_cmd->require_subcommand(1);
  auto options = std::make_shared<GraphStatsOptions>();
  auto* stats =
      graph_cmd->add_subcommand("stats", "nodes, edges, components, degrees, edge lengths, distances");
  stats->add_option("--connectivity", options->connectivity, "folder of <scan>_connectivity.json files")
      ->required();
  stats->add_option("--scans", options->scans, "scan names (default: scans.txt or every file)");
  stats->add_flag("--json", options->json, "one JSON object (totals at the top level, then per scan)");
  stats->add_flag("--per-scan", options->per_scan, "print every scan in the table");
  stats->callback([options] { run_graph_stats(*options); });
}

}  // namespace avln::cli
