// Statistics of navigation graphs: counts, components, degree histogram, edge-length quantiles,
// diameter and mean shortest distance.
// Usage: auto s = avln::graph::compute_stats(scans.scan_at(0), scans.paths_at(0));
//        auto total = avln::graph::combine_stats(per_scan);
#pragma once

#include <avln/graph/scan.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <map>
#include <string>
#include <vector>

namespace avln::graph {

struct GraphStats {
  std::string name;            // scan name, or "total"
  std::size_t viewpoints = 0;  // entries of the connectivity file
  std::size_t included = 0;
  std::size_t nodes = 0;                                // included viewpoints with an edge
  std::size_t edges = 0;                                // undirected
  std::size_t components = 0;                           // connected components over the nodes
  std::size_t isolated = 0;                             // included viewpoints without an edge
  std::map<std::size_t, std::size_t> degree_histogram;  // degree -> nodes
  std::vector<double> edge_lengths;                     // sorted ascending (kept for quantiles and totals)
  double diameter = 0;                                  // largest finite shortest distance
  double mean_distance = 0;        // over ordered pairs of distinct nodes in one component
  std::size_t distance_pairs = 0;  // pairs behind mean_distance

  double mean_degree() const;
  // Linear-interpolated quantile (numpy's default) of the edge lengths; throws graph::Error unless q is in
  // [0, 1].
  double edge_length_quantile(double q) const;
};

GraphStats compute_stats(const Scan& scan, const ShortestPaths& paths);
GraphStats combine_stats(const std::vector<GraphStats>& per_scan);

}  // namespace avln::graph
