#include <fmt/format.h>

#include <avln/graph/seeded_random.hpp>
#include <avln/planners/baseline_agents.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/teacher.hpp>
#include <avln/planners/trajectory_entry.hpp>

namespace avln::planners {

BaselineKind parse_baseline_kind(std::string_view name) {
  if (const auto kind = parse_enum<BaselineKind>(name)) return *kind;
  throw Error("", fmt::format("agent '{}'", name),
              "unknown baseline (expected one of: " + enum_choices<BaselineKind>() + ")");
}

graph::Trajectory run_stop_agent(const graph::DiscreteMotion& sim, graph::VertexId start, double heading) {
  return {trajectory_entry(sim.scan(), sim.new_episode(start, heading, 0.0))};
}

graph::Trajectory run_shortest_agent(const graph::DiscreteMotion& sim, const graph::ShortestPaths& paths,
                                     graph::VertexId start, double heading, graph::VertexId goal) {
  const graph::SimState state = sim.new_episode(start, heading, 0.0);
  graph::Trajectory trajectory{trajectory_entry(sim.scan(), state)};
  Teacher(sim.scan(), paths).mp_walk(sim, state, goal, trajectory);
  return trajectory;
}

graph::Trajectory RandomAgent::run(const graph::DiscreteMotion& sim, graph::VertexId start, double heading) {
  graph::SimState state = sim.new_episode(start, heading, 0.0);
  graph::Trajectory trajectory{trajectory_entry(sim.scan(), state)};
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
    trajectory.push_back(trajectory_entry(sim.scan(), state));
  }
  return trajectory;
}

void RandomAgent::skip(std::size_t episodes) {
  for (std::size_t k = 0; k < episodes; ++k) graph::uniform_int(rng_, -11, 0);
}

std::vector<graph::EpisodeResult> run_baseline(BaselineKind kind, const graph::ScanSet& scans,
                                               const std::vector<graph::Episode>& episodes,
                                               std::uint64_t seed, std::size_t preceding) {
  RandomAgent random(seed);
  if (kind == BaselineKind::random) random.skip(preceding);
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
