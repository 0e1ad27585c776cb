// R2R-protocol routes in a synthetic house: start and goal in different rooms (neither on the stairs),
// the shortest path by the R2R route rule (graph::RouteRule: 4 to 6 edges, at least 5 m), a random
// initial heading (3 decimals) and the distance (2 decimals).
#include <avln/graph/data/route_rule.hpp>
#include <cmath>
#include <numbers>

#include "synthetic_house.hpp"

namespace avln::graph::synth {
namespace {

std::vector<int> rooms_of(const House& house, const Viewpoint& v) {
  if (v.place == Place::room) return {v.where};
  if (v.place == Place::door) {
    const Door& d = house.doors[static_cast<std::size_t>(v.where)];
    return {d.room_a, d.room_b};
  }
  return {};
}

bool share_a_room(const std::vector<int>& a, const std::vector<int>& b) {
  for (int x : a)
    for (int y : b)
      if (x == y) return true;
  return false;
}

}  // namespace

std::vector<Route> sample_routes(const House& house, const Scan& scan, const ShortestPaths& paths,
                                 Random& rng) {
  std::vector<VertexId> ends;
  for (VertexId v = 0; v < scan.size(); ++v)
    if (scan.is_node(v) && house.viewpoints[v].place != Place::stairs) ends.push_back(v);
  const RouteRule rule;
  std::vector<Route> out;
  for (VertexId s : ends) {
    for (VertexId g : ends) {
      if (s == g) continue;
      const double d = paths.distance(s, g);
      if (!rule.accepts_length(d)) continue;
      if (share_a_room(rooms_of(house, house.viewpoints[s]), rooms_of(house, house.viewpoints[g]))) continue;
      Route r;
      r.path = paths.path(s, g);
      if (!rule.accepts_edges(r.path.size() - 1)) continue;
      r.distance = std::round(d * 100) / 100;
      out.push_back(std::move(r));
    }
  }
  rng.shuffle(out);
  for (Route& r : out) r.heading = std::round(rng.uniform(0, 2 * std::numbers::pi) * 1000) / 1000;
  return out;
}

}  // namespace avln::graph::synth
