#include <fmt/format.h>

#include <avln/planners/error.hpp>
#include <avln/planners/movers.hpp>
#include <avln/planners/teacher.hpp>
#include <avln/planners/trajectory_entry.hpp>
#include <unordered_set>

namespace avln::planners {
namespace {

using graph::VertexId;

std::string name_of(const graph::Scan& scan, VertexId v) {
  return v < scan.size() ? scan.viewpoint_id(v) : fmt::format("index {}", v);
}

void check_viewpoint(const graph::Scan& scan, VertexId v, const std::string& where) {
  if (v >= scan.size()) throw Error(scan.name(), where, fmt::format("viewpoint index {} out of range", v));
  if (!scan.included(v))
    throw Error(scan.name(), where, "viewpoint " + scan.viewpoint_id(v) + " is excluded");
}

void check_move(const graph::Scan& scan, VertexId from, VertexId to, const std::string& where) {
  check_viewpoint(scan, to, where);
  if (!scan.adjacent(from, to))
    throw Error(
        scan.name(), where,
        fmt::format("viewpoint {} is not a neighbour of {}", scan.viewpoint_id(to), scan.viewpoint_id(from)));
}

void append_tail(Walk& walk, const std::vector<VertexId>& path) {
  walk.insert(walk.end(), path.begin() + 1, path.end());
}

}  // namespace

VertexId ExplorationPlan::stop() const {
  VertexId at = start;
  for (const NavigationStep& step : steps)
    if (step.next != graph::kNoVertex) at = step.next;
  return at;
}

Walk ExplorationPlan::observations() const {
  Walk out{start};
  for (const NavigationStep& step : steps) {
    for (const Walk& e : step.explorations) out.insert(out.end(), e.begin(), e.end());
    if (step.next != graph::kNoVertex) out.push_back(step.next);
  }
  return out;
}

Walk ExplorationPlan::raw_sequence() const {
  Walk out{start};
  VertexId at = start;
  for (const NavigationStep& step : steps) {
    if (step.next == graph::kNoVertex) break;
    for (const Walk& e : step.explorations) {
      out.push_back(at);
      out.insert(out.end(), e.begin(), e.end());
    }
    out.push_back(at);
    out.push_back(step.next);
    at = step.next;
  }
  return out;
}

void ExplorationPlan::validate(const graph::Scan& scan) const {
  check_viewpoint(scan, start, "start");
  VertexId at = start;
  for (std::size_t t = 0; t < steps.size(); ++t) {
    const NavigationStep& step = steps[t];
    for (std::size_t k = 0; k < step.explorations.size(); ++k) {
      const Walk& e = step.explorations[k];
      if (e.empty())
        throw Error(scan.name(), fmt::format("step {} exploration {}", t, k), "empty exploration");
      VertexId prev = at;
      for (std::size_t i = 0; i < e.size(); ++i) {
        check_move(scan, prev, e[i], fmt::format("step {} exploration {} entry {}", t, k, i));
        prev = e[i];
      }
    }
    if (step.next == graph::kNoVertex) {
      if (t + 1 != steps.size())
        throw Error(scan.name(), fmt::format("step {}", t), "only the last step may stop");
      continue;
    }
    check_move(scan, at, step.next, fmt::format("step {} next", t));
    at = step.next;
  }
}

Walk go_back_walk(const graph::Scan& scan, const ExplorationPlan& plan) {
  plan.validate(scan);
  Walk walk{plan.start};
  VertexId at = plan.start;
  for (const NavigationStep& step : plan.steps) {
    for (const Walk& e : step.explorations) {
      walk.insert(walk.end(), e.begin(), e.end());
      walk.insert(walk.end(), e.rbegin() + 1, e.rend());
      walk.push_back(at);
    }
    if (step.next != graph::kNoVertex) {
      walk.push_back(step.next);
      at = step.next;
    }
  }
  return walk;
}

Walk lazy_walk(const graph::Scan& scan, std::span<const VertexId> observations, VertexId stop,
               LazyOptions options) {
  if (observations.empty()) throw Error(scan.name(), "observations", "empty: the start viewpoint is needed");
  check_viewpoint(scan, observations.front(), "start");
  graph::MemoryGraph memory(scan);
  memory.observe(observations.front());
  Walk walk{observations.front()};
  for (std::size_t i = 1; i < observations.size(); ++i) {
    const VertexId v = observations[i];
    if (memory.visited(v)) continue;  // imagined: the agent already holds this view
    check_viewpoint(scan, v, fmt::format("observation {}", i));
    const auto path = memory.find_path(walk.back(), v, options.path);
    if (!path)
      throw Error(
          scan.name(), "viewpoint " + scan.viewpoint_id(v),
          fmt::format("needed viewpoint (observation {}) is not reachable in the memory graph from {}", i,
                      scan.viewpoint_id(walk.back())));
    append_tail(walk, *path);
    memory.observe(v);
  }
  if (!memory.visited(stop))
    throw Error(scan.name(), "viewpoint " + name_of(scan, stop), "stop viewpoint was never observed");
  append_tail(walk, memory.shortest_path(walk.back(), stop, options.path));
  return walk;
}

Walk released_lazy_rewrite(std::span<const VertexId> raw, const graph::MemoryGraph& memory) {
  if (raw.empty()) return {};
  const graph::MemoryPathOptions hops{graph::MemoryWeight::hops, true};
  Walk out{raw.front()};
  std::unordered_set<VertexId> seen{raw.front()};
  for (VertexId p : raw) {
    if (seen.contains(p)) continue;
    if (p == raw.back()) break;
    const auto tunnel = memory.find_path(out.back(), p, hops);
    if (!tunnel)
      throw Error(memory.scan().name(), "viewpoint " + name_of(memory.scan(), p),
                  "not reachable in the memory graph from " + name_of(memory.scan(), out.back()));
    out.insert(out.end(), tunnel->begin(), tunnel->end());
    seen.insert(p);
  }
  out.push_back(raw.back());
  return out;
}

Walk first_visit_walk(std::span<const VertexId> raw) {
  Walk out;
  std::unordered_set<VertexId> seen;
  for (VertexId p : raw)
    if (seen.insert(p).second) out.push_back(p);
  if (!raw.empty()) out.push_back(raw.back());
  return out;
}

graph::Trajectory walk_trajectory(const graph::DiscreteMotion& sim, const graph::ShortestPaths& paths,
                                  std::span<const VertexId> walk, double heading) {
  const graph::Scan& scan = sim.scan();
  if (walk.empty()) throw Error(scan.name(), "walk", "empty");
  const Teacher teacher(scan, paths);
  graph::SimState state = sim.new_episode(walk.front(), heading, 0.0);
  graph::Trajectory out{trajectory_entry(scan, state)};
  for (std::size_t i = 1; i < walk.size(); ++i) state = teacher.mp_walk(sim, state, walk[i], out);
  return out;
}

bool is_walk(const graph::Scan& scan, std::span<const VertexId> walk) {
  for (std::size_t i = 1; i < walk.size(); ++i)
    if (walk[i - 1] >= scan.size() || walk[i] >= scan.size() || !scan.adjacent(walk[i - 1], walk[i]))
      return false;
  return true;
}

}  // namespace avln::planners
