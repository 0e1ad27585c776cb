// Floor plans of synthetic houses: a rectangular footprint split into rooms (binary space
// partition), typed rooms, doors along a random spanning tree plus extra doors, walls with the door
// openings cut out, and a straight flight of stairs when the house has two levels.
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>

#include "synthetic_house.hpp"

namespace avln::graph::synth {

namespace {

constexpr double kMinRoomSide = 2.6;
constexpr double kMinDoorWall = 1.6;  // shared wall length that can hold a door

double snap(double x) { return std::round(x * 10) / 10; }

// Splits `footprint` into `count` rooms, always splitting the largest room that can be split.
std::vector<Rect> partition(const Rect& footprint, int count, Random& rng) {
  std::vector<Rect> rooms{footprint};
  while (static_cast<int>(rooms.size()) < count) {
    int best = -1;
    double best_area = 0;
    for (std::size_t i = 0; i < rooms.size(); ++i) {
      const Rect& r = rooms[i];
      const double area = r.width() * r.depth();
      if (std::max(r.width(), r.depth()) >= 2 * kMinRoomSide && area > best_area) {
        best = static_cast<int>(i);
        best_area = area;
      }
    }
    if (best < 0) break;
    Rect r = rooms[static_cast<std::size_t>(best)];
    Rect a = r, b = r;
    if (r.width() >= r.depth()) {
      const double cut = std::clamp(snap(r.x0 + r.width() * rng.uniform(0.38, 0.62)), r.x0 + kMinRoomSide,
                                    r.x1 - kMinRoomSide);
      a.x1 = cut;
      b.x0 = cut;
    } else {
      const double cut = std::clamp(snap(r.y0 + r.depth() * rng.uniform(0.38, 0.62)), r.y0 + kMinRoomSide,
                                    r.y1 - kMinRoomSide);
      a.y1 = cut;
      b.y0 = cut;
    }
    rooms[static_cast<std::size_t>(best)] = a;
    rooms.push_back(b);
  }
  return rooms;
}

struct SharedWall {
  int a = 0, b = 0;
  bool along_y = false;
  double line = 0, lo = 0, hi = 0;
};

std::vector<SharedWall> shared_walls(const House& house, int level) {
  std::vector<SharedWall> out;
  const auto& rooms = house.rooms;
  for (std::size_t i = 0; i < rooms.size(); ++i) {
    for (std::size_t j = i + 1; j < rooms.size(); ++j) {
      if (rooms[i].level != level || rooms[j].level != level) continue;
      const Rect& p = rooms[i].box;
      const Rect& q = rooms[j].box;
      auto touch = [](double u, double v) { return std::fabs(u - v) < 1e-9; };
      SharedWall w{static_cast<int>(i), static_cast<int>(j)};
      if (touch(p.x1, q.x0) || touch(q.x1, p.x0)) {
        w.along_y = true;
        w.line = touch(p.x1, q.x0) ? p.x1 : p.x0;
        w.lo = std::max(p.y0, q.y0);
        w.hi = std::min(p.y1, q.y1);
      } else if (touch(p.y1, q.y0) || touch(q.y1, p.y0)) {
        w.line = touch(p.y1, q.y0) ? p.y1 : p.y0;
        w.lo = std::max(p.x0, q.x0);
        w.hi = std::min(p.x1, q.x1);
      } else {
        continue;
      }
      if (w.hi - w.lo >= kMinDoorWall) out.push_back(w);
    }
  }
  return out;
}

// Union-find root with path halving.
std::size_t find_root(std::vector<std::size_t>& parent, std::size_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Doors along a random spanning tree of the shared walls, plus some extra ones (rooms with two doors).
bool add_doors(House& house, int level, Random& rng) {
  auto walls = shared_walls(house, level);
  rng.shuffle(walls);
  std::vector<std::size_t> parent(house.rooms.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  int level_rooms = 0;
  for (const Room& r : house.rooms) level_rooms += r.level == level ? 1 : 0;
  int joined = 1;
  for (const SharedWall& w : walls) {
    const std::size_t ra = find_root(parent, static_cast<std::size_t>(w.a));
    const std::size_t rb = find_root(parent, static_cast<std::size_t>(w.b));
    const bool tree = ra != rb;
    if (!tree && !rng.chance(0.3)) continue;
    if (tree) {
      parent[ra] = rb;
      ++joined;
    }
    const double along = rng.uniform(w.lo + 0.7, w.hi - 0.7);
    Door d;
    d.level = level;
    d.room_a = w.a;
    d.room_b = w.b;
    d.along_y = w.along_y;
    d.center = w.along_y ? Eigen::Vector2d(w.line, snap(along)) : Eigen::Vector2d(snap(along), w.line);
    house.doors.push_back(d);
  }
  return joined == level_rooms;
}

// Kinds for the rooms of one level: the best-connected room is the hallway, the rest come from a pool
// whose fixed head guarantees two rooms of the same kind in every house.
void assign_kinds(House& house, int level, bool upper, bool two_levels, Random& rng) {
  std::vector<int> ids;
  for (std::size_t i = 0; i < house.rooms.size(); ++i)
    if (house.rooms[i].level == level) ids.push_back(static_cast<int>(i));
  std::vector<int> degree(house.rooms.size(), 0);
  for (const Door& d : house.doors) {
    if (d.level != level) continue;
    ++degree[static_cast<std::size_t>(d.room_a)];
    ++degree[static_cast<std::size_t>(d.room_b)];
  }
  int hallway = ids.front();
  for (int i : ids)
    if (degree[static_cast<std::size_t>(i)] > degree[static_cast<std::size_t>(hallway)]) hallway = i;
  std::vector<std::string> head, extra;
  if (!two_levels) {
    head = {"living room", "kitchen", "bedroom", "bedroom", "bathroom"};
    extra = {"dining room", "office", "laundry room", "bathroom", "family room", "bedroom"};
  } else if (!upper) {
    head = {"living room", "kitchen", "dining room", "bathroom"};
    extra = {"office", "laundry room", "family room", "bedroom"};
  } else {
    head = {"bedroom", "bedroom", "bathroom"};
    extra = {"office", "bathroom", "bedroom", "family room"};
  }
  rng.shuffle(extra);
  head.insert(head.end(), extra.begin(), extra.end());
  head.resize(ids.size() - 1);
  rng.shuffle(head);
  std::size_t next = 0;
  for (int i : ids) house.rooms[static_cast<std::size_t>(i)].kind = i == hallway ? "hallway" : head[next++];
}

// Walls: every room side, merged per line, minus the door openings.
void build_walls(House& house) {
  std::map<std::tuple<int, bool, long long>, std::vector<std::pair<double, double>>> lines;
  auto key = [](int level, bool along_y, double line) {
    return std::make_tuple(level, along_y, std::llround(line * 1000));
  };
  for (const Room& r : house.rooms) {
    const Rect& b = r.box;
    lines[key(r.level, true, b.x0)].push_back({b.y0, b.y1});
    lines[key(r.level, true, b.x1)].push_back({b.y0, b.y1});
    lines[key(r.level, false, b.y0)].push_back({b.x0, b.x1});
    lines[key(r.level, false, b.y1)].push_back({b.x0, b.x1});
  }
  for (auto& [k, spans] : lines) {
    const auto [level, along_y, milli] = k;
    const double line = static_cast<double>(milli) / 1000;
    std::sort(spans.begin(), spans.end());
    std::vector<std::pair<double, double>> merged;
    for (const auto& s : spans) {
      if (!merged.empty() && s.first <= merged.back().second + 1e-9) {
        merged.back().second = std::max(merged.back().second, s.second);
      } else {
        merged.push_back(s);
      }
    }
    std::vector<double> gaps;
    for (const Door& d : house.doors) {
      const double at = d.along_y ? d.center.x() : d.center.y();
      if (d.level == level && d.along_y == along_y && std::fabs(at - line) < 1e-9)
        gaps.push_back(d.along_y ? d.center.y() : d.center.x());
    }
    std::sort(gaps.begin(), gaps.end());
    for (auto [lo, hi] : merged) {
      double from = lo;
      for (double g : gaps) {
        if (g < lo || g > hi) continue;
        if (g - kDoorHalfWidth > from) {
          Wall w{level, {}, {}};
          w.a = along_y ? Eigen::Vector2d(line, from) : Eigen::Vector2d(from, line);
          w.b =
              along_y ? Eigen::Vector2d(line, g - kDoorHalfWidth) : Eigen::Vector2d(g - kDoorHalfWidth, line);
          house.walls.push_back(w);
        }
        from = g + kDoorHalfWidth;
      }
      if (hi > from) {
        Wall w{level, {}, {}};
        w.a = along_y ? Eigen::Vector2d(line, from) : Eigen::Vector2d(from, line);
        w.b = along_y ? Eigen::Vector2d(line, hi) : Eigen::Vector2d(hi, line);
        house.walls.push_back(w);
      }
    }
  }
}

int room_at(const House& house, int level, const Eigen::Vector2d& p, double margin) {
  for (std::size_t i = 0; i < house.rooms.size(); ++i)
    if (house.rooms[i].level == level && house.rooms[i].box.contains(p, margin)) return static_cast<int>(i);
  return -1;
}

bool near_door(const House& house, int level, const Eigen::Vector2d& p, double range) {
  for (const Door& d : house.doors)
    if (d.level == level && (d.center - p).norm() < range) return true;
  return false;
}

// A straight flight along one wall of a lower room (the hallway first) whose top lands inside an
// upper room, away from walls and doors.
bool place_stairs(House& house, Random& rng) {
  std::vector<int> candidates;
  for (std::size_t i = 0; i < house.rooms.size(); ++i)
    if (house.rooms[i].level == 0) candidates.push_back(static_cast<int>(i));
  rng.shuffle(candidates);
  std::stable_partition(candidates.begin(), candidates.end(),
                        [&](int i) { return house.rooms[static_cast<std::size_t>(i)].kind == "hallway"; });
  for (int room : candidates) {
    const Rect& b = house.rooms[static_cast<std::size_t>(room)].box;
    std::vector<int> options{0, 1, 2, 3, 4, 5, 6, 7};
    rng.shuffle(options);
    for (int option : options) {
      const int side = option / 2;  // 0: x0 wall, 1: x1 wall, 2: y0 wall, 3: y1 wall
      const bool forward = option % 2 == 0;
      const bool along_y = side < 2;
      const double span = along_y ? b.depth() : b.width();
      const double length = std::min(4.2, span - 1.2);
      if (length < 2.6) continue;
      const double inset = 0.7;
      const double across = side == 0   ? b.x0 + inset
                            : side == 1 ? b.x1 - inset
                            : side == 2 ? b.y0 + inset
                                        : b.y1 - inset;
      const double lo = (along_y ? b.y0 : b.x0) + 0.6;
      const double start = forward ? lo : lo + length;
      const double end = forward ? lo + length : lo;
      Eigen::Vector2d bottom = along_y ? Eigen::Vector2d(across, start) : Eigen::Vector2d(start, across);
      Eigen::Vector2d top = along_y ? Eigen::Vector2d(across, end) : Eigen::Vector2d(end, across);
      const int upper = room_at(house, 1, top, 0.6);
      if (upper < 0 || near_door(house, 0, bottom, 1.0) || near_door(house, 1, top, 1.0)) continue;
      house.stairs = Stairs{room, upper, bottom, top};
      return true;
    }
  }
  return false;
}

}  // namespace

bool lay_out_house(House& house, Random& rng, const SyntheticWorldOptions& options) {
  const int rooms = rng.between(options.min_rooms, options.max_rooms);
  house.levels = rng.chance(options.two_floor_fraction) ? 2 : 1;
  const std::vector<int> per_level =
      house.levels == 1 ? std::vector<int>{rooms} : std::vector<int>{(rooms + 1) / 2, rooms / 2};
  const int most = *std::max_element(per_level.begin(), per_level.end());
  const double area = most * rng.uniform(16.0, 24.0);
  const double aspect = rng.uniform(1.2, 1.8);
  house.footprint = Rect{0, 0, snap(std::sqrt(area * aspect)), snap(std::sqrt(area / aspect))};
  for (int level = 0; level < house.levels; ++level) {
    for (const Rect& r : partition(house.footprint, per_level[static_cast<std::size_t>(level)], rng))
      house.rooms.push_back(Room{level, r, ""});
    if (!add_doors(house, level, rng)) return false;
    assign_kinds(house, level, level == 1, house.levels == 2, rng);
  }
  for (const Room& r : house.rooms)
    if (r.kind.empty()) return false;
  build_walls(house);
  return house.levels == 1 || place_stairs(house, rng);
}

}  // namespace avln::graph::synth
