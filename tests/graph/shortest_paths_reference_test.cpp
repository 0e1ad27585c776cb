// ShortestPaths against a straightforward transcription of networkx's Dijkstra (a binary heap of
// (distance, counter, vertex) entries, duplicates skipped when popped, a predecessor replaced only on a
// strictly shorter distance): every distance bit for bit, every next hop and predecessor, in every
// construction mode, on the 90 real scans, the synthetic world and a grid full of equal-length paths.
#include <gtest/gtest.h>

#include <avln/graph/scan_set.hpp>
#include <bit>
#include <functional>
#include <queue>
#include <tuple>
#include <vector>

#include "grid_scans.hpp"
#include "random_scan.hpp"
#include "synthetic_scans.hpp"
#include "test_data.hpp"

namespace {

using avln::graph::Distances;
using avln::graph::kInfinity;
using avln::graph::kNoVertex;
using avln::graph::Scan;
using avln::graph::ShortestPaths;
using avln::graph::VertexId;

struct ReferenceRow {
  std::vector<double> dist;
  std::vector<VertexId> next, pred;
};

// networkx's _dijkstra_multisource from one source, next hops read off its paths.
ReferenceRow networkx_dijkstra(const Scan& scan, VertexId source) {
  const std::size_t n = scan.size();
  ReferenceRow row{std::vector<double>(n, kInfinity), std::vector<VertexId>(n, kNoVertex),
                   std::vector<VertexId>(n, kNoVertex)};
  if (!scan.is_node(source)) return row;
  std::vector<double> seen(n, kInfinity);
  std::vector<bool> done(n, false);
  using Entry = std::tuple<double, std::uint64_t, VertexId>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> fringe;
  std::uint64_t counter = 0;
  seen[source] = 0;
  fringe.emplace(0.0, counter++, source);
  while (!fringe.empty()) {
    const auto [d, unused, v] = fringe.top();
    fringe.pop();
    if (done[v]) continue;
    done[v] = true;
    row.dist[v] = d;
    row.next[v] = v == source ? v : row.pred[v] == source ? v : row.next[row.pred[v]];
    const auto neighbours = scan.neighbors(v);
    const auto lengths = scan.neighbor_lengths(v);
    for (std::size_t k = 0; k < neighbours.size(); ++k) {
      const VertexId u = neighbours[k];
      const double candidate = d + lengths[k];
      if (done[u] || !(candidate < seen[u])) continue;
      seen[u] = candidate;
      row.pred[u] = v;
      fringe.emplace(candidate, counter++, u);
    }
  }
  return row;
}

// Compares every row of `paths` with the reference; returns the number of differing entries.
std::size_t differences(const Scan& scan, const ShortestPaths& paths) {
  std::size_t count = 0;
  for (VertexId s = 0; s < scan.size(); ++s) {
    const ReferenceRow expected = networkx_dijkstra(scan, s);
    for (VertexId t = 0; t < scan.size(); ++t) {
      const bool same = std::bit_cast<std::uint64_t>(paths.distance(s, t)) ==
                            std::bit_cast<std::uint64_t>(expected.dist[t]) &&
                        paths.next_hop(s, t) == expected.next[t] &&
                        paths.predecessor(s, t) == expected.pred[t];
      count += same ? 0 : 1;
    }
  }
  return count;
}

void expect_reference_in_every_mode(const Scan& scan) {
  for (const Distances mode : {Distances::all, Distances::on_demand, Distances::all_and_trees}) {
    const ShortestPaths paths(scan, mode);
    EXPECT_EQ(differences(scan, paths), 0u) << scan.name() << " mode " << static_cast<int>(mode);
  }
}

TEST(ShortestPathsReference, EveryRealScanEqualsNetworkxTranscription) {
  AVLN_REQUIRE_DATA();
  const auto& scans = avln::test::real_scans();
  ASSERT_EQ(scans.size(), 90u);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    EXPECT_EQ(differences(scans.scan_at(i), scans.paths_at(i)), 0u) << scans.scan_at(i).name();
    expect_reference_in_every_mode(scans.scan_at(i));
  }
}

TEST(ShortestPathsReference, SyntheticWorldEqualsNetworkxTranscription) {
  const auto& world = avln::test::synthetic_scans();
  for (std::size_t i = 0; i < world.scans.size(); ++i) expect_reference_in_every_mode(world.scans.scan_at(i));
}

TEST(ShortestPathsReference, GridOfEqualLengthPathsEqualsNetworkxTranscription) {
  expect_reference_in_every_mode(avln::test::grid_scan(9, 7, avln::test::GridSteps::with_diagonals));
}

}  // namespace
