#include <fmt/format.h>

#include <avln/graph/data/route_rule.hpp>

namespace avln::graph {

std::optional<std::string> RouteRule::problem() const {
  if (min_edges < 1 || min_edges > max_edges)
    return fmt::format("need 1 <= min_edges <= max_edges, got {}..{}", min_edges, max_edges);
  if (!std::isfinite(min_length) || min_length < 0)
    return fmt::format("min_length must be a finite non-negative number, got {}", min_length);
  return std::nullopt;
}

}  // namespace avln::graph
