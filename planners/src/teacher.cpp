#include <fmt/format.h>

#include <avln/planners/error.hpp>
#include <avln/planners/teacher.hpp>
#include <avln/planners/trajectory_entry.hpp>
#include <cmath>
#include <numbers>

namespace avln::planners {

using graph::VertexId;

Teacher::Teacher(const graph::Scan& scan, const graph::ShortestPaths& paths) : scan_(&scan), paths_(&paths) {
  if (paths.size() != scan.size())
    throw Error(scan.name(), "shortest paths",
                fmt::format("computed for {} viewpoints, the scan has {}", paths.size(), scan.size()));
}

VertexId Teacher::next_hop(VertexId from, VertexId goal) const {
  if (from >= scan_->size() || goal >= scan_->size())
    throw Error(scan_->name(), fmt::format("viewpoint index {} -> {}", from, goal), "out of range");
  if (from == goal) return goal;
  const VertexId hop = paths_->next_hop(from, goal);
  if (hop == graph::kNoVertex)
    throw Error(scan_->name(),
                fmt::format("viewpoint {} -> {}", scan_->viewpoint_id(from), scan_->viewpoint_id(goal)),
                "goal unreachable");
  return hop;
}

std::size_t Teacher::candidate_index(std::span<const graph::Candidate> candidates, VertexId from,
                                     VertexId goal) const {
  const VertexId hop = next_hop(from, goal);
  if (hop == from) return candidates.size();
  for (std::size_t k = 0; k < candidates.size(); ++k)
    if (candidates[k].viewpoint == hop) return k;
  throw Error(scan_->name(),
              fmt::format("viewpoint {} -> {}", scan_->viewpoint_id(from), scan_->viewpoint_id(hop)),
              "next hop is not among the candidates");
}

MotionAction Teacher::mp_action(const graph::DiscreteMotion& sim, const graph::SimState& state,
                                VertexId goal) const {
  constexpr double kThirty = std::numbers::pi / 6.0;
  const VertexId hop = next_hop(state.viewpoint, goal);
  if (hop == state.viewpoint) return {};
  const int row = state.view_index / graph::kHeadingCount;
  const auto nav = sim.navigable(state);
  for (std::size_t i = 0; i < nav.size(); ++i) {
    if (nav[i].viewpoint != hop) continue;
    if (nav[i].rel_heading > kThirty) return {0, 1, 0};
    if (nav[i].rel_heading < -kThirty) return {0, -1, 0};
    if (nav[i].rel_elevation > kThirty && row < 2) return {0, 0, 1};
    if (nav[i].rel_elevation < -kThirty && row > 0) return {0, 0, -1};
    return {static_cast<int>(i), 0, 0};
  }
  if (row == 0) return {0, 0, 1};
  if (row == 2) return {0, 0, -1};
  // The Python envs subtract the simulator's float32 position from the graph's float64 one.
  const Eigen::Vector3d target = scan_->position(hop) - scan_->position_f32(state.viewpoint).cast<double>();
  double target_heading = std::numbers::pi / 2.0 - std::atan2(target.y(), target.x());
  if (target_heading < 0) target_heading += 2.0 * std::numbers::pi;
  const double h = state.heading;
  if (h > target_heading && h - target_heading < std::numbers::pi) return {0, -1, 0};
  if (target_heading > h && target_heading - h > std::numbers::pi) return {0, -1, 0};
  return {0, 1, 0};
}

graph::SimState Teacher::mp_walk(const graph::DiscreteMotion& sim, graph::SimState state, VertexId goal,
                                 graph::Trajectory& trajectory) const {
  const VertexId start = state.viewpoint;
  const std::size_t limit = 10 * (scan_->size() + 1);
  for (std::size_t n = 0;; ++n) {
    const MotionAction action = mp_action(sim, state, goal);
    if (action.is_stop()) return state;
    if (n == limit)
      throw Error(scan_->name(),
                  fmt::format("viewpoint {} -> {}", scan_->viewpoint_id(start), scan_->viewpoint_id(goal)),
                  fmt::format("the MP teacher did not reach the goal in {} primitives", limit));
    state = sim.make_action(state, action.index, action.heading, action.elevation);
    trajectory.push_back(trajectory_entry(*scan_, state));
  }
}

}  // namespace avln::planners
