// Continuous paths between viewpoints: an OMPL planner seeded with the navigation graph, in the free
// space of a FreeSpaceMap. OMPL types stay out of this header.
// Usage: avln::planners::OmplPlanner planner(scan, avln::graph::FreeSpaceMap::build(scan));
//        auto path = planner.plan("cc34e917...", "e4ee5b0a...");  // path.waypoints, path.length
//
// The planner is OMPL's LazyPRM whose roadmap starts as the navigation graph (scan_planner_data);
// states are valid when they lie in free space, motions when FreeSpaceMap::segment_free holds. It
// returns the first path it validates, the shortest in its roadmap at that moment (A* with the
// straight-line heuristic): no longer than the graph's shortest path whenever all the graph's edges
// are free, as in a map built from the scan without occupied boxes. Then, optionally, it shortcuts
// the path greedily through free space. The roadmap's random
// samples come from a sampler seeded with `seed`: the same query and seed give the same path, unless
// the time limit stops the search first.
#pragma once

#include <Eigen/Core>
#include <avln/continuous/free_space_map.hpp>
#include <avln/graph/scan.hpp>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace avln::planners {

struct OmplPlanOptions {
  double time_limit = 1.0;        // seconds of planning at most
  unsigned max_iterations = 500;  // roadmap samples at most
  std::uint32_t seed = 1;         // seed of the roadmap sampler
  bool shortcut = true;           // greedy shortcutting of the solution through free space
};

struct OmplPath {
  std::vector<Eigen::Vector3d> waypoints;  // from the start camera to the goal camera; empty if unsolved
  double length = 0;                       // metres along the waypoints
  bool solved() const noexcept { return !waypoints.empty(); }
};

class OmplPlanner {
 public:
  // Keeps a reference to `scan`, which must outlive the planner.
  OmplPlanner(const graph::Scan& scan, graph::FreeSpaceMap map, OmplPlanOptions options = {});
  OmplPlanner(const graph::Scan&& scan, graph::FreeSpaceMap map, OmplPlanOptions options = {}) = delete;

  // Throws planners::Error for an index out of range, and when a viewpoint's camera is not in free
  // space (an excluded or isolated viewpoint); the viewpoint-id overload throws graph::Error for an
  // unknown id.
  OmplPath plan(graph::VertexId from, graph::VertexId to) const;
  OmplPath plan(std::string_view from, std::string_view to) const;

  const graph::FreeSpaceMap& map() const noexcept { return map_; }
  const OmplPlanOptions& options() const noexcept { return options_; }

 private:
  const graph::Scan* scan_;
  graph::FreeSpaceMap map_;
  OmplPlanOptions options_;
};

// The cameras along a graph path (e.g. ShortestPaths::path), for FreeSpaceMap::first_blocked_segment.
// Throws planners::Error for an index out of range.
std::vector<Eigen::Vector3d> graph_path_polyline(const graph::Scan& scan,
                                                 std::span<const graph::VertexId> path);
// Sum of segment lengths.
double polyline_length(std::span<const Eigen::Vector3d> polyline);

}  // namespace avln::planners
