#include <fmt/format.h>

#include <algorithm>
#include <avln/graph/error.hpp>
#include <avln/graph/graph_stats.hpp>
#include <avln/graph/quantile.hpp>
#include <avln/graph/scan_graph_traits.hpp>
#include <boost/graph/connected_components.hpp>
#include <cmath>

namespace avln::graph {

double GraphStats::mean_degree() const {
  return nodes == 0 ? 0.0 : 2.0 * static_cast<double>(edges) / static_cast<double>(nodes);
}

double GraphStats::edge_length_quantile(double q) const {
  if (!(q >= 0.0 && q <= 1.0)) throw Error(name, fmt::format("quantile {}", q), "outside [0, 1]");
  return linear_quantile(edge_lengths, q);
}

GraphStats compute_stats(const Scan& scan, const ShortestPaths& paths) {
  GraphStats s;
  s.name = scan.name();
  s.viewpoints = scan.size();
  s.included = scan.num_included();
  s.nodes = scan.num_nodes();
  s.edges = scan.num_edges();
  s.isolated = scan.isolated_viewpoints().size();

  // Components over graph nodes only (Boost counts every vertex, so discount the edgeless ones).
  std::vector<int> component(scan.size());
  const auto all = static_cast<std::size_t>(boost::connected_components(scan, component.data()));
  s.components = all - (scan.size() - s.nodes);

  for (VertexId v = 0; v < scan.size(); ++v) {
    if (!scan.is_node(v)) continue;
    ++s.degree_histogram[scan.degree(v)];
    for (VertexId w : scan.neighbors(v))
      if (v < w) s.edge_lengths.push_back(scan.edge_length(v, w));
  }
  std::sort(s.edge_lengths.begin(), s.edge_lengths.end());

  double sum = 0;
  for (VertexId u = 0; u < scan.size(); ++u) {
    if (!scan.is_node(u)) continue;
    const double* row = paths.distances_from(u);
    for (VertexId v = 0; v < scan.size(); ++v) {
      if (v == u || !std::isfinite(row[v])) continue;
      s.diameter = std::max(s.diameter, row[v]);
      sum += row[v];
      ++s.distance_pairs;
    }
  }
  s.mean_distance = s.distance_pairs ? sum / static_cast<double>(s.distance_pairs) : 0.0;
  return s;
}

GraphStats combine_stats(const std::vector<GraphStats>& per_scan) {
  GraphStats t;
  t.name = "total";
  double distance_sum = 0;
  for (const auto& s : per_scan) {
    t.viewpoints += s.viewpoints;
    t.included += s.included;
    t.nodes += s.nodes;
    t.edges += s.edges;
    t.components += s.components;
    t.isolated += s.isolated;
    for (auto [degree, count] : s.degree_histogram) t.degree_histogram[degree] += count;
    t.edge_lengths.insert(t.edge_lengths.end(), s.edge_lengths.begin(), s.edge_lengths.end());
    t.diameter = std::max(t.diameter, s.diameter);
    distance_sum += s.mean_distance * static_cast<double>(s.distance_pairs);
    t.distance_pairs += s.distance_pairs;
  }
  std::sort(t.edge_lengths.begin(), t.edge_lengths.end());
  t.mean_distance = t.distance_pairs ? distance_sum / static_cast<double>(t.distance_pairs) : 0.0;
  return t;
}

}  // namespace avln::graph
