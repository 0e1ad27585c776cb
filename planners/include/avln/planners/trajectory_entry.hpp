// An agent's simulator state as one entry of an official-format trajectory (viewpoint id, heading,
// elevation): what every planners agent records after each primitive.
// Usage: avln::graph::Trajectory t{avln::planners::trajectory_entry(sim.scan(), state)};
#pragma once

#include <avln/graph/data/trajectory.hpp>
#include <avln/graph/discrete_motion.hpp>

namespace avln::planners {

inline graph::TrajectoryEntry trajectory_entry(const graph::Scan& scan, const graph::SimState& state) {
  return {scan.viewpoint_id(state.viewpoint), state.heading, state.elevation};
}

}  // namespace avln::planners
