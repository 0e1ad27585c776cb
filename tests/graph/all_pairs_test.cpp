// The vectorized all-pairs kernels (graph/src/all_pairs.hpp) against Dijkstra's own runs, source by
// source: every distance bit, next hop and predecessor, for each kernel this processor has, on the 90
// real scans, a grid full of equal-length paths (where the ties send sources back to Dijkstra) and
// random lattice graphs with coincident viewpoints (zero-length edges) and exact ties everywhere.
#include "all_pairs.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <avln/graph/scan_set.hpp>
#include <bit>
#include <vector>

#include "dijkstra.hpp"
#include "grid_scans.hpp"
#include "random_scan.hpp"
#include "test_data.hpp"

namespace {

using avln::graph::AllPairsKernel;
using avln::graph::Scan;
using avln::graph::VertexId;

std::vector<AllPairsKernel> kernels() {
  std::vector<AllPairsKernel> out{AllPairsKernel::portable};
  if (avln::graph::all_pairs_kernel_available(AllPairsKernel::avx2)) out.push_back(AllPairsKernel::avx2);
  return out;
}

struct Tables {
  std::vector<double> dist;
  std::vector<VertexId> next, pred;
  std::size_t dijkstra_runs = 0;
};

Tables from_kernel(const Scan& scan, AllPairsKernel kernel, bool trees) {
  const std::size_t n = scan.size();
  Tables t{std::vector<double>(n * n), std::vector<VertexId>(trees ? n * n : 0),
           std::vector<VertexId>(trees ? n * n : 0)};
  t.dijkstra_runs = avln::graph::all_pairs(scan, t.dist.data(), trees ? t.next.data() : nullptr,
                                           trees ? t.pred.data() : nullptr, kernel);
  return t;
}

Tables from_dijkstra(const Scan& scan) {
  const std::size_t n = scan.size();
  Tables t{std::vector<double>(n * n), std::vector<VertexId>(n * n), std::vector<VertexId>(n * n)};
  avln::graph::Dijkstra dijkstra;
  for (VertexId s = 0; s < n; ++s) dijkstra.run(scan, s, &t.dist[s * n], &t.next[s * n], &t.pred[s * n]);
  return t;
}

// The number of entries (of the n x n tables) where `got` differs from Dijkstra's `expected`.
std::size_t differences(const Tables& got, const Tables& expected) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < expected.dist.size(); ++i) {
    const bool same_distance =
        std::bit_cast<std::uint64_t>(got.dist[i]) == std::bit_cast<std::uint64_t>(expected.dist[i]);
    const bool same_trees =
        got.next.empty() || (got.next[i] == expected.next[i] && got.pred[i] == expected.pred[i]);
    count += same_distance && same_trees ? 0 : 1;
  }
  return count;
}

// Differences of every kernel, with and without trees; adds up the sources Dijkstra settled.
std::size_t kernel_differences(const Scan& scan, std::size_t* dijkstra_runs = nullptr) {
  const Tables expected = from_dijkstra(scan);
  std::size_t count = 0;
  for (const AllPairsKernel kernel : kernels())
    for (const bool trees : {false, true}) {
      const Tables got = from_kernel(scan, kernel, trees);
      count += differences(got, expected);
      if (dijkstra_runs) *dijkstra_runs += got.dijkstra_runs;
    }
  return count;
}

TEST(AllPairs, EveryKernelEqualsDijkstraOnEveryRealScan) {
  AVLN_REQUIRE_DATA();
  const auto& scans = avln::test::real_scans();
  ASSERT_EQ(scans.size(), 90u);
  std::size_t dijkstra_runs = 0;
  for (std::size_t i = 0; i < scans.size(); ++i)
    EXPECT_EQ(kernel_differences(scans.scan_at(i), &dijkstra_runs), 0u) << scans.scan_at(i).name();
  // On the real scans no two shortest paths tie exactly, so no source needs Dijkstra's heap order.
  EXPECT_EQ(dijkstra_runs, 0u);
}

TEST(AllPairs, TiedPathsAreSettledByDijkstraAndStillAgree) {
  // Along the axes only, every two cells off the same row and column are joined by several shortest
  // paths of exactly equal sums whose last steps come from neighbours at equal distances: only the
  // heap's order tells networkx's path.
  const Scan grid = avln::test::grid_scan(9, 5, avln::test::GridSteps::axes);
  std::size_t dijkstra_runs = 0;
  EXPECT_EQ(kernel_differences(grid, &dijkstra_runs), 0u);
  EXPECT_GT(dijkstra_runs, 0u);  // the fallback is what this test exercises
}

// Viewpoints on a small integer lattice (several may share a point: zero-length edges), random edges,
// a few excluded: exact ties and zero distances everywhere.
rc::Gen<Scan> gen_lattice_scan() {
  return rc::gen::mapcat(rc::gen::inRange(1, 41), [](int n) {
    return rc::gen::map(
        rc::gen::tuple(
            rc::gen::container<std::vector<int>>(static_cast<std::size_t>(3 * n), rc::gen::inRange(0, 4)),
            rc::gen::container<std::vector<bool>>(static_cast<std::size_t>(n * n),
                                                  rc::gen::arbitrary<bool>()),
            rc::gen::container<std::vector<int>>(static_cast<std::size_t>(n), rc::gen::inRange(0, 10))),
        [n](const auto& drawn) {
          const auto& [coordinates, edges, exclusion] = drawn;
          std::vector<double> positions(coordinates.begin(), coordinates.end());
          std::vector<bool> excluded;
          for (const int e : exclusion) excluded.push_back(e == 0);
          return Scan::parse(avln::test::connectivity_json(n, positions, edges, excluded), "lattice",
                             "lattice");
        });
  });
}

RC_GTEST_PROP(AllPairs, EveryKernelEqualsDijkstraOnRandomLatticeGraphs, ()) {
  const Scan scan = *gen_lattice_scan();
  RC_ASSERT(kernel_differences(scan) == 0u);
}

RC_GTEST_PROP(AllPairs, EveryKernelEqualsDijkstraOnRandomGraphs, ()) {
  const Scan scan = *avln::test::gen_scan(60);
  RC_ASSERT(kernel_differences(scan) == 0u);
}

}  // namespace
