// Teacher look-ahead: follows the shortest path to the goal, stops there; exploration targets.
#include <gtest/gtest.h>

#include <avln/graph/panorama.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/teacher_lookahead.hpp>
#include <random>

#include "synthetic_scans.hpp"
#include "test_data.hpp"

namespace {

using avln::graph::VertexId;
using avln::planners::Teacher;

// Random (from, goal, view, steps) in every `stride`-th scan, `pairs` per scan; returns the number checked.
int check_lookahead(const avln::graph::ScanSet& scans, std::size_t stride, int pairs) {
  std::mt19937_64 rng(3);
  int checked = 0, not_candidate = 0;
  for (std::size_t i = 0; i < scans.size(); i += stride) {
    const auto& scan = scans.scan_at(i);
    const auto& sp = scans.paths_at(i);
    const Teacher teacher(scan, sp);
    for (int k = 0; k < pairs; ++k) {
      const auto from = static_cast<VertexId>(rng() % scan.size());
      const auto goal = static_cast<VertexId>(rng() % scan.size());
      if (!scan.is_node(from) || !std::isfinite(sp.distance(from, goal))) continue;
      const int view = static_cast<int>(rng() % 36);
      const std::size_t steps = rng() % 6;
      std::vector<avln::planners::TeacherAction> ahead;
      try {
        ahead = avln::planners::teacher_lookahead(teacher, from, view, goal, steps);
      } catch (const avln::planners::Error&) {
        ++not_candidate;  // a vertical neighbour (docs/conventions.md 2.3) is never a candidate
        continue;
      }
      const auto path = sp.path(from, goal);
      EXPECT_EQ(ahead.size(), std::min(steps + 1, path.size()));
      if (ahead.size() != std::min(steps + 1, path.size())) continue;
      for (std::size_t s = 0; s < ahead.size(); ++s) {
        EXPECT_EQ(ahead[s].at, path[s]);
        EXPECT_EQ(ahead[s].is_stop(), s + 1 == path.size());
        if (!ahead[s].is_stop()) {
          const auto cands = avln::graph::panorama_candidates(scan, ahead[s].at, ahead[s].view);
          EXPECT_EQ(cands[ahead[s].candidate].viewpoint, path[s + 1]);
          if (s + 1 < ahead.size()) {
            EXPECT_EQ(ahead[s + 1].view, cands[ahead[s].candidate].point_id);
          }
        }
      }
      ++checked;
    }
  }
  EXPECT_LE(not_candidate * 50, checked);
  return checked;
}

TEST(TeacherLookahead, FollowsShortestPathsOnRealScans) {
  AVLN_REQUIRE_DATA();
  EXPECT_GT(check_lookahead(avln::test::real_scans(), 5, 20), 300);
}

TEST(TeacherLookaheadSynthetic, FollowsShortestPathsOnSyntheticScans) {
  EXPECT_GT(check_lookahead(avln::test::synthetic_scans().scans, 1, 100), 300);
}

// Exploration targets for random 3-hop explorations in `scan`; returns the number checked (50 at most).
int check_exploration_targets(const avln::graph::Scan& scan, const avln::graph::ShortestPaths& sp) {
  const Teacher teacher(scan, sp);
  std::mt19937_64 rng(5);
  int checked = 0;
  for (int k = 0; k < 200 && checked < 50; ++k) {
    const auto from = static_cast<VertexId>(rng() % scan.size());
    const auto goal = static_cast<VertexId>(rng() % scan.size());
    if (!scan.is_node(from) || !std::isfinite(sp.distance(from, goal))) continue;
    // Explore through random candidates for 3 hops.
    std::vector<VertexId> walk;
    VertexId at = from;
    int view = 12;
    for (int h = 0; h < 3; ++h) {
      const auto cands = avln::graph::panorama_candidates(scan, at, view);
      if (cands.empty()) break;  // only vertical neighbours (stairs): none is a candidate
      const auto& c = cands[rng() % cands.size()];
      walk.push_back(c.viewpoint);
      at = c.viewpoint;
      view = c.point_id;
    }
    try {
      const auto targets = avln::planners::exploration_teacher_actions(teacher, from, 12, walk, goal);
      EXPECT_EQ(targets.size(), walk.size() + 1);
      if (targets.size() != walk.size() + 1) continue;
      for (std::size_t l = 0; l < targets.size(); ++l) {
        const VertexId pos = l == 0 ? from : walk[l - 1];
        EXPECT_EQ(targets[l].at, pos);
        if (targets[l].is_stop()) {
          EXPECT_EQ(pos, goal);
        } else {
          const auto cands = avln::graph::panorama_candidates(scan, pos, targets[l].view);
          EXPECT_EQ(cands[targets[l].candidate].viewpoint, teacher.next_hop(pos, goal));
        }
      }
      ++checked;
    } catch (const avln::planners::Error&) {
    }
  }
  return checked;
}

TEST(TeacherLookahead, ExplorationTargetsPointToTheGoalFromEachPosition) {
  AVLN_REQUIRE_DATA();
  EXPECT_GE(
      check_exploration_targets(avln::test::real_scans().scan_at(0), avln::test::real_scans().paths_at(0)),
      40);
}

TEST(TeacherLookaheadSynthetic, ExplorationTargetsPointToTheGoalFromEachPosition) {
  const auto& scans = avln::test::synthetic_scans().scans;
  for (std::size_t i = 0; i < scans.size(); ++i)
    EXPECT_GE(check_exploration_targets(scans.scan_at(i), scans.paths_at(i)), 40) << scans.scan_at(i).name();
}

void check_move_not_a_candidate(const avln::graph::ScanSet& scans) {
  const auto& scan = scans.scan_at(0);
  const Teacher teacher(scan, scans.paths_at(0));
  VertexId from = 0;
  while (!scan.is_node(from)) ++from;
  const std::vector<VertexId> walk{from};  // staying is no candidate
  try {
    (void)avln::planners::exploration_teacher_actions(teacher, from, 12, walk, from);
    FAIL() << "expected an error";
  } catch (const avln::planners::Error& e) {
    EXPECT_EQ(std::string(e.what()), scan.name() + ": exploration entry 0: " + scan.viewpoint_id(from) +
                                         " is not a candidate of " + scan.viewpoint_id(from));
  }
}

TEST(TeacherLookaheadErrors, ExplorationMoveNotACandidate) {
  AVLN_REQUIRE_DATA();
  check_move_not_a_candidate(avln::test::real_scans());
}

TEST(TeacherLookaheadErrors, ExplorationMoveNotACandidateSynthetic) {
  check_move_not_a_candidate(avln::test::synthetic_scans().scans);
}

}  // namespace
