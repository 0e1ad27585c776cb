// Boost Graph algorithms on the Scan itself (scan_graph_traits.hpp) give exactly what they gave on the
// Boost adjacency_list copy the Scan used to keep: component counts, degree histograms, Dijkstra
// distances, on random graphs and on the 90 real scans.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <avln/graph/graph_stats.hpp>
#include <avln/graph/scan_graph_traits.hpp>
#include <avln/graph/scan_set.hpp>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/connected_components.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <map>
#include <string>
#include <vector>

#include "random_scan.hpp"
#include "test_data.hpp"

namespace {

using avln::graph::Scan;
using avln::graph::VertexId;

// The adjacency_list the Scan held before (vertex = viewpoint index, edges added for u < v in index
// order, weight = edge length): the reference the CSR traits must reproduce.
using ListGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                        boost::property<boost::edge_weight_t, double>>;

ListGraph list_copy(const Scan& scan) {
  ListGraph g(scan.size());
  for (VertexId u = 0; u < scan.size(); ++u) {
    const auto nb = scan.neighbors(u);
    const auto len = scan.neighbor_lengths(u);
    for (std::size_t k = 0; k < nb.size(); ++k)
      if (u < nb[k]) boost::add_edge(u, nb[k], len[k], g);
  }
  return g;
}

template <class G>
std::size_t components(const G& g, std::size_t n) {
  std::vector<int> component(n);
  return static_cast<std::size_t>(boost::connected_components(g, component.data()));
}

template <class G>
std::map<std::size_t, std::size_t> degree_histogram(const G& g) {
  std::map<std::size_t, std::size_t> out;
  auto [v, end] = vertices(g);
  for (; v != end; ++v) ++out[out_degree(*v, g)];
  return out;
}

template <class G>
std::vector<double> dijkstra_from(const G& g, VertexId s, std::size_t n) {
  std::vector<double> dist(n);
  boost::dijkstra_shortest_paths(g, s, boost::distance_map(dist.data()));
  return dist;
}

// Empty when BGL on the Scan and on its list copy agree exactly, else the first difference.
std::string compare(const Scan& scan) {
  const ListGraph list = list_copy(scan);
  const std::size_t n = scan.size();
  if (components(scan, n) != components(list, n)) return "component count";
  if (degree_histogram(scan) != degree_histogram(list)) return "degree histogram";
  for (VertexId s = 0; s < n; ++s)
    if (dijkstra_from(scan, s, n) != dijkstra_from(list, s, n)) return "distances from #" + std::to_string(s);
  return "";
}

TEST(ScanGraphTraits, WorkedExample) {
  // a - b - c in a row, d isolated: two components (three with d's vertex), degrees {0:1, 1:2, 2:1}.
  const std::string json =
      avln::test::connectivity_json(4, {0, 0, 0, 3, 0, 0, 3, 4, 0, 9, 9, 0},
                                    {false, true, false, false, true, false, true, false, false, true, false,
                                     false, false, false, false, false},
                                    {false, false, false, false});
  const Scan scan = Scan::parse(json, "worked", "worked.json");
  EXPECT_EQ(components(scan, 4), 2u);
  EXPECT_EQ(degree_histogram(scan), (std::map<std::size_t, std::size_t>{{0, 1}, {1, 2}, {2, 1}}));
  const auto d = dijkstra_from(scan, 0, 4);
  EXPECT_EQ(d[1], 3.0);
  EXPECT_EQ(d[2], 7.0);
  EXPECT_EQ(d[3], std::numeric_limits<double>::max());  // BGL's "unreached"
  auto [e, end] = out_edges(1, scan);
  ASSERT_EQ(end - e, 2);
  EXPECT_EQ(target(*e, scan), 0u);
  EXPECT_EQ(get(boost::edge_weight, scan)[*e], 3.0);
  EXPECT_EQ(compare(scan), "");
}

RC_GTEST_PROP(ScanGraphTraits, AgreesWithAdjacencyListOnRandomGraphs, ()) {
  const Scan scan = *avln::test::gen_scan();
  RC_ASSERT(compare(scan) == "");
}

TEST(ScanGraphTraits, AgreesWithAdjacencyListOnEveryRealScan) {
  AVLN_REQUIRE_DATA();
  const auto& scans = avln::test::real_scans();
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const Scan& scan = scans.scan_at(i);
    EXPECT_EQ(compare(scan), "") << scan.name();
    // And graph_stats' component count is the list copy's, less the edgeless vertices.
    const auto stats = avln::graph::compute_stats(scan, scans.paths_at(i));
    EXPECT_EQ(stats.components, components(list_copy(scan), scan.size()) - (scan.size() - scan.num_nodes()))
        << scan.name();
  }
}

}  // namespace
