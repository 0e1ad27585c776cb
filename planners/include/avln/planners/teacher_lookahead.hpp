// Teacher targets for exploration imitation: the shortest-path teacher's actions as EnvDrop candidate
// indices (among graph::panorama_candidates of the viewpoint where each applies; STOP = their count).
// Usage: avln::planners::Teacher teacher(scan, paths);
//        auto ahead = teacher_lookahead(teacher, nav_vp, agent_view, goal, 4);          // paper: t..t+4
//        auto along = exploration_teacher_actions(teacher, nav_vp, agent_view, walk, goal); // released code
//
// The agent's view after moving through a candidate is that candidate's point_id (EnvDrop's
// make_equiv_action), so the candidates of the next viewpoint are computed for that view.
#pragma once

#include <avln/planners/teacher.hpp>
#include <span>
#include <vector>

namespace avln::planners {

struct TeacherAction {
  graph::VertexId at = graph::kNoVertex;  // where the action applies
  int view = 0;                           // the agent's view index there
  std::size_t candidate = 0;  // index among panorama_candidates(at, view); == num_candidates for STOP
  std::size_t num_candidates = 0;

  bool is_stop() const noexcept { return candidate == num_candidates; }
  bool operator==(const TeacherAction&) const = default;
};

// The paper's L^ep_IL targets: the teacher's navigation actions t..t+steps, following the shortest path
// from `from` (viewed with `view`) to `goal`; ends early with STOP at the goal (steps + 1 actions at most).
// Throws planners::Error when the goal is unreachable or a next hop is not a candidate.
std::vector<TeacherAction> teacher_lookahead(const Teacher& teacher, graph::VertexId from, int view,
                                             graph::VertexId goal, std::size_t steps);

// The released code's exploration IL targets (A20, docs/agent.md 5.6): the teacher's action toward `goal`
// at the navigation viewpoint `from`, then at every viewpoint of the exploration walk leaving it (one
// action per position: 1 + exploration.size()). Throws planners::Error naming the entry when an
// exploration move does not go to a candidate of the previous viewpoint.
std::vector<TeacherAction> exploration_teacher_actions(const Teacher& teacher, graph::VertexId from, int view,
                                                       std::span<const graph::VertexId> exploration,
                                                       graph::VertexId goal);

}  // namespace avln::planners
