// The R2R baseline agents of MP tasks/R2R/agent.py on the discrete motion model: stop, shortest path
// (the MP teacher's primitives) and a seeded random walker, plus a batch runner in episode order.
// Usage: using avln::planners::BaselineKind;
//        auto results = avln::planners::run_baseline(BaselineKind::shortest, scans, episodes, 1);
//
// Every agent starts at the episode's start viewpoint with the dataset heading (snapped) and elevation
// 0, and records (viewpoint, heading, elevation) first and after every primitive except the final stop.
// The functions only read their arguments and may run on several threads at once; a RandomAgent
// draws from its own generator (one agent per thread).
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/trajectory.hpp>
#include <avln/graph/discrete_motion.hpp>
#include <avln/graph/enum_names.hpp>
#include <avln/graph/scan_set.hpp>
#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

namespace avln::planners {

enum class BaselineKind { stop, shortest, random };

}  // namespace avln::planners

template <>
struct avln::EnumNames<avln::planners::BaselineKind> {
  using Kind = avln::planners::BaselineKind;
  static constexpr std::array<std::pair<Kind, std::string_view>, 3> table{
      {{Kind::stop, "stop"}, {Kind::shortest, "shortest"}, {Kind::random, "random"}}};
};

namespace avln::planners {

// "stop", "shortest" or "random" (avln::enum_name gives the name back); throws planners::Error
// naming the bad value and the choices otherwise.
BaselineKind parse_baseline_kind(std::string_view name);

// The start pose only.
graph::Trajectory run_stop_agent(const graph::DiscreteMotion& sim, graph::VertexId start, double heading);
// MP ShortestAgent: Teacher::mp_action until it says stop. Throws planners::Error when the goal is
// unreachable or the teacher does not reach it within a bounded number of primitives.
graph::Trajectory run_shortest_agent(const graph::DiscreteMotion& sim, const graph::ShortestPaths& paths,
                                     graph::VertexId start, double heading, graph::VertexId goal);

// MP RandomAgent with its own generator: per episode a counter uniform in [-11, 0]; then for up to 30
// primitives: stop once the counter reaches 5; turn right (+30 deg) while it is negative (counting);
// else move to navigable index 1 (counting), or turn right without counting when nothing is navigable.
class RandomAgent {
 public:
  explicit RandomAgent(std::uint64_t seed) : rng_(seed) {}
  graph::Trajectory run(const graph::DiscreteMotion& sim, graph::VertexId start, double heading);
  // Draws what run() would draw for `episodes` episodes (one counter each), so that the next run() is
  // the one a run over those episodes first would give.
  void skip(std::size_t episodes);

  static constexpr int kMaxPrimitives = 30;
  static constexpr int kMaxMoves = 5;

 private:
  std::mt19937_64 rng_;
};

// Runs one agent over `episodes` in order (the random agent draws from one generator seeded with
// `seed`, episode after episode, after skipping the draws of `preceding` episodes: a part of a list
// that starts at index `preceding` gets the trajectories of the whole list's run). Throws graph::Error
// / planners::Error naming the scan, episode or viewpoint on bad input.
std::vector<graph::EpisodeResult> run_baseline(BaselineKind kind, const graph::ScanSet& scans,
                                               const std::vector<graph::Episode>& episodes,
                                               std::uint64_t seed, std::size_t preceding = 0);

}  // namespace avln::planners
