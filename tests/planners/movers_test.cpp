// Movers: Appendix B's worked example, properties of go-back and lazy walks, bad input.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <avln/evaluation/evaluator.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/movers.hpp>
#include <random>
#include <unordered_set>

#include "random_scan.hpp"
#include "synthetic_scans.hpp"
#include "test_data.hpp"

using avln::test::error_of;

namespace {

using avln::graph::kNoVertex;
using avln::graph::MemoryGraph;
using avln::graph::Scan;
using avln::graph::ShortestPaths;
using avln::graph::VertexId;
using avln::planners::ExplorationPlan;
using avln::planners::NavigationStep;
using avln::planners::Walk;

// Appendix B: edges A-B, A-C, C-D, C-F, D-F (indices A0 B1 C2 D3 F4).
Scan appendix_b_scan() {
  return Scan::parse(R"([
    {"image_id": "A", "included": true, "pose": [1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1], "unobstructed": [false,true,true,false,false]},
    {"image_id": "B", "included": true, "pose": [1,0,0,-2,0,1,0,0,0,0,1,0,0,0,0,1], "unobstructed": [true,false,false,false,false]},
    {"image_id": "C", "included": true, "pose": [1,0,0,0,0,1,0,2,0,0,1,0,0,0,0,1], "unobstructed": [true,false,false,true,true]},
    {"image_id": "D", "included": true, "pose": [1,0,0,1.5,0,1,0,3,0,0,1,0,0,0,0,1], "unobstructed": [false,false,true,false,true]},
    {"image_id": "F", "included": true, "pose": [1,0,0,0,0,1,0,4,0,0,1,0,0,0,0,1], "unobstructed": [false,false,true,true,false]}
  ])",
                     "appendixB", "appendixB.json");
}
constexpr VertexId A = 0, B = 1, C = 2, D = 3, F = 4;

ExplorationPlan appendix_b_plan() {
  return {A, {NavigationStep{{{B}}, C}, NavigationStep{{{D}}, F}, NavigationStep{}}};
}

TEST(Movers, AppendixBReleasedRewrite) {
  const Scan scan = appendix_b_scan();
  MemoryGraph memory(scan);
  for (VertexId v : {A, B, C, D, F}) memory.observe(v);
  // The released code's raw path with its phantom hops (A,C and C,F recorded twice).
  const Walk raw{A, A, B, A, C, A, C, C, D, C, F, C, F};
  const Walk expected{A, A, B, B, A, C, C, D, F};
  EXPECT_EQ(avln::planners::released_lazy_rewrite(raw, memory), expected);
  EXPECT_EQ(avln::planners::released_lazy_rewrite(appendix_b_plan().raw_sequence(), memory), expected);
  const ShortestPaths sp(scan);
  const double tl =
      sp.distance(A, B) + sp.distance(B, A) + sp.distance(A, C) + sp.distance(C, D) + sp.distance(D, F);
  EXPECT_DOUBLE_EQ(avln::graph::geodesic_length(sp, expected), tl);
}

TEST(Movers, AppendixBGoBackAndLazy) {
  const Scan scan = appendix_b_scan();
  const ExplorationPlan plan = appendix_b_plan();
  EXPECT_EQ(plan.observations(), (Walk{A, B, C, D, F}));
  EXPECT_EQ(plan.stop(), F);
  const Walk back = avln::planners::go_back_walk(scan, plan);
  EXPECT_EQ(back, (Walk{A, B, A, C, D, C, F}));
  const Walk lazy = avln::planners::lazy_walk(scan, plan.observations(), plan.stop());
  EXPECT_EQ(lazy, (Walk{A, B, A, C, D, F}));
  const ShortestPaths sp(scan);
  EXPECT_LT(avln::graph::geodesic_length(sp, lazy), avln::graph::geodesic_length(sp, back));
}

TEST(Movers, FirstVisitWalkKeepsFirstOccurrences) {
  const Walk raw{A, A, B, A, C, C, D, C, F};
  EXPECT_EQ(avln::planners::first_visit_walk(raw), (Walk{A, B, C, D, F, F}));
}

// A random plan: a random navigation walk, at each step up to 3 random explorations of 1..4 hops.
ExplorationPlan random_plan(const Scan& scan, std::mt19937_64& rng) {
  std::vector<VertexId> nodes;
  for (VertexId v = 0; v < scan.size(); ++v)
    if (scan.is_node(v)) nodes.push_back(v);
  ExplorationPlan plan;
  if (nodes.empty()) return plan;
  plan.start = nodes[rng() % nodes.size()];
  VertexId at = plan.start;
  auto hop = [&](VertexId v) { return scan.neighbors(v)[rng() % scan.degree(v)]; };
  const std::size_t steps = 1 + rng() % 6;
  for (std::size_t t = 0; t < steps; ++t) {
    NavigationStep step;
    const std::size_t rounds = rng() % 4;
    for (std::size_t k = 0; k < rounds; ++k) {
      Walk e{hop(at)};
      const std::size_t length = rng() % 4;
      for (std::size_t i = 0; i < length; ++i) e.push_back(hop(e.back()));
      step.explorations.push_back(e);
    }
    if (t + 1 < steps) {
      step.next = hop(at);
      at = step.next;
    }
    plan.steps.push_back(step);
  }
  return plan;
}

// `needle` (duplicates after their first occurrence dropped when `first_only`) is a subsequence of `hay`.
bool in_order(const Walk& hay, const Walk& needle, bool first_only) {
  std::unordered_set<VertexId> seen;
  std::size_t i = 0;
  for (VertexId v : needle) {
    if (first_only && !seen.insert(v).second) continue;
    while (i < hay.size() && hay[i] != v) ++i;
    if (i == hay.size()) return false;
  }
  return true;
}

void check_movers(const Scan& scan, const ShortestPaths& sp, const ExplorationPlan& plan) {
  const Walk obs = plan.observations();
  const Walk back = avln::planners::go_back_walk(scan, plan);
  const Walk lazy = avln::planners::lazy_walk(scan, obs, plan.stop());
  for (const Walk* w : {&back, &lazy}) {
    RC_ASSERT(avln::planners::is_walk(scan, *w));
    RC_ASSERT(w->front() == plan.start);
    RC_ASSERT(w->back() == plan.stop());
  }
  RC_ASSERT(in_order(back, obs, false));
  RC_ASSERT(in_order(lazy, obs, true));
  RC_ASSERT(avln::graph::geodesic_length(sp, lazy) <= avln::graph::geodesic_length(sp, back) + 1e-9);
  // Replay the agent's memory: every lazy move is an edge it knows, between viewpoints it has observed
  // (only the last of each tunnel is new).
  MemoryGraph memory(scan);
  memory.observe(plan.start);
  for (std::size_t i = 1; i < lazy.size(); ++i) {
    RC_ASSERT(memory.has_edge(lazy[i - 1], lazy[i]));
    if (!memory.visited(lazy[i])) memory.observe(lazy[i]);
  }
  MemoryGraph full(scan);
  for (VertexId v : obs) full.observe(v);
  const Walk rewritten = avln::planners::released_lazy_rewrite(plan.raw_sequence(), full);
  RC_ASSERT(rewritten.back() == plan.stop());
  for (std::size_t i = 1; i + 1 < rewritten.size(); ++i)
    RC_ASSERT(rewritten[i - 1] == rewritten[i] || full.has_edge(rewritten[i - 1], rewritten[i]));
}

RC_GTEST_PROP(MoversProperty, RandomGraphs, ()) {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const Scan scan =
      *rc::gen::suchThat(avln::test::gen_scan(14), [](const Scan& s) { return s.num_edges() > 0; });
  const ShortestPaths sp(scan);
  std::mt19937_64 rng(seed);
  const ExplorationPlan plan = random_plan(scan, rng);
  check_movers(scan, sp, plan);
}

TEST(Movers, RealScansProperties) {
  AVLN_REQUIRE_DATA();
  const auto& scans = avln::test::real_scans();
  std::mt19937_64 rng(11);
  for (std::size_t i = 0; i < scans.size(); i += 3)
    for (int k = 0; k < 20; ++k)
      EXPECT_NO_THROW(check_movers(scans.scan_at(i), scans.paths_at(i), random_plan(scans.scan_at(i), rng)))
          << scans.scan_at(i).name();
}

TEST(MoversErrors, NeededViewpointNotReachableIsNamed) {
  const Scan scan = appendix_b_scan();
  const Walk obs{A, B, F};  // F is no neighbour of anything observed
  EXPECT_EQ(
      error_of<avln::planners::Error>([&] { (void)avln::planners::lazy_walk(scan, obs, F); }),
      "appendixB: viewpoint F: needed viewpoint (observation 2) is not reachable in the memory graph from B");
}

TEST(MoversErrors, StopNeverObserved) {
  const Scan scan = appendix_b_scan();
  const Walk obs{A, C};
  EXPECT_EQ(error_of<avln::planners::Error>([&] { (void)avln::planners::lazy_walk(scan, obs, D); }),
            "appendixB: viewpoint D: stop viewpoint was never observed");
}

TEST(MoversErrors, PlanMoveBetweenNonNeighbours) {
  const Scan scan = appendix_b_scan();
  const ExplorationPlan plan{A, {NavigationStep{{{B, C}}, C}}};
  EXPECT_EQ(error_of<avln::planners::Error>([&] { (void)avln::planners::go_back_walk(scan, plan); }),
            "appendixB: step 0 exploration 0 entry 1: viewpoint C is not a neighbour of B");
}

TEST(MoversErrors, EmptyObservations) {
  const Scan scan = appendix_b_scan();
  EXPECT_EQ(error_of<avln::planners::Error>([&] { (void)avln::planners::lazy_walk(scan, {}, A); }),
            "appendixB: observations: empty: the start viewpoint is needed");
}

TEST(MoversErrors, ReleasedRewriteUnreachable) {
  const Scan scan = appendix_b_scan();
  MemoryGraph memory(scan);
  memory.observe(A);
  const Walk raw{A, B, A, C, C, D, C, F};
  EXPECT_EQ(
      error_of<avln::planners::Error>([&] { (void)avln::planners::released_lazy_rewrite(raw, memory); }),
      "appendixB: viewpoint D: not reachable in the memory graph from C");
}

}  // namespace

namespace {

// Viewpoints of a trajectory with consecutive repeats (turns) collapsed.
Walk viewpoints_of(const Scan& scan, const avln::graph::Trajectory& t) {
  Walk out;
  for (const auto& e : t)
    if (out.empty() || scan.viewpoint_id(out.back()) != e.viewpoint) out.push_back(scan.index(e.viewpoint));
  return out;
}

// For `plans` random plans in every `stride`-th scan: the lazy walk's trajectory retraces it, the
// released rewrite's trajectory ends at the stop viewpoint with the rewrite's TL, and the evaluator
// charges the trajectory the walk's geodesic length.
void check_trajectories(const avln::graph::ScanSet& scans, std::size_t stride, int plans,
                        std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < scans.size(); i += stride) {
    const Scan& scan = scans.scan_at(i);
    const ShortestPaths& sp = scans.paths_at(i);
    const avln::graph::DiscreteMotion sim(scan);
    for (int k = 0; k < plans; ++k) {
      const ExplorationPlan plan = random_plan(scan, rng);
      const Walk lazy = avln::planners::lazy_walk(scan, plan.observations(), plan.stop());
      const auto trajectory = avln::planners::walk_trajectory(sim, sp, lazy, 1.0);
      EXPECT_EQ(viewpoints_of(scan, trajectory), lazy) << scan.name();
      EXPECT_EQ(trajectory.front().viewpoint, scan.viewpoint_id(plan.start));
      MemoryGraph full(scan);
      for (VertexId v : plan.observations()) full.observe(v);
      const Walk rewritten = avln::planners::released_lazy_rewrite(plan.raw_sequence(), full);
      const auto t2 = avln::planners::walk_trajectory(sim, sp, rewritten, 1.0);
      EXPECT_EQ(t2.back().viewpoint, scan.viewpoint_id(plan.stop()));
      EXPECT_NEAR(avln::graph::geodesic_length(sp, viewpoints_of(scan, t2)),
                  avln::graph::geodesic_length(sp, rewritten), 1e-9);
    }
  }
}

TEST(Movers, TrajectoriesRetraceTheWalksOnRealScans) {
  AVLN_REQUIRE_DATA();
  check_trajectories(avln::test::real_scans(), 10, 5, 13);
}

// ---- The same properties on a synthetic world generated in the test (no real data needed).

TEST(MoversSynthetic, PlanPropertiesOnSyntheticScans) {
  const auto& scans = avln::test::synthetic_scans().scans;
  std::mt19937_64 rng(11);
  for (std::size_t i = 0; i < scans.size(); ++i)
    for (int k = 0; k < 20; ++k)
      EXPECT_NO_THROW(check_movers(scans.scan_at(i), scans.paths_at(i), random_plan(scans.scan_at(i), rng)))
          << scans.scan_at(i).name();
}

TEST(MoversSynthetic, TrajectoriesRetraceTheWalksOnSyntheticScans) {
  check_trajectories(avln::test::synthetic_scans().scans, 1, 8, 13);
}

TEST(MoversSynthetic, EvaluatorChargesTheWalksGeodesicLength) {
  // A lazy walk made into an official trajectory and scored: TL is the walk's geodesic length, the
  // navigation error the distance from the stop viewpoint to the goal.
  const auto& world = avln::test::synthetic_scans();
  const avln::evaluation::Evaluator evaluator(world.scans, world.val_seen.episodes(),
                                              {.variant = avln::evaluation::Variant::envdrop});
  std::mt19937_64 rng(5);
  for (const auto& ep : world.val_seen.episodes()) {
    const Scan& scan = world.scans.scan(ep.scan);
    const ShortestPaths& sp = world.scans.paths(ep.scan);
    // Along the shortest path to the goal, exploring one random neighbour at each step.
    ExplorationPlan plan;
    plan.start = scan.index(ep.start());
    for (VertexId at = plan.start, goal = scan.index(ep.goal()); at != goal;) {
      const VertexId next = sp.next_hop(at, goal);
      plan.steps.push_back(NavigationStep{{{scan.neighbors(at)[rng() % scan.degree(at)]}}, next});
      at = next;
    }
    plan.steps.push_back(NavigationStep{});
    const Walk lazy = avln::planners::lazy_walk(scan, plan.observations(), plan.stop());
    const auto trajectory =
        avln::planners::walk_trajectory(avln::graph::DiscreteMotion(scan), sp, lazy, ep.heading);
    const auto m = evaluator.score(ep.instr_id, trajectory);
    EXPECT_NEAR(m.tl, avln::graph::geodesic_length(sp, lazy), 1e-9) << ep.instr_id;
    EXPECT_EQ(m.ne, 0.0) << ep.instr_id;
    EXPECT_GE(m.tl, m.sp - 1e-9) << ep.instr_id;
  }
}

}  // namespace
