#include <fmt/format.h>

#include <avln/graph/seeded_random.hpp>
#include <avln/planners/baseline_agents.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/teacher.hpp>

namespace avln::planners {
namespace {

graph::TrajectoryEntry entry(const graph::DiscreteMotion& sim, const graph::SimState& state) {
  return {sim.scan().viewpoint_id(state.viewpoint), state.heading, state.elevation};
}

}  // namespace

BaselineKind parse_baseline_kind(std::string_view name) {
  if (name == "stop") return BaselineKind::stop;
  if (name == "shortest") return BaselineKind::shortest;
  if (name == "random") return BaselineKind::random;
  throw Error("", fmt::format("agent '{}'", name), "unknown baseline (expected stop, shortest or random)");
}

std::string_view to_string(BaselineKind kind) {
  switch (kind) {
    case BaselineKind::stop:
      return "stop";
    case BaselineKind::shortest:
      return "shortest";
    case BaselineKind::random:
      return "random";
  }
  return "unknown";
}

graph::Trajectory run_stop_agent(const graph::DiscreteMotion& sim, graph::VertexId start, double heading) {
  return {entry(sim, sim.new_episode(start, heading, 0.0))};
}

graph::Trajectory run_shortest_agent(const graph::DiscreteMotion& sim, const graph::ShortestPaths& paths,
                                     graph::VertexId start, double heading, graph::VertexId goal) {
  const graph::Scan& scan = sim.scan();
  const Teacher teacher(scan, paths);
  graph::SimState state = sim.new_episode(start, heading, 0.0);
  graph::Trajectory trajectory{entry(sim, state)};
  // Each hop needs at most 6 turns, 2 tilts and the move; a longer walk means the teacher is stuck.
  const std::size_t limit = 10 * (scan.size() + 1);
  for (;;) {
    const MotionAction action = teacher.mp_action(sim, state, goal);
    if (action.is_stop()) return trajectory;
    state = sim.make_action(state, action.index, action.heading, action.elevation);
    trajectory.push_back(entry(sim, state));
    if (trajectory.size() > limit)
      throw Error(scan.name(),
                  fmt::format("viewpoint {} -> {}", scan.viewpoint_id(start), scan.viewpoint_id(goal)),
                  fmt::format("shortest agent did not reach the goal in {} primitives", limit));
  }
}

graph::Trajectory RandomAgent::run(const graph::DiscreteMotion& sim, graph::VertexId start, double heading) {
  graph::SimState state = sim.new_episode(start, heading, 0.0);
  graph::Trajectory trajectory{entry(sim, state)};
  int counter = graph::uniform_int(rng_, -11, 0);
  for (int t = 0; t < kMaxPrimitives && counter < kMaxMoves; ++t) {
    if (counter < 0) {
      state = sim.make_action(state, 0, 1, 0);
      ++counter;
    } else if (sim.navigable(state).size() > 1) {
      state = sim.make_action(state, 1, 0, 0);
      ++counter;
    } else {
      state = sim.make_action(state, 0, 1, 0);
    }
    trajectory.push_back(entry(sim, state));
  }
  return trajectory;
}

std::vector<graph::EpisodeResult> run_baseline(BaselineKind kind, const graph::ScanSet& scans,
                                               const std::vector<graph::Episode>& episodes,
                                               std::uint64_t seed) {
  RandomAgent random(seed);
  std::vector<graph::EpisodeResult> results;
  results.reserve(episodes.size());
  for (const graph::Episode& episode : episodes) {
    const graph::Scan& scan = scans.scan(episode.scan);
    const graph::DiscreteMotion sim(scan);
    if (episode.path.empty()) throw Error(scan.name(), "episode " + episode.instr_id, "empty path");
    const graph::VertexId start = scan.index(episode.start());
    graph::EpisodeResult result{episode.instr_id, {}};
    switch (kind) {
      case BaselineKind::stop:
        result.trajectory = run_stop_agent(sim, start, episode.heading);
        break;
      case BaselineKind::shortest:
        if (!episode.has_goal())
          throw Error(scan.name(), "episode " + episode.instr_id, "no goal for the shortest agent");
        result.trajectory = run_shortest_agent(sim, scans.paths(episode.scan), start, episode.heading,
                                               scan.index(episode.goal()));
        break;
      case BaselineKind::random:
        result.trajectory = random.run(sim, start, episode.heading);
        break;
    }
    results.push_back(std::move(result));
  }
  return results;
}

}  // namespace avln::planners
