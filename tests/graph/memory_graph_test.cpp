// MemoryGraph: properties on random graphs and real scans, networkx tie-break, bad input.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <avln/graph/error.hpp>
#include <avln/graph/memory_graph.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <random>

#include "random_scan.hpp"
#include "test_data.hpp"

namespace {

using avln::graph::MemoryGraph;
using avln::graph::Scan;
using avln::graph::ShortestPaths;
using avln::graph::VertexId;
using Weight = MemoryGraph::Weight;

// Observes `steps` viewpoints, each a random known one (or a random vertex when nothing is known yet).
void random_observations(MemoryGraph& memory, std::mt19937_64& rng, std::size_t steps) {
  const Scan& scan = memory.scan();
  for (std::size_t i = 0; i < steps; ++i) {
    const auto known = memory.known_vertices();
    VertexId v = known.empty() || rng() % 4 == 0 ? static_cast<VertexId>(rng() % scan.size())
                                                 : known[rng() % known.size()];
    if (scan.included(v)) memory.observe(v);
  }
}

// Checks every invariant of the header on the current state (RC_ASSERT throws on the first failure).
void check_invariants(const MemoryGraph& memory, const ShortestPaths& sp, std::mt19937_64& rng) {
  const Scan& scan = memory.scan();
  std::size_t visited = 0;
  for (VertexId v = 0; v < scan.size(); ++v) {
    if (memory.visited(v)) {
      ++visited;
      RC_ASSERT(memory.known(v));
      for (VertexId c : scan.neighbors(v)) RC_ASSERT(memory.has_edge(v, c) && memory.known(c));
    }
    RC_ASSERT(memory.known(v) == (memory.visited(v) || memory.ghost(v)));
  }
  RC_ASSERT(visited == memory.num_visited());
  for (const auto& e : memory.edges()) {
    RC_ASSERT(scan.adjacent(e.a, e.b));
    RC_ASSERT(e.length == scan.edge_length(e.a, e.b));
    RC_ASSERT(memory.visited(e.a));
  }
  const auto known = memory.known_vertices();
  if (known.empty()) return;
  for (int q = 0; q < 20; ++q) {
    const VertexId a = known[rng() % known.size()];
    const VertexId b = known[rng() % known.size()];
    const auto hops = memory.find_path(a, b, {Weight::hops, true});
    const auto metres = memory.find_path(a, b, {Weight::metres, true});
    const auto inside = memory.find_path(a, b, {Weight::metres, false});
    RC_ASSERT(hops.has_value() == metres.has_value());
    if (!hops) {
      RC_ASSERT(!inside.has_value());
      continue;
    }
    for (const auto* path : {&*hops, &*metres}) {
      RC_ASSERT(path->front() == a && path->back() == b);
      double sum = 0;
      for (std::size_t i = 1; i < path->size(); ++i) {
        RC_ASSERT(scan.adjacent((*path)[i - 1], (*path)[i]));
        sum += scan.edge_length((*path)[i - 1], (*path)[i]);
      }
      RC_ASSERT(memory.path_length(*path) == sum);
      if (a != b) RC_ASSERT(sum >= sp.distance(a, b) - 1e-9);  // isolated viewpoints: d(a, a) = inf
    }
    RC_ASSERT(hops->size() <= metres->size());
    RC_ASSERT(memory.path_length(*metres) <= memory.path_length(*hops) + 1e-9);
    if (inside) {
      for (std::size_t i = 1; i + 1 < inside->size(); ++i) RC_ASSERT(memory.visited((*inside)[i]));
      RC_ASSERT(memory.path_length(*inside) >= memory.path_length(*metres) - 1e-9);
    }
  }
}

RC_GTEST_PROP(MemoryGraphProperty, RandomGraphsKeepInvariants, ()) {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const Scan scan = *avln::test::gen_scan(14);
  const ShortestPaths sp(scan);
  MemoryGraph memory(scan);
  std::mt19937_64 rng(seed);
  random_observations(memory, rng, *rc::gen::inRange<std::size_t>(0, 12));
  check_invariants(memory, sp, rng);
}

RC_GTEST_PROP(MemoryGraphProperty, CopiesAreIndependent, ()) {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const Scan scan = *avln::test::gen_scan(12);
  MemoryGraph memory(scan);
  std::mt19937_64 rng(seed);
  random_observations(memory, rng, 3);
  const MemoryGraph before = memory;
  MemoryGraph copy = memory;
  random_observations(copy, rng, 5);
  RC_ASSERT(memory.num_edges() == before.num_edges());
  RC_ASSERT(memory.num_known() == before.num_known());
  for (VertexId v = 0; v < scan.size(); ++v) RC_ASSERT(memory.visited(v) == before.visited(v));
}

TEST(MemoryGraph, RealScansKeepInvariants) {
  AVLN_REQUIRE_DATA();
  const auto& scans = avln::test::real_scans();
  std::mt19937_64 rng(7);
  for (std::size_t i = 0; i < scans.size(); i += 9) {
    MemoryGraph memory(scans.scan_at(i));
    random_observations(memory, rng, 40);
    EXPECT_NO_THROW(check_invariants(memory, scans.paths_at(i), rng)) << scans.scan_at(i).name();
  }
}

// Square A-B-D-C-A with equal sides: the tie goes to the neighbour whose edge was added first.
Scan square() {
  return Scan::parse(R"([
    {"image_id": "A", "included": true, "pose": [1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1], "unobstructed": [false,true,true,false]},
    {"image_id": "B", "included": true, "pose": [1,0,0,1,0,1,0,0,0,0,1,0,0,0,0,1], "unobstructed": [true,false,false,true]},
    {"image_id": "C", "included": true, "pose": [1,0,0,0,0,1,0,1,0,0,1,0,0,0,0,1], "unobstructed": [true,false,false,true]},
    {"image_id": "D", "included": true, "pose": [1,0,0,1,0,1,0,1,0,0,1,0,0,0,0,1], "unobstructed": [false,true,true,false]}
  ])",
                     "square", "square.json");
}

TEST(MemoryGraph, TiesFollowEdgeInsertionOrder) {
  const Scan scan = square();
  const VertexId a = 0, b = 1, c = 2, d = 3;
  MemoryGraph ascending(scan);
  for (VertexId v : {a, b, c}) ascending.observe(v);
  EXPECT_EQ(ascending.shortest_path(a, d), (std::vector<VertexId>{a, b, d}));
  MemoryGraph candidate_order(scan);
  const std::vector<VertexId> seen_from_a{c, b};
  candidate_order.observe(a, seen_from_a);
  candidate_order.observe(b);
  candidate_order.observe(c);
  EXPECT_EQ(candidate_order.shortest_path(a, d), (std::vector<VertexId>{a, c, d}));
}

TEST(MemoryGraph, GhostsAndReset) {
  const Scan scan = square();
  MemoryGraph memory(scan);
  memory.observe(0);
  EXPECT_TRUE(memory.visited(0));
  EXPECT_TRUE(memory.ghost(1) && memory.ghost(2));
  EXPECT_FALSE(memory.known(3));
  EXPECT_EQ(memory.num_edges(), 2u);
  EXPECT_EQ(memory.shortest_path(1, 2), (std::vector<VertexId>{1, 0, 2}));
  EXPECT_TRUE(memory.find_path(1, 2, {Weight::hops, false}).has_value());  // ghost ends, visited middle
  memory.observe(3);
  EXPECT_EQ(memory.shortest_path(0, 3), (std::vector<VertexId>{0, 1, 3}));
  EXPECT_FALSE(memory.find_path(0, 3, {Weight::hops, false}).has_value());  // only via ghosts B or C
  memory.reset();
  EXPECT_EQ(memory.num_known(), 0u);
  EXPECT_FALSE(memory.has_edge(0, 1));
}

TEST(MemoryGraphErrors, UnknownTargetNamesScanAndViewpoint) {
  const Scan scan = square();
  MemoryGraph memory(scan);
  memory.observe(0);
  try {
    (void)memory.shortest_path(0, 3);
    FAIL() << "expected an error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "square: viewpoint D: not in the memory graph");
  }
}

TEST(MemoryGraphErrors, UnreachableWithoutGhostsSaysWhy) {
  const Scan scan = square();
  MemoryGraph memory(scan);
  memory.observe(0);
  memory.observe(3);
  try {
    (void)memory.shortest_path(0, 3, {Weight::hops, false});
    FAIL() << "expected an error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(),
                 "square: viewpoint D: not reachable from A in the memory graph without passing through "
                 "ghost viewpoints");
  }
}

TEST(MemoryGraphErrors, ObservedNonNeighbourIsRejected) {
  const Scan scan = square();
  MemoryGraph memory(scan);
  const std::vector<VertexId> seen{3};
  try {
    memory.observe(0, seen);
    FAIL() << "expected an error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "square: viewpoint A: observed neighbour D is not a navigation-graph neighbour");
  }
}

TEST(MemoryGraphErrors, OutOfRangeViewpoint) {
  const Scan scan = square();
  MemoryGraph memory(scan);
  try {
    memory.observe(9);
    FAIL() << "expected an error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "square: vertex 9: viewpoint index out of range");
  }
}

TEST(MemoryGraphErrors, PathLengthRejectsUnknownEdge) {
  const Scan scan = square();
  MemoryGraph memory(scan);
  memory.observe(0);
  const std::vector<VertexId> path{0, 1, 3};
  EXPECT_THROW((void)memory.path_length(path), avln::graph::Error);
}

}  // namespace
