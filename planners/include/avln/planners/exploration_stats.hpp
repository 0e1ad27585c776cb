// The exploration statistics of the paper's supplement over a set of ActiveNavigator runs: how often
// and how far the agent explores, how exploration changes its navigation decisions, and what it costs
// in trajectory length (TL).
// Usage: auto runs = active_navigator.run_all(episodes, 64);
//        auto stats = avln::planners::exploration_stats(runs, episodes, scans);
//        std::puts(stats.to_json().c_str());  stats.print(stdout);
//
// Counts are over navigation steps (each scoring of a navigation viewpoint). "Before" and "after" are
// the argmax of the navigation logits before the step's exploration and after it; "right" means equal
// to the shortest-path teacher's action. TL is the geodesic length of the mover's walk; the navigation
// TL that of the navigation viewpoints alone; the exploration TL their difference.
#pragma once

#include <avln/graph/scan_set.hpp>
#include <avln/planners/active_navigator.hpp>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

namespace avln::planners {

struct ExplorationStats {
  std::size_t episodes = 0;
  std::size_t navigation_steps = 0;
  std::size_t exploring_steps = 0;     // steps that explored at least one direction
  std::size_t offered_directions = 0;  // sum of K over navigation steps
  std::size_t directions = 0;          // directions explored
  std::size_t exploration_viewpoints = 0;
  std::vector<std::size_t> length_histogram;    // [s - 1]: directions explored for s viewpoints
  std::size_t changed = 0;                      // exploring steps whose best action changed
  std::size_t wrong_before = 0, corrected = 0;  // exploring steps with a teacher: wrong before / right after
  std::size_t right_before = 0, broken = 0;     // right before / wrong after
  double tl = 0, navigation_tl = 0;             // means over episodes (metres)
  std::size_t successes = 0;
  double tl_successes = 0, tl_failures = 0;  // means over successful / failed episodes

  double exploration_rate() const;               // exploring steps / navigation steps
  double direction_rate() const;                 // directions explored / directions offered (released)
  double directions_per_exploring_step() const;  // paper: 1.82
  double steps_per_direction() const;            // paper: 2.05
  double changed_rate() const;                   // paper: 75.1%
  double corrected_rate() const;                 // P(right after | wrong before)
  double broken_rate() const;                    // P(wrong after | right before)
  double exploration_tl() const { return tl - navigation_tl; }

  // One JSON object with the counts, the rates and the TLs.
  std::string to_json() const;
  // A short table.
  void print(std::FILE* out) const;
};

// Throws planners::Error when the runs and episodes differ in number, or an episode's scan or goal is
// unknown. `success_distance` decides success (distance of the final viewpoint to the goal, strictly less).
ExplorationStats exploration_stats(std::span<const ActiveEpisode> runs,
                                   std::span<const graph::Episode> episodes, const graph::ScanSet& scans,
                                   double success_distance = 3.0);

}  // namespace avln::planners
