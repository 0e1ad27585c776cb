// Graph invariants as properties, on random graphs and on the 90 real scans.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <avln/graph/scan_graph_traits.hpp>
#include <avln/graph/scan_set.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <cmath>

#include "random_scan.hpp"
#include "test_data.hpp"

namespace {

using avln::graph::kNoVertex;
using avln::graph::Scan;
using avln::graph::ShortestPaths;
using avln::graph::VertexId;

constexpr double kTolerance = 1e-9;

// Every invariant of one scan; returns a description of the first violation or "".
std::string check_invariants(const Scan& scan, const ShortestPaths& sp) {
  const auto n = static_cast<VertexId>(scan.size());
  for (VertexId u = 0; u < n; ++u) {
    for (VertexId v : scan.neighbors(u)) {
      if (!scan.adjacent(v, u)) return fmt::format("edge {}-{} not symmetric", u, v);
      if (!scan.included(u) || !scan.included(v)) return "edge touches an excluded viewpoint";
      if (scan.edge_length(u, v) != scan.edge_length(v, u)) return "edge length not symmetric";
      // A neighbour's distance is its edge weight (Euclidean weights satisfy the triangle inequality).
      if (std::fabs(sp.distance(u, v) - scan.edge_length(u, v)) > kTolerance) return "d(u,v) != w(u,v)";
    }
  }
  for (VertexId u = 0; u < n; ++u) {
    for (VertexId g = 0; g < n; ++g) {
      const double d = sp.distance(u, g);
      if (u == g) {
        if (scan.is_node(u) && d != 0) return "d(u,u) != 0";
        continue;
      }
      if (!std::isfinite(d)) {
        if (sp.next_hop(u, g) != kNoVertex) return "next hop on unreachable pair";
        continue;
      }
      if (std::fabs(d - sp.distance(g, u)) > kTolerance) return "distance not symmetric";
      const VertexId nh = sp.next_hop(u, g);
      if (!scan.adjacent(u, nh)) return "next hop not a neighbour";
      if (std::fabs(d - (scan.edge_length(u, nh) + sp.distance(nh, g))) > kTolerance)
        return fmt::format("d(u,g) != w(u,nh) + d(nh,g) for {} {}", u, g);
      const auto path = sp.path(u, g);
      if (path.front() != u || path.back() != g) return "path endpoints";
      double length = 0;
      for (std::size_t k = 1; k < path.size(); ++k) {
        if (!scan.adjacent(path[k - 1], path[k])) return "path uses a non-edge";
        length += scan.edge_length(path[k - 1], path[k]);
      }
      if (std::fabs(length - d) > kTolerance) return "path length != distance";
      for (VertexId w = 0; w < n; w += 1 + n / 16) {  // triangle inequality on a sample of midpoints
        const double via = sp.distance(u, w) + sp.distance(w, g);
        if (std::isfinite(via) && d > via + kTolerance) return "triangle inequality";
      }
    }
  }
  return "";
}

RC_GTEST_PROP(GraphProperties, InvariantsOnRandomGraphs, ()) {
  const Scan scan = *avln::test::gen_scan();
  const ShortestPaths sp(scan);
  RC_ASSERT(check_invariants(scan, sp) == "");
}

RC_GTEST_PROP(GraphProperties, DistancesEqualBoostDijkstra, ()) {
  const Scan scan = *avln::test::gen_scan();
  const ShortestPaths sp(scan);
  for (VertexId s = 0; s < scan.size(); ++s) {
    if (!scan.is_node(s)) continue;
    std::vector<double> dist(scan.size());
    boost::dijkstra_shortest_paths(scan, s, boost::distance_map(dist.data()));
    for (VertexId t = 0; t < scan.size(); ++t) {
      const double expected =
          dist[t] == std::numeric_limits<double>::max() ? avln::graph::kInfinity : dist[t];
      if (std::isinf(expected)) {
        RC_ASSERT(std::isinf(sp.distance(s, t)));
      } else {
        RC_ASSERT(std::fabs(sp.distance(s, t) - expected) <= kTolerance);
      }
    }
  }
}

TEST(GraphProperties, InvariantsOnEveryRealScan) {
  AVLN_REQUIRE_DATA();
  const auto& scans = avln::test::real_scans();
  for (std::size_t i = 0; i < scans.size(); ++i)
    EXPECT_EQ(check_invariants(scans.scan_at(i), scans.paths_at(i)), "") << scans.scan_at(i).name();
}

}  // namespace
