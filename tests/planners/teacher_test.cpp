// Teacher: next hops, EnvDrop candidate indices (STOP = size) and the MP low-level teacher action,
// checked by rolling the EnvDrop and MP motion out to the goal.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <avln/graph/discrete_motion.hpp>
#include <avln/graph/features/object_observations.hpp>
#include <avln/graph/panorama.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/observation_features.hpp>
#include <avln/planners/teacher.hpp>
#include <avln/planners/trajectory_entry.hpp>
#include <cmath>
#include <random>
#include <type_traits>

#include "../graph/motion_synthetic.hpp"
#include "synthetic_scans.hpp"
#include "test_data.hpp"

namespace {

using avln::graph::DiscreteMotion;
using avln::graph::SimState;
using avln::graph::VertexId;
using avln::planners::Teacher;

// EnvDrop's make_equiv_action: tilt to the candidate's row, turn right to its pointId, move with idx.
SimState envdrop_move(const DiscreteMotion& sim, SimState s, const avln::graph::Candidate& c) {
  while (s.view_index / 12 < c.point_id / 12) s = sim.make_action(s, 0, 0, 1);
  while (s.view_index / 12 > c.point_id / 12) s = sim.make_action(s, 0, 0, -1);
  while (s.view_index != c.point_id) s = sim.make_action(s, 0, 1, 0);
  RC_ASSERT(sim.navigable(s).at(static_cast<std::size_t>(c.nav_index)).viewpoint == c.viewpoint);
  return sim.make_action(s, c.nav_index, 0, 0);
}

// From a random node to a random reachable goal, EnvDrop's moves through the teacher's candidates
// visit the shortest path.
void check_envdrop_rollout(const avln::graph::ScanSet& scans) {
  const std::size_t k = *rc::gen::inRange<std::size_t>(0, scans.size());
  const auto& scan = scans.scan_at(k);
  const auto& paths = scans.paths_at(k);
  const auto node = rc::gen::suchThat(rc::gen::inRange<VertexId>(0, static_cast<VertexId>(scan.size())),
                                      [&](VertexId x) { return scan.is_node(x); });
  const VertexId start = *node;
  const VertexId goal =
      *rc::gen::suchThat(node, [&](VertexId g) { return std::isfinite(paths.distance(start, g)); });
  const Teacher teacher(scan, paths);
  const DiscreteMotion sim(scan);
  SimState s = sim.new_episode(start, *rc::gen::inRange(0, 12) * avln::graph::kHeadingStep, 0.0);
  std::vector<VertexId> visited{start};
  for (;;) {
    const auto cands = avln::graph::panorama_candidates(scan, s.viewpoint, s.view_index);
    const std::size_t a = teacher.candidate_index(cands, s.viewpoint, goal);
    if (a == cands.size()) break;
    RC_ASSERT(cands[a].viewpoint == teacher.next_hop(s.viewpoint, goal));
    s = envdrop_move(sim, s, cands[a]);
    RC_ASSERT(s.view_index == cands[a].point_id);
    visited.push_back(s.viewpoint);
  }
  RC_ASSERT(visited == paths.path(start, goal));
}

RC_GTEST_PROP(Teacher, EnvDropRolloutFollowsShortestPath, ()) {
  if (avln::test::data_dir().empty()) RC_SUCCEED("real data not found (AVLN_DATA)");
  check_envdrop_rollout(avln::test::real_scans());
}

RC_GTEST_PROP(TeacherSynthetic, EnvDropRolloutFollowsShortestPath, ()) {
  check_envdrop_rollout(avln::test::synthetic_scans().scans);
}

static_assert(!std::is_constructible_v<Teacher, avln::graph::Scan&&, const avln::graph::ShortestPaths&>);
static_assert(!std::is_constructible_v<Teacher, const avln::graph::Scan&, avln::graph::ShortestPaths&&>);
static_assert(std::is_constructible_v<Teacher, const avln::graph::Scan&, const avln::graph::ShortestPaths&>);
static_assert(
    !std::is_constructible_v<avln::planners::ObservationFeatures, avln::graph::ObjectObservations&&>);

TEST(TeacherSynthetic, MpWalkRecordsEveryPrimitiveAlongTheShortestPath) {
  const auto& scans = avln::test::synthetic_scans().scans;
  std::mt19937_64 rng(17);
  int walks = 0;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const auto& scan = scans.scan_at(i);
    const auto& paths = scans.paths_at(i);
    const Teacher teacher(scan, paths);
    const DiscreteMotion sim(scan);
    for (int k = 0; k < 30; ++k) {
      const auto start = static_cast<VertexId>(rng() % scan.size());
      const auto goal = static_cast<VertexId>(rng() % scan.size());
      if (!scan.is_node(start) || !std::isfinite(paths.distance(start, goal))) continue;
      const SimState first =
          sim.new_episode(start, static_cast<double>(rng() % 12) * avln::graph::kHeadingStep, 0);
      avln::graph::Trajectory t{avln::planners::trajectory_entry(scan, first)};
      const SimState last = teacher.mp_walk(sim, first, goal, t);
      EXPECT_EQ(last.viewpoint, goal);
      EXPECT_EQ(t.back(), avln::planners::trajectory_entry(scan, last));
      std::vector<VertexId> visited;
      for (const auto& e : t) visited.push_back(scan.index(e.viewpoint));
      EXPECT_EQ(avln::graph::without_consecutive_repeats(visited), paths.path(start, goal));
      ++walks;
    }
  }
  EXPECT_GT(walks, 50);
}

TEST(TeacherErrors, MpWalkToAnUnreachableGoal) {
  const auto scan =
      avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}, {5, 5, 0}, {6, 5, 0}}, {{0, 1}, {2, 3}});
  const avln::graph::ShortestPaths paths(scan);
  const DiscreteMotion sim(scan);
  avln::graph::Trajectory t;
  EXPECT_EQ(avln::test::error_of<avln::planners::Error>(
                [&] { Teacher(scan, paths).mp_walk(sim, sim.new_episode(0, 0, 0), 3, t); }),
            "synthetic: viewpoint vp0 -> vp3: goal unreachable");
  EXPECT_TRUE(t.empty());
}

TEST(Teacher, NextHopAndStop) {
  // 0 - 1 - 2 in a row along +y, 3 isolated component with 4.
  const auto scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}, {0, 2, 0}, {5, 5, 0}, {6, 5, 0}},
                                               {{0, 1}, {1, 2}, {3, 4}});
  const avln::graph::ShortestPaths paths(scan);
  const Teacher teacher(scan, paths);
  EXPECT_EQ(teacher.next_hop(0, 2), 1u);
  EXPECT_EQ(teacher.next_hop(2, 2), 2u);
  const auto cands = avln::graph::panorama_candidates(scan, 1, 12);
  ASSERT_EQ(cands.size(), 2u);
  EXPECT_EQ(teacher.candidate_index(cands, 1, 1), 2u);  // STOP
  EXPECT_EQ(cands[teacher.candidate_index(cands, 1, 2)].viewpoint, 2u);
  EXPECT_EQ(cands[teacher.candidate_index(cands, 1, 0)].viewpoint, 0u);
  const DiscreteMotion sim(scan);
  EXPECT_TRUE(teacher.mp_action(sim, sim.new_episode(2, 0, 0), 2).is_stop());
  // Facing +y: viewpoint 2 is straight ahead, move with its navigable index.
  EXPECT_EQ(teacher.mp_action(sim, sim.new_episode(1, 0, 0), 2), (avln::planners::MotionAction{1, 0, 0}));
  // Facing -x (270 deg): viewpoint 2 is 90 deg to the right and not visible: turn right.
  EXPECT_EQ(teacher.mp_action(sim, sim.new_episode(1, 9 * avln::graph::kHeadingStep, 0), 2),
            (avln::planners::MotionAction{0, 1, 0}));
  // Facing +x (90 deg): turn left.
  EXPECT_EQ(teacher.mp_action(sim, sim.new_episode(1, 3 * avln::graph::kHeadingStep, 0), 2),
            (avln::planners::MotionAction{0, -1, 0}));
  // Looking down with the target invisible: level the camera first.
  EXPECT_EQ(teacher.mp_action(sim, sim.new_episode(1, 3 * avln::graph::kHeadingStep, -0.5), 2),
            (avln::planners::MotionAction{0, 0, 1}));
}

TEST(Teacher, LooksUpAtSteepTarget) {
  // Viewpoint 1 is 1 m ahead and 1 m up (45 deg): the teacher looks up once, then moves.
  const auto scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 1}}, {{0, 1}});
  const avln::graph::ShortestPaths paths(scan);
  const Teacher teacher(scan, paths);
  const DiscreteMotion sim(scan);
  SimState s = sim.new_episode(0, 0, 0);
  EXPECT_EQ(teacher.mp_action(sim, s, 1), (avln::planners::MotionAction{0, 0, 1}));
  s = sim.make_action(s, 0, 0, 1);
  EXPECT_EQ(teacher.mp_action(sim, s, 1), (avln::planners::MotionAction{1, 0, 0}));
}

TEST(TeacherErrors, UnreachableGoal) {
  const auto scan =
      avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}, {5, 5, 0}, {6, 5, 0}}, {{0, 1}, {2, 3}});
  const avln::graph::ShortestPaths paths(scan);
  const Teacher teacher(scan, paths);
  try {
    teacher.next_hop(0, 3);
    FAIL() << "no error";
  } catch (const avln::planners::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: viewpoint vp0 -> vp3: goal unreachable");
  }
}

TEST(TeacherErrors, NextHopNotACandidate) {
  const auto scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}, {0, 2, 0}}, {{0, 1}, {1, 2}});
  const avln::graph::ShortestPaths paths(scan);
  const Teacher teacher(scan, paths);
  const auto wrong = avln::graph::panorama_candidates(scan, 0, 12);  // candidates of another viewpoint
  try {
    teacher.candidate_index(wrong, 1, 2);
    FAIL() << "no error";
  } catch (const avln::planners::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: viewpoint vp1 -> vp2: next hop is not among the candidates");
  }
}

TEST(TeacherErrors, OutOfRangeViewpoint) {
  const auto scan = avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}}, {{0, 1}});
  const avln::graph::ShortestPaths paths(scan);
  try {
    Teacher(scan, paths).next_hop(0, 9);
    FAIL() << "no error";
  } catch (const avln::planners::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: viewpoint index 0 -> 9: out of range");
  }
}

}  // namespace
