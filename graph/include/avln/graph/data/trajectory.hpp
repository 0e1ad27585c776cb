// One agent pose per simulator primitive, as the official R2R result format records it.
// Usage: avln::graph::Trajectory t{{"cc34e917...", 0.0, 0.0}};
//        auto path = avln::graph::without_consecutive_repeats(t, &avln::graph::TrajectoryEntry::viewpoint);
#pragma once

#include <functional>
#include <ranges>
#include <string>
#include <type_traits>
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

// The items of `items` (each projected by `proj`) with consecutive repeats removed: a trajectory's
// viewpoints without its turns in place, a vertex walk without its repeats.
template <std::ranges::input_range R, class Proj = std::identity>
auto without_consecutive_repeats(const R& items, Proj proj = {}) {
  using Value = std::remove_cvref_t<std::invoke_result_t<Proj&, std::ranges::range_reference_t<const R>>>;
  std::vector<Value> out;
  for (auto&& item : items) {
    decltype(auto) value = std::invoke(proj, item);
    if (out.empty() || out.back() != value) out.push_back(value);
  }
  return out;
}

}  // namespace avln::graph
