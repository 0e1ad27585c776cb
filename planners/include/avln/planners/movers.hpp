// Movers: turn what an exploring agent needs to observe into the walk it physically makes, at the
// viewpoint level (the trajectory length TL depends only on it).
// Usage: avln::planners::ExplorationPlan plan{start, steps};
//        auto back = avln::planners::go_back_walk(scan, plan);  // returns after each exploration
//        auto lazy = avln::planners::lazy_walk(scan, plan.observations(), plan.stop());  // late action
//        double tl = avln::graph::geodesic_length(paths, lazy);  // TL, as the evaluator charges it
//
// go-back: after exploring a direction the agent retraces its exploration back to the navigation
//   viewpoint, then makes the next exploration or the navigation move (the paper's "w/o lazy").
// lazy (supplement "Memory based Late Action-Taking"): the agent imagines moves onto viewpoints it has
//   already observed and walks only when it needs a viewpoint not yet observed, along the shortest path
//   of its memory graph (metres, visited viewpoints only, by default) from where it stands; at the end
//   it walks to the stop viewpoint the same way. It never uses an edge its memory does not know, and
//   its length never exceeds go-back's on the same plan.
// released rewrite (`late_action_taking`, A:agent.py:1893-1923, docs/agent.md section 4.4): HEAD's post-hoc
//   rewrite of the raw path with hop-count memory paths through ghosts; truncated at the first
//   occurrence of the final viewpoint, which is appended directly: the output may end with a jump
//   between non-adjacent viewpoints (the evaluator measures it geodesically) and repeats viewpoints.
// Every function only reads its arguments (scans, memory graphs, plans) and may run on several threads
// at once; none keeps a reference after it returns.
#pragma once

#include <avln/graph/data/trajectory.hpp>
#include <avln/graph/discrete_motion.hpp>
#include <avln/graph/memory_graph.hpp>
#include <avln/graph/scan.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <span>
#include <vector>

namespace avln::planners {

using Walk = std::vector<graph::VertexId>;

// One navigation step: explorations from the navigation viewpoint, then the move to the next one.
struct NavigationStep {
  // Each exploration is the walk out of the navigation viewpoint, which it does not repeat: its first
  // viewpoint is a neighbour of the navigation viewpoint, each later one a neighbour of the previous.
  std::vector<Walk> explorations;
  // The next navigation viewpoint, a neighbour; kNoVertex on the final step (the agent stops).
  graph::VertexId next = graph::kNoVertex;
};

struct ExplorationPlan {
  graph::VertexId start = graph::kNoVertex;
  std::vector<NavigationStep> steps;

  // Where the agent stops: the last navigation viewpoint.
  graph::VertexId stop() const;
  // The viewpoints the agent observes, in order: start, then per step its explorations' viewpoints and
  // the next navigation viewpoint (repeats kept).
  Walk observations() const;
  // The released code's raw path collapsed to viewpoints (docs/agent.md 4.3, Appendix B): [start], then per
  // step each exploration as [navigation viewpoint, walk...], then [navigation viewpoint, next]. The
  // final step's explorations are left out: the released code discards the exploration made at the
  // step where it stops (docs/agent.md 3.1 and 8), so the sequence ends at stop().
  Walk raw_sequence() const;
  // Throws planners::Error (file = scan name) naming the step and the viewpoint when a move is not
  // between graph neighbours or a viewpoint is out of range or excluded.
  void validate(const graph::Scan& scan) const;
};

// Validates the plan, then walks it returning after each exploration by retracing it.
Walk go_back_walk(const graph::Scan& scan, const ExplorationPlan& plan);

struct LazyOptions {
  graph::MemoryPathOptions path{graph::MemoryWeight::metres, false};
};

// The lazy walk for `observations` (first = start) ending at `stop`. The agent observes each viewpoint
// it needs when it first reaches it (graph::MemoryGraph::observe). Throws planners::Error naming the
// viewpoint when a needed viewpoint is not reachable in its memory graph (it never teleports), or when
// `stop` was never observed.
Walk lazy_walk(const graph::Scan& scan, std::span<const graph::VertexId> observations, graph::VertexId stop,
               LazyOptions options = {});

// HEAD's late_action_taking on a raw viewpoint sequence, with the episode's memory graph. Throws
// planners::Error when a newly visited viewpoint is not reachable in `memory`.
Walk released_lazy_rewrite(std::span<const graph::VertexId> raw, const graph::MemoryGraph& memory);

// The first release's process_traj (docs/agent.md 4.5): first occurrence of each viewpoint, in order, then
// the final entry. Consecutive entries need not be adjacent.
Walk first_visit_walk(std::span<const graph::VertexId> raw);

// The walk as simulator primitives, for a results file: the start pose (new_episode(walk[0], heading, 0)),
// then one entry per primitive, the MP shortest-path agent's turns, tilts and move toward each next
// entry (planners::Teacher::mp_walk). Repeated entries add nothing; a step between non-neighbours
// (the released rewrite's final jump) is walked along the scan's shortest path. Throws planners::Error
// when an entry cannot be reached.
graph::Trajectory walk_trajectory(const graph::DiscreteMotion& sim, const graph::ShortestPaths& paths,
                                  std::span<const graph::VertexId> walk, double heading);

// True when every consecutive pair is a navigation-graph edge.
bool is_walk(const graph::Scan& scan, std::span<const graph::VertexId> walk);

}  // namespace avln::planners
