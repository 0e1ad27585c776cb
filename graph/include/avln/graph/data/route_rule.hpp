// The R2R route rule: which shortest paths count as R2R-like routes. Shared by the planners' route
// sampler and the synthetic world, so that both draw routes by one definition.
// Usage: const avln::graph::RouteRule rule;  // 4..6 edges, >= 5 m
//        if (s != g && rule.accepts_length(paths.distance(s, g)) && rule.accepts_edges(edges)) ...
//
// A route is an ordered pair (start, goal), start != goal, joined by the shortest path; it is R2R-like
// when that path has min_edges..max_edges edges and is at least min_length metres long (a finite
// distance). Callers add their own conditions (exclusions; the synthetic world: different rooms).
#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>

namespace avln::graph {

struct RouteRule {
  std::size_t min_edges = 4;
  std::size_t max_edges = 6;
  double min_length = 5.0;  // metres

  bool accepts_length(double metres) const noexcept { return std::isfinite(metres) && metres >= min_length; }
  bool accepts_edges(std::size_t edges) const noexcept { return edges >= min_edges && edges <= max_edges; }
  // What makes the rule unusable (1 <= min_edges <= max_edges, min_length finite and >= 0), or nothing.
  std::optional<std::string> problem() const;
};

}  // namespace avln::graph
