// ShortestPaths builds its next-hop and predecessor tables on first use (and, with
// Distances::on_demand, each row of distances), and ScanSet::load parses its files out of list order:
// all must look as if none of it happened.
#include <gtest/gtest.h>

#include <avln/graph/error.hpp>
#include <avln/graph/scan_set.hpp>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "synthetic_scans.hpp"
#include "test_data.hpp"

namespace {

using avln::graph::ShortestPaths;
using avln::graph::VertexId;

// Every next hop and predecessor of `paths`, row by row.
std::vector<VertexId> all_hops(const ShortestPaths& paths, VertexId first_row, VertexId step) {
  std::vector<VertexId> out;
  for (VertexId u = first_row; u < paths.size(); u += step)
    for (VertexId v = 0; v < paths.size(); ++v) {
      out.push_back(paths.next_hop(u, v));
      out.push_back(paths.predecessor(u, v));
    }
  return out;
}

TEST(ShortestPathsLazy, FirstUseFromManyThreadsAgreesWithOneThread) {
  AVLN_REQUIRE_DATA();
  const auto& scan = avln::test::real_scans().scan("vyrNrziPKCB");  // 337 viewpoints
  const ShortestPaths reference(scan);
  const ShortestPaths shared(scan);
  constexpr VertexId kThreads = 4;
  std::vector<std::vector<VertexId>> rows(kThreads);
  std::vector<std::thread> pool;
  for (VertexId t = 0; t < kThreads; ++t)
    pool.emplace_back([&, t] { rows[t] = all_hops(shared, t, kThreads); });
  for (auto& thread : pool) thread.join();
  for (VertexId t = 0; t < kThreads; ++t) EXPECT_EQ(rows[t], all_hops(reference, t, kThreads)) << t;
  // The trees agree with the distances: a path's edge lengths sum to the distance.
  const VertexId goal = static_cast<VertexId>(scan.size() - 1);
  for (VertexId u = 0; u < scan.size(); u += 17) {
    if (!std::isfinite(shared.distance(u, goal))) continue;
    const auto path = shared.path(u, goal);
    double length = 0;
    for (std::size_t i = 1; i < path.size(); ++i) length += scan.edge_length(path[i - 1], path[i]);
    EXPECT_NEAR(length, shared.distance(u, goal), 1e-9) << u;
  }
}

TEST(ShortestPathsLazy, DistanceRowsOnDemandFromManyThreadsEqualTheEagerOnes) {
  const auto& world = avln::test::synthetic_scans();
  for (std::size_t i = 0; i < world.scans.size(); ++i) {
    const auto& scan = world.scans.scan_at(i);
    const ShortestPaths eager(scan);
    const ShortestPaths on_demand(scan, avln::graph::Distances::on_demand);
    const VertexId n = static_cast<VertexId>(scan.size());
    constexpr VertexId kThreads = 4;
    std::vector<std::vector<double>> rows(kThreads);
    std::vector<std::thread> pool;
    for (VertexId t = 0; t < kThreads; ++t)
      pool.emplace_back([&, t] {  // every thread reads every row: first uses race
        for (VertexId u = 0; u < n; ++u)
          for (VertexId v = t; v < n; v += kThreads) rows[t].push_back(on_demand.distance((u + t) % n, v));
      });
    for (auto& thread : pool) thread.join();
    for (VertexId t = 0; t < kThreads; ++t) {
      std::size_t k = 0;
      for (VertexId u = 0; u < n; ++u)
        for (VertexId v = t; v < n; v += kThreads) {
          const double expected = eager.distance((u + t) % n, v);
          ASSERT_TRUE(rows[t][k] == expected || (std::isinf(expected) && std::isinf(rows[t][k])))
              << scan.name() << " " << u << " " << v;
          ++k;
        }
    }
    for (VertexId u = 0; u < n; ++u)
      EXPECT_EQ(std::memcmp(on_demand.distances_from(u), eager.distances_from(u), n * sizeof(double)), 0);
  }
  EXPECT_THROW(ShortestPaths(world.scans.scan_at(0), avln::graph::Distances::on_demand).distance(0, 100000),
               avln::graph::Error);
}

TEST(ScanSetLoad, FirstBadFileInListOrderIsReportedWhateverTheSizes) {
  const auto dir = avln::test::temp_dir("scan-set-order");
  // "big" is parsed first (largest files go first) but listed second.
  avln::test::write_file(dir / "small_connectivity.json", "[");
  avln::test::write_file(dir / "big_connectivity.json", "[" + std::string(100000, ' ') + "{]");
  for (const std::vector<std::string>& names :
       {std::vector<std::string>{"small", "big"}, std::vector<std::string>{"big", "small"}}) {
    try {
      avln::graph::ScanSet::load(dir, names, 2);
      FAIL();
    } catch (const avln::graph::Error& e) {
      EXPECT_EQ(e.file(), (dir / (names[0] + "_connectivity.json")).string()) << e.what();
    }
  }
}

}  // namespace
