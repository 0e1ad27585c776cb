// The shortest-path teacher: the next viewpoint toward a goal, the matching EnvDrop candidate index
// (STOP = candidates.size()), and the Matterport (MP) teacher's low-level simulator action.
// Usage: avln::planners::Teacher teacher(scans.scan(name), scans.paths(name));
//        std::size_t k = teacher.candidate_index(avln::graph::panorama_candidates(scan, u, view), u, goal);
//        auto a = teacher.mp_action(sim, state, goal);  // (index, heading, elevation), (0,0,0) = stop
//        state = teacher.mp_walk(sim, state, goal, trajectory);  // every primitive up to the goal
//
// A Teacher refers to its scan and shortest paths (they must outlive it; temporaries are refused) and
// changes nothing after construction: its const member functions may be called from several threads.
#pragma once

#include <avln/graph/data/trajectory.hpp>
#include <avln/graph/discrete_motion.hpp>
#include <avln/graph/panorama.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <span>

namespace avln::planners {

// A MatterSim makeAction triple: location index, heading and elevation direction (-1, 0 or +1).
struct MotionAction {
  int index = 0;
  int heading = 0;
  int elevation = 0;

  bool is_stop() const noexcept { return index == 0 && heading == 0 && elevation == 0; }
  bool operator==(const MotionAction&) const = default;
};

class Teacher {
 public:
  // Both must outlive the teacher; `paths` must be the shortest paths of `scan`.
  Teacher(const graph::Scan& scan, const graph::ShortestPaths& paths);
  Teacher(const graph::Scan&&, const graph::ShortestPaths&) = delete;
  Teacher(const graph::Scan&, const graph::ShortestPaths&&) = delete;
  Teacher(const graph::Scan&&, const graph::ShortestPaths&&) = delete;

  // Second viewpoint of the shortest path from -> goal, goal itself when from == goal.
  // Throws planners::Error when the goal is unreachable or an index is out of range.
  graph::VertexId next_hop(graph::VertexId from, graph::VertexId goal) const;
  // Index in `candidates` (panorama_candidates of `from`) of next_hop(from, goal), or
  // candidates.size() (STOP) when from == goal. Throws planners::Error when the next hop is not a candidate.
  std::size_t candidate_index(std::span<const graph::Candidate> candidates, graph::VertexId from,
                              graph::VertexId goal) const;
  // MP's _shortest_path_action: turn toward the next hop until |rel_heading| <= 30 deg (and, when the
  // view row allows, |rel_elevation| <= 30 deg), then move to it; level the camera and turn the shorter
  // way while it is not navigable; (0,0,0) at the goal.
  MotionAction mp_action(const graph::DiscreteMotion& sim, const graph::SimState& state,
                         graph::VertexId goal) const;
  // MP's shortest-path agent from `state` to `goal`: mp_action primitives applied with
  // sim.make_action until it says stop, each appended to `trajectory`; returns the state at the goal.
  // Throws planners::Error when the goal is unreachable, or naming both viewpoints when it is not
  // reached within 10 x (viewpoints + 1) primitives (6 turns, 2 tilts and a move per hop at most).
  graph::SimState mp_walk(const graph::DiscreteMotion& sim, graph::SimState state, graph::VertexId goal,
                          graph::Trajectory& trajectory) const;

  const graph::Scan& scan() const noexcept { return *scan_; }

 private:
  const graph::Scan* scan_;
  const graph::ShortestPaths* paths_;
};

}  // namespace avln::planners
