// One agent pose per simulator primitive, as the official R2R result format records it.
// Usage: avln::graph::Trajectory t{{"cc34e917...", 0.0, 0.0}};
#pragma once

#include <string>
#include <vector>

namespace avln::graph {

struct TrajectoryEntry {
  std::string viewpoint;  // viewpoint id
  double heading = 0;     // radians, MatterSim convention (0 = +y, clockwise positive)
  double elevation = 0;   // radians, positive looks up

  bool operator==(const TrajectoryEntry&) const = default;
};

using Trajectory = std::vector<TrajectoryEntry>;

// One entry of an official-format results file: {"instr_id": ..., "trajectory": [[vp, h, e], ...]}.
struct EpisodeResult {
  std::string instr_id;
  Trajectory trajectory;
};

}  // namespace avln::graph
