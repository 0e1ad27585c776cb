// Straight lines through a synthetic house: through walls (door openings let sight pass) and, for
// walking, also around the furniture that stands on the floor.
#include <algorithm>
#include <cmath>

#include "synthetic_house.hpp"

namespace avln::graph::synth {
namespace {

// Does segment a-b cross the axis-aligned wall w? Touching a wall line inside an opening does not count.
bool crosses(const Wall& w, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const bool along_y = w.a.x() == w.b.x();
  const int across = along_y ? 0 : 1;
  const int along = along_y ? 1 : 0;
  const double line = w.a[across];
  const double lo = std::min(w.a[along], w.b[along]);
  const double hi = std::max(w.a[along], w.b[along]);
  const double da = a[across] - line;
  const double db = b[across] - line;
  if ((da > 0 && db > 0) || (da < 0 && db < 0)) return false;
  if (da == 0 && db == 0) return std::max(a[along], b[along]) > lo && std::min(a[along], b[along]) < hi;
  const double t = da / (da - db);
  const double q = a[along] + t * (b[along] - a[along]);
  const double slack = kWallThickness / 2;
  return q >= lo - slack && q <= hi + slack;
}

// Liang-Barsky: does segment a-b enter the box [lo, hi] (xy)?
bool enters(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector2d& a,
            const Eigen::Vector2d& b) {
  double t0 = 0, t1 = 1;
  const Eigen::Vector2d d = b - a;
  for (int axis = 0; axis < 2; ++axis) {
    if (d[axis] == 0) {
      if (a[axis] <= lo[axis] || a[axis] >= hi[axis]) return false;
      continue;
    }
    double ta = (lo[axis] - a[axis]) / d[axis];
    double tb = (hi[axis] - a[axis]) / d[axis];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 >= t1) return false;
  }
  return true;
}

}  // namespace

bool clear_of_walls(const House& house, int level, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::none_of(house.walls.begin(), house.walls.end(),
                      [&](const Wall& w) { return w.level == level && crosses(w, a, b); });
}

bool clear_to_walk(const House& house, int level, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  if (!clear_of_walls(house, level, a, b)) return false;
  for (const Object& o : house.objects) {
    if (!o.blocks || house.rooms[static_cast<std::size_t>(o.room)].level != level) continue;
    if (enters(o.lo, o.hi, a, b)) return false;
  }
  return true;
}

}  // namespace avln::graph::synth
