// detail::parallel_for and the loaders built on it (ScanSet::load, ScanSet::from_scans,
// ObjectObservations::load) on several threads, on the synthetic world (no real data needed): the
// results equal those of one thread. The ThreadSanitizer build runs these (docs/sanitizers.md), so every
// loader runs here with 4 threads whatever the machine's core count.
#include <gtest/gtest.h>

#include <atomic>
#include <avln/detail/parallel_for.hpp>
#include <avln/graph/features/object_observations.hpp>
#include <avln/graph/scan_set.hpp>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "synthetic_fixture.hpp"

namespace {

using avln::graph::ObjectEncoding;
using avln::graph::ObjectObservations;
using avln::graph::Scan;
using avln::graph::ScanSet;
using avln::graph::VertexId;

constexpr unsigned kThreads = 4;

TEST(ParallelFor, RunsEveryIndexOnceWithPerThreadState) {
  constexpr std::size_t kCount = 2000;
  std::vector<std::atomic<int>> runs(kCount);
  std::vector<std::size_t> seen_before(kCount);
  std::vector<std::thread::id> thread_of(kCount);
  avln::detail::parallel_for<std::vector<std::size_t>>(kCount, kThreads,
                                                       [&](std::vector<std::size_t>& mine, std::size_t i) {
                                                         ++runs[i];
                                                         seen_before[i] = mine.size();
                                                         thread_of[i] = std::this_thread::get_id();
                                                         mine.push_back(i);
                                                       });
  for (std::size_t i = 0; i < kCount; ++i) ASSERT_EQ(runs[i].load(), 1) << i;
  // Each thread's state holds exactly the indices that thread ran before.
  for (std::size_t i = 0; i < kCount; ++i) {
    std::size_t before = 0;
    for (std::size_t j = 0; j < i; ++j) before += thread_of[j] == thread_of[i];
    ASSERT_EQ(seen_before[i], before) << i;
  }
}

TEST(ParallelFor, RethrowsTheLowestFailingIndexOnAnyThreadCount) {
  for (const unsigned threads : {1u, 2u, kThreads, 0u}) {
    try {
      avln::detail::parallel_for(1000, threads, [](std::size_t i) {
        if (i % 100 == 37) throw std::runtime_error(std::to_string(i));
      });
      FAIL() << threads;
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "37") << threads;
    }
  }
}

TEST(ParallelFor, NothingToDoAndFewerIndicesThanThreads) {
  std::atomic<int> runs{0};
  avln::detail::parallel_for(0, kThreads, [&](std::size_t) { ++runs; });
  EXPECT_EQ(runs.load(), 0);
  avln::detail::parallel_for(2, kThreads, [&](std::size_t) { ++runs; });
  EXPECT_EQ(runs.load(), 2);
}

// Every distance and next hop of `a` and `b`, scan by scan, are the same bits.
void expect_same_paths(const ScanSet& a, const ScanSet& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t s = 0; s < a.size(); ++s) {
    ASSERT_EQ(a.scan_at(s).name(), b.scan_at(s).name());
    const auto n = static_cast<VertexId>(a.scan_at(s).size());
    for (VertexId u = 0; u < n; ++u) {
      ASSERT_EQ(
          std::memcmp(a.paths_at(s).distances_from(u), b.paths_at(s).distances_from(u), n * sizeof(double)),
          0)
          << a.scan_at(s).name() << " " << u;
      for (VertexId v = 0; v < n; ++v) ASSERT_EQ(a.paths_at(s).next_hop(u, v), b.paths_at(s).next_hop(u, v));
    }
  }
}

TEST(ParallelLoading, ScanSetLoadOnFourThreadsEqualsOneThread) {
  const auto dir = avln::test::default_world().dir / "connectivity";
  const ScanSet one = ScanSet::load(dir, {}, 1);
  ASSERT_GT(one.size(), kThreads);  // more scans than threads: every thread loads several
  expect_same_paths(one, ScanSet::load(dir, {}, kThreads));
  expect_same_paths(one, ScanSet::load(dir, {}, kThreads, avln::graph::Distances::on_demand));
}

TEST(ParallelLoading, ScanSetFromScansOnFourThreadsEqualsOneThread) {
  const auto dir = avln::test::default_world().dir / "connectivity";
  const ScanSet one = ScanSet::load(dir, {}, 1);
  std::vector<Scan> scans;
  for (std::size_t s = 0; s < one.size(); ++s)
    scans.push_back(Scan::load(dir / (one.scan_at(s).name() + "_connectivity.json")));
  expect_same_paths(one, ScanSet::from_scans(std::move(scans), kThreads));
}

TEST(ParallelLoading, ObjectObservationsOnFourThreadsEqualOneThread) {
  const auto& world = avln::test::default_world();
  const ScanSet scans = ScanSet::load(world.dir / "connectivity", {}, kThreads);
  const auto one = ObjectObservations::load(world.dir / "BBox", scans, ObjectEncoding{.threads = 1});
  const auto four = ObjectObservations::load(world.dir / "BBox", scans, ObjectEncoding{.threads = kThreads});
  ASSERT_GT(one.size(), 0u);
  ASSERT_EQ(one.vocabulary(), four.vocabulary());
  ASSERT_EQ(one.size(), four.size());
  for (std::size_t s = 0; s < scans.size(); ++s) {
    const auto& scan = scans.scan_at(s);
    for (VertexId v = 0; v < scan.size(); ++v) {
      if (!scan.included(v)) continue;
      ASSERT_EQ(one.views(scan.name(), scan.viewpoint_id(v)), four.views(scan.name(), scan.viewpoint_id(v)))
          << scan.name() << " " << scan.viewpoint_id(v);
    }
  }
}

}  // namespace
