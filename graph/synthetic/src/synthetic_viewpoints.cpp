// Viewpoints of a synthetic house (doorways, stairs, rooms by dart throwing around the furniture) and
// its `visible` (line of sight through the walls) and `unobstructed` (walkable sight within range,
// thinned like the real graphs) relations; the navigation graph is made connected or rejected.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "synthetic_house.hpp"

namespace avln::graph::synth {
namespace {

double clearance(const Object& o, const Eigen::Vector2d& p) {
  const double dx = std::max({o.lo.x() - p.x(), 0.0, p.x() - o.hi.x()});
  const double dy = std::max({o.lo.y() - p.y(), 0.0, p.y() - o.hi.y()});
  return std::hypot(dx, dy);
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d - p).norm();
}

Viewpoint make_viewpoint(Random& rng, Eigen::Vector2d xy, int level, Place place, int where) {
  Viewpoint v;
  v.height = rng.uniform(1.45, 1.6);
  v.yaw = rng.uniform(0, 2 * std::numbers::pi);
  v.level = level;
  v.position = {xy.x(), xy.y(), level * kFloorHeight + v.height};
  v.place = place;
  v.where = where;
  return v;
}

class Placer {
 public:
  Placer(House& house, Random& rng, const SyntheticWorldOptions& options)
      : house_(house), rng_(rng), options_(options) {}

  void place_all() {
    auto& vps = house_.viewpoints;
    for (std::size_t d = 0; d < house_.doors.size(); ++d) {
      const Door& door = house_.doors[d];
      vps.push_back(make_viewpoint(rng_, door.center, door.level, Place::door, static_cast<int>(d)));
    }
    if (house_.stairs) {
      const Stairs& s = *house_.stairs;
      vps.push_back(make_viewpoint(rng_, s.bottom, 0, Place::room, s.lower_room));
      for (int k = 1; k <= 2; ++k) {
        Viewpoint v = make_viewpoint(rng_, s.bottom + (s.top - s.bottom) * k / 3.0, 0, Place::stairs, k);
        v.position.z() += kFloorHeight * k / 3.0;
        vps.push_back(v);
      }
      vps.push_back(make_viewpoint(rng_, s.top, 1, Place::room, s.upper_room));
    }
    for (std::size_t r = 0; r < house_.rooms.size(); ++r) place_in_room(static_cast<int>(r));
  }

 private:
  // Dart throwing over a 0.5 m lattice: kept away from walls, furniture, the stairs and other viewpoints.
  void place_in_room(int room) {
    const Room& r = house_.rooms[static_cast<std::size_t>(room)];
    std::vector<Eigen::Vector2d> lattice;
    for (double x = r.box.x0 + 0.6; x <= r.box.x1 - 0.6 + 1e-9; x += 0.5)
      for (double y = r.box.y0 + 0.6; y <= r.box.y1 - 0.6 + 1e-9; y += 0.5) lattice.push_back({x, y});
    rng_.shuffle(lattice);
    for (double needed : {0.45, 0.3}) {
      int placed = 0;
      for (const Eigen::Vector2d& base : lattice) {
        const Eigen::Vector2d p =
            base + Eigen::Vector2d(rng_.uniform(-0.15, 0.15), rng_.uniform(-0.15, 0.15));
        if (!usable(room, p, needed)) continue;
        house_.viewpoints.push_back(make_viewpoint(rng_, p, r.level, Place::room, room));
        ++placed;
      }
      if (placed > 0) return;
    }
  }

  bool usable(int room, const Eigen::Vector2d& p, double needed) const {
    const Room& r = house_.rooms[static_cast<std::size_t>(room)];
    for (const Object& o : house_.objects)
      if (o.blocks && o.room == room && clearance(o, p) < needed) return false;
    for (const Viewpoint& v : house_.viewpoints) {
      if (v.level != r.level && v.place != Place::stairs) continue;
      const double spacing = v.place == Place::room ? options_.viewpoint_spacing : 1.0;
      if ((v.position.head<2>() - p).norm() < spacing) return false;
    }
    if (house_.stairs && r.level == 0 &&
        distance_to_segment(p, house_.stairs->bottom, house_.stairs->top) < 0.7)
      return false;
    return true;
  }

  House& house_;
  Random& rng_;
  const SyntheticWorldOptions& options_;
};

using Matrix = std::vector<std::vector<std::uint8_t>>;

std::size_t count_components(const Matrix& edges, std::vector<int>& component) {
  const std::size_t n = edges.size();
  component.assign(n, -1);
  int next = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (component[s] >= 0) continue;
    std::vector<std::size_t> stack{s};
    component[s] = next;
    while (!stack.empty()) {
      const std::size_t u = stack.back();
      stack.pop_back();
      for (std::size_t v = 0; v < n; ++v) {
        if (edges[u][v] && component[v] < 0) {
          component[v] = next;
          stack.push_back(v);
        }
      }
    }
    ++next;
  }
  return static_cast<std::size_t>(next);
}

// Removes an edge when a detour through a common neighbour is at most 3% longer (longest first),
// as the real graphs rarely link a viewpoint past the one in between. Connectivity is kept: every
// removed edge has a detour of edges still present.
void thin(const House& house, Matrix& edges) {
  const std::size_t n = edges.size();
  auto length = [&](std::size_t i, std::size_t j) {
    return (house.viewpoints[i].position - house.viewpoints[j].position).norm();
  };
  std::vector<std::pair<std::size_t, std::size_t>> list;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (edges[i][j]) list.push_back({i, j});
  std::stable_sort(list.begin(), list.end(), [&](const auto& a, const auto& b) {
    return length(a.first, a.second) > length(b.first, b.second);
  });
  for (auto [i, j] : list) {
    const double direct = length(i, j);
    for (std::size_t k = 0; k < n; ++k) {
      if (k == i || k == j || !edges[i][k] || !edges[k][j]) continue;
      if (length(i, k) + length(k, j) <= 1.03 * direct) {
        edges[i][j] = edges[j][i] = 0;
        break;
      }
    }
  }
}

// Joins the other components to the first by their closest walkable pair (at most twice the range).
bool connect(const House& house, Matrix& edges, double range) {
  std::vector<int> component;
  while (count_components(edges, component) > 1) {
    double best = 2 * range;
    std::size_t bi = 0, bj = 0;
    bool found = false;
    const auto& vps = house.viewpoints;
    for (std::size_t i = 0; i < vps.size(); ++i) {
      if (component[i] != 0) continue;
      for (std::size_t j = 0; j < vps.size(); ++j) {
        if (component[j] == 0 || vps[i].level != vps[j].level || vps[i].place == Place::stairs ||
            vps[j].place == Place::stairs)
          continue;
        const double d = (vps[i].position - vps[j].position).norm();
        if (d < best &&
            clear_to_walk(house, vps[i].level, vps[i].position.head<2>(), vps[j].position.head<2>())) {
          best = d;
          bi = i;
          bj = j;
          found = true;
        }
      }
    }
    if (!found) return false;
    edges[bi][bj] = edges[bj][bi] = 1;
  }
  return true;
}

}  // namespace

bool place_viewpoints(House& house, Random& rng, const SyntheticWorldOptions& options) {
  Placer(house, rng, options).place_all();
  auto& vps = house.viewpoints;
  rng.shuffle(vps);  // file order carries no meaning in the real data either
  const std::size_t n = vps.size();
  house.visible.assign(n, std::vector<std::uint8_t>(n, 0));
  house.unobstructed.assign(n, std::vector<std::uint8_t>(n, 0));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Viewpoint& a = vps[i];
      const Viewpoint& b = vps[j];
      bool see = false, walk = false;
      if (a.place == Place::stairs || b.place == Place::stairs) {
        // The flight is a chain: bottom (level 0), step 1, step 2, top (level 1).
        auto step = [&](const Viewpoint& v) {
          if (v.place == Place::stairs) return v.where;
          if (!house.stairs) return -10;
          if (v.level == 0 && v.position.head<2>() == house.stairs->bottom) return 0;
          if (v.level == 1 && v.position.head<2>() == house.stairs->top) return 3;
          return -10;
        };
        see = walk = std::abs(step(a) - step(b)) == 1;
      } else if (a.level == b.level) {
        const Eigen::Vector2d pa = a.position.head<2>(), pb = b.position.head<2>();
        see = clear_of_walls(house, a.level, pa, pb);
        walk = see && (a.position - b.position).norm() <= options.max_edge_length &&
               clear_to_walk(house, a.level, pa, pb);
      }
      house.visible[i][j] = house.visible[j][i] = see ? 1 : 0;
      house.unobstructed[i][j] = house.unobstructed[j][i] = walk ? 1 : 0;
    }
  }
  thin(house, house.unobstructed);
  if (!connect(house, house.unobstructed, options.max_edge_length)) return false;

  // Half of the houses get one excluded duplicate panorama beside a room viewpoint, as the real scans do.
  if (rng.chance(0.5)) {
    std::vector<std::size_t> rooms;
    for (std::size_t i = 0; i < n; ++i)
      if (vps[i].place == Place::room) rooms.push_back(i);
    const std::size_t of = rng.pick(rooms);
    Viewpoint dup = vps[of];
    dup.position.x() += 0.03;
    dup.included = false;
    vps.push_back(dup);
    for (auto* m : {&house.visible, &house.unobstructed}) {
      for (std::size_t i = 0; i < n; ++i) (*m)[i].push_back((*m)[i][of] || i == of);
      std::vector<std::uint8_t> row(n + 1, 0);
      for (std::size_t i = 0; i < n; ++i) row[i] = (*m)[i][n];
      m->push_back(row);
    }
  }
  std::vector<std::string> ids;
  for (Viewpoint& v : vps) {
    do {
      const std::uint64_t high = rng.bits();
      const std::uint64_t low = rng.bits();
      v.id = fmt::format("{:016x}{:016x}", high, low);
    } while (std::find(ids.begin(), ids.end(), v.id) != ids.end());
    ids.push_back(v.id);
  }
  return true;
}

}  // namespace avln::graph::synth
