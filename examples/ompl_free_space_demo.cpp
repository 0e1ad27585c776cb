// Builds the OctoMap free-space map of one scan, checks its navigation edges against it, and plans an
// OMPL path between two viewpoints (by default the two farthest apart along the graph).
// Usage: ompl_free_space_demo <scan>_connectivity.json [from-viewpoint to-viewpoint]
#include <fmt/format.h>
#include <ompl/util/Console.h>

#include <avln/continuous/free_space_map.hpp>
#include <avln/continuous/ompl_bridge.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/scan.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <chrono>
#include <cstdio>

namespace {

using avln::graph::VertexId;

std::pair<VertexId, VertexId> farthest_pair(const avln::graph::Scan& scan,
                                            const avln::graph::ShortestPaths& sp) {
  std::pair<VertexId, VertexId> best{0, 0};
  double longest = -1;
  for (VertexId u = 0; u < scan.size(); ++u)
    for (VertexId v = 0; v < scan.size(); ++v)
      if (sp.distance(u, v) != avln::graph::kInfinity && sp.distance(u, v) > longest) {
        longest = sp.distance(u, v);
        best = {u, v};
      }
  return best;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 4) {
    std::fprintf(stderr,
                 "usage: ompl_free_space_demo <scan>_connectivity.json [from-viewpoint to-viewpoint]\n");
    return 2;
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  try {
    const auto scan = avln::graph::Scan::load(argv[1]);
    const avln::graph::ShortestPaths sp(scan);

    auto start = std::chrono::steady_clock::now();
    auto map = avln::graph::FreeSpaceMap::build(scan);
    const double build_s = seconds_since(start);
    const auto bounds = map.known_bounds();
    fmt::print("scan {}: {} viewpoints, {} edges\n", scan.name(), scan.size(), scan.num_edges());
    fmt::print(
        "map: resolution {} m, {} leaves ({} free), free volume {:.2f} m^3, {:.1f} KiB, built in {:.1f} ms\n",
        map.resolution(), map.num_leaves(), map.num_free_leaves(), map.free_volume(),
        static_cast<double>(map.memory_bytes()) / 1024.0, build_s * 1e3);
    fmt::print("known space: [{:.2f}, {:.2f}] x [{:.2f}, {:.2f}] x [{:.2f}, {:.2f}] m\n", bounds.min.x(),
               bounds.max.x(), bounds.min.y(), bounds.max.y(), bounds.min.z(), bounds.max.z());

    std::size_t free_edges = 0;
    for (VertexId u = 0; u < scan.size(); ++u)
      for (VertexId v : scan.neighbors(u))
        if (u < v && map.segment_free(scan.position(u), scan.position(v))) ++free_edges;
    fmt::print("edges verified free: {}/{} ({:.1f}%)\n", free_edges, scan.num_edges(),
               scan.num_edges()
                   ? 100.0 * static_cast<double>(free_edges) / static_cast<double>(scan.num_edges())
                   : 0.0);

    const auto [from, to] =
        argc == 4 ? std::pair{scan.index(argv[2]), scan.index(argv[3])} : farthest_pair(scan, sp);
    const avln::planners::OmplPlanner planner(scan, std::move(map));
    start = std::chrono::steady_clock::now();
    const auto path = planner.plan(from, to);
    const double plan_s = seconds_since(start);
    fmt::print("OMPL path {} -> {}: ", scan.viewpoint_id(from), scan.viewpoint_id(to));
    if (!path.solved()) {
      fmt::print("not found within {} s\n", planner.options().time_limit);
      return 1;
    }
    const double graph_distance = sp.distance(from, to);
    fmt::print(
        "{} waypoints, length {:.3f} m vs graph distance {:.3f} m ({:.1f}% of it, {} graph hops), {:.1f} "
        "ms\n",
        path.waypoints.size(), path.length, graph_distance, 100.0 * path.length / graph_distance,
        sp.path(from, to).size() - 1, plan_s * 1e3);
    return 0;
  } catch (const avln::Error& e) {
    std::fprintf(stderr, "ompl_free_space_demo: error: %s\n", e.what());
    return 1;
  }
}
