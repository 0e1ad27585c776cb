// ShortestPaths builds its next-hop and predecessor tables on first use, and ScanSet::load parses
// its files out of list order: both must look as if neither happened.
#include <gtest/gtest.h>

#include <avln/graph/error.hpp>
#include <avln/graph/scan_set.hpp>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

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
