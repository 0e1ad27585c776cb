// The 90 real scans: counts of docs/conventions.md section 1.3 and Appendix A.
#include <gtest/gtest.h>

#include <avln/graph/error.hpp>
#include <avln/graph/graph_stats.hpp>
#include <cmath>

#include "test_data.hpp"

namespace {

using avln::graph::combine_stats;
using avln::graph::compute_stats;
using avln::graph::GraphStats;

GraphStats total_stats() {
  const auto& scans = avln::test::real_scans();
  std::vector<GraphStats> per_scan;
  for (std::size_t i = 0; i < scans.size(); ++i)
    per_scan.push_back(compute_stats(scans.scan_at(i), scans.paths_at(i)));
  return combine_stats(per_scan);
}

TEST(RealScans, TotalsMatchConventions) {
  AVLN_REQUIRE_DATA();
  const auto& scans = avln::test::real_scans();
  EXPECT_EQ(scans.size(), 90u);
  const GraphStats t = total_stats();
  EXPECT_EQ(t.viewpoints, 10800u);
  EXPECT_EQ(t.included, 10567u);
  EXPECT_EQ(t.nodes, 10559u);
  EXPECT_EQ(t.edges, 21468u);
  EXPECT_EQ(t.components, 90u);
  EXPECT_EQ(t.isolated, 8u);
  const std::map<std::size_t, std::size_t> histogram{{1, 501}, {2, 1934}, {3, 2302}, {4, 2119}, {5, 1499},
                                                     {6, 991}, {7, 552},  {8, 342},  {9, 169},  {10, 72},
                                                     {11, 44}, {12, 23},  {13, 11}};
  EXPECT_EQ(t.degree_histogram, histogram);
  EXPECT_NEAR(t.mean_degree(), 4.07, 0.005);
  EXPECT_NEAR(t.edge_lengths.front(), 0.000175, 5e-7);
  EXPECT_NEAR(t.edge_lengths.back(), 16.80, 0.005);
  EXPECT_NEAR(t.edge_length_quantile(0.5), 2.06, 0.005);
  EXPECT_NEAR(t.edge_length_quantile(0.05), 0.84, 0.005);
  EXPECT_NEAR(t.edge_length_quantile(0.95), 4.31, 0.005);
  std::size_t short_edges = 0;
  for (double length : t.edge_lengths) short_edges += length < 0.1 ? 1 : 0;
  EXPECT_EQ(short_edges, 15u);
}

TEST(RealScans, PerScanCountsOfAppendixA) {
  AVLN_REQUIRE_DATA();
  const auto& scans = avln::test::real_scans();
  struct Row {
    const char* name;
    std::size_t json, included, nodes, edges;
  };
  const Row rows[] = {{"17DRP5sb8fy", 48, 44, 44, 83},     {"29hnd4uzFmX", 143, 102, 102, 256},
                      {"B6ByNegPMKs", 349, 348, 345, 592}, {"gZ6f7yhEvPG", 8, 8, 8, 14},
                      {"vyrNrziPKCB", 342, 337, 337, 737}, {"YmJkqBEsHnH", 11, 11, 11, 12},
                      {"SN83YJsR3w2", 266, 266, 265, 496}, {"JF19kD82Mey", 50, 50, 49, 89}};
  for (const Row& row : rows) {
    const auto& scan = scans.scan(row.name);
    EXPECT_EQ(scan.size(), row.json) << row.name;
    EXPECT_EQ(scan.num_included(), row.included) << row.name;
    EXPECT_EQ(scan.num_nodes(), row.nodes) << row.name;
    EXPECT_EQ(scan.num_edges(), row.edges) << row.name;
  }
}

TEST(RealScans, IsolatedViewpointsHaveInfiniteDistance) {
  AVLN_REQUIRE_DATA();
  const auto& scans = avln::test::real_scans();
  const auto& scan = scans.scan("B6ByNegPMKs");
  const auto isolated = scan.isolated_viewpoints();
  ASSERT_EQ(isolated.size(), 3u);
  const auto& sp = scans.paths("B6ByNegPMKs");
  const auto some_node = scan.neighbors(0).empty() ? scan.adjacency()[0] : avln::graph::VertexId{0};
  EXPECT_TRUE(std::isinf(sp.distance(isolated[0], some_node)));
  EXPECT_TRUE(std::isinf(sp.distance(some_node, isolated[0])));
  EXPECT_EQ(sp.next_hop(isolated[0], some_node), avln::graph::kNoVertex);
  EXPECT_THROW(sp.path(some_node, isolated[0]), avln::graph::Error);
}

}  // namespace
