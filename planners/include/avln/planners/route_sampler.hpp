// Sampling new navigation routes by the R2R protocol (start/goal pairs, the shortest path between them,
// then the edge-count and length filters), for speaker augmentation and pre-exploration of given scans,
// and reading/writing them in R2R format.
// Usage: auto sample = avln::planners::sample_routes(scans, names, 5000, exclusions, {.seed = 1});
//        write_text_file_atomic("routes.json", avln::planners::routes_json(scans, sample.routes));
//
// Protocol (docs/conventions.md 3.3): every ordered pair (start, goal), start != goal, whose shortest path
// has min_edges..max_edges edges and is at least min_length metres long is a candidate route; a route
// in the exclusions (same scan, start and goal) never is. Scans receive routes in proportion to the
// yield of drawing raw start/goal pairs in proportion to their size (viewpoints) and filtering them:
// weight = nodes x (candidate pairs / ordered pairs), largest remainder rounding, capped at the
// candidates a scan has, the overflow going to the other scans. Inside a scan the routes are a uniform
// sample without replacement, or, with `match` (a reference distribution, e.g. R2R train's), a
// weighted one that follows the reference's joint (edge count, length decile) histogram: successive
// draws without replacement pick a (edges, length bin) cell with probability proportional to
// weight x its remaining candidates, weight = reference share of the cell / the scan's candidate
// share of it, then a uniform candidate of the cell (cells the reference lacks get weight 0 and are
// drawn only once nothing else remains). The per-scan allocation is the same either way. Each route
// gets a uniform start heading in [0, 2pi) with 3 decimals.
// Same seed, same bytes (mt19937_64 and graph::uniform_below).
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/route_rule.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/route_distribution.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace avln::planners {

// The route rule (graph::RouteRule, shared with the synthetic world): 4..6 edges, >= 5 m by default.
using RouteBounds = graph::RouteRule;

// (scan, start, goal) triples never to sample again.
class RouteExclusions {
 public:
  void add(const std::string& scan, const std::string& start, const std::string& goal);
  // Adds every record of an R2R-format file (start = path front, goal = path back); throws
  // graph::Error (graph::Dataset::load) naming the file and the record when it is not R2R format.
  void add_file(const std::filesystem::path& file);
  bool contains(const std::string& scan, const std::string& start, const std::string& goal) const;
  std::size_t size() const noexcept { return keys_.size(); }
  // The excluded (start, goal) pairs of one scan.
  const std::vector<std::pair<std::string, std::string>>* of_scan(const std::string& scan) const;

 private:
  std::unordered_map<std::string, std::vector<std::pair<std::string, std::string>>> by_scan_;
  std::unordered_set<std::string> keys_;
};

struct SampledRoute {
  std::size_t scan = 0;  // index into the ScanSet
  std::vector<graph::VertexId> path;
  double heading = 0;   // radians, 3 decimals
  double distance = 0;  // metres, rounded to 2 decimals
};

struct RouteSample {
  std::vector<SampledRoute> routes;  // grouped by scan, in the order the scans were given
  std::size_t requested = 0;
  std::size_t available = 0;  // candidate routes of the scans (after exclusions)
  // True when fewer routes than requested exist: every available one was written.
  bool short_of_request() const noexcept { return routes.size() < requested; }
};

struct RouteSamplerOptions {
  RouteBounds bounds;
  std::uint64_t seed = 0;
  std::optional<RouteDistribution> match =
      std::nullopt;  // follow this distribution (see above); none: uniform
  // Called after each scan's candidates and after each scan's draw: (steps done, 2 x scans).
  std::function<void(std::size_t done, std::size_t total)> on_progress = {};
};

inline constexpr std::size_t kAllRoutes = std::numeric_limits<std::size_t>::max();

// Samples `count` routes (kAllRoutes: every candidate) over `scan_names` (each must be in `scans`).
// Throws planners::Error for an empty scan list, an unknown scan or inconsistent bounds.
RouteSample sample_routes(const graph::ScanSet& scans, std::span<const std::string> scan_names,
                          std::size_t count, const RouteExclusions& exclusions,
                          const RouteSamplerOptions& options = {});

// R2R-format JSON of the routes: path_id (first_path_id, +1 each), scan, path, heading, distance,
// "instructions": [].
std::string routes_json(const graph::ScanSet& scans, std::span<const SampledRoute> routes,
                        long long first_path_id = 0);

// Summary of a route file for `avln routes stats`: edges histogram and length quartiles.
struct RouteStats {
  std::size_t routes = 0;
  std::vector<std::pair<std::size_t, std::size_t>> edges;  // (edges, count), ascending
  std::size_t with_distance = 0;
  double quartiles[3] = {0, 0, 0};  // of `distance` (linear interpolation, as numpy.percentile)
};
RouteStats route_stats(std::span<const graph::PathRecord> routes);

}  // namespace avln::planners
