// Furniture of synthetic rooms: for every room kind its characteristic objects (REVERIE / Matterport3D
// labels), placed against walls, hung on walls, in the middle, on top of or around other objects.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "synthetic_house.hpp"

namespace avln::graph::synth {
namespace {

enum class Mount { wall, hung, center, ceiling, on, around };

struct Spec {
  const char* name;
  Mount mount;
  double w, d, h;  // width along the wall, depth, height (metres)
  double z;        // base height for hung and ceiling objects
  int min_count, max_count;
  double probability;
};

const std::map<std::string, std::vector<Spec>>& catalog() {
  static const Spec picture{"picture", Mount::hung, 0.8, 0.05, 0.6, 1.4, 1, 1, 0.8};
  static const Spec window{"window", Mount::hung, 1.2, 0.05, 1.2, 0.9, 1, 1, 0.6};
  static const Spec light{"light", Mount::ceiling, 0.35, 0.35, 0.15, 2.7, 1, 1, 0.7};
  static const Spec plant{"plant", Mount::wall, 0.5, 0.5, 1.0, 0, 1, 1, 0.6};
  static const Spec lamp{"lamp", Mount::wall, 0.4, 0.4, 1.6, 0, 1, 1, 0.5};
  static const std::map<std::string, std::vector<Spec>> specs{
      {"bathroom",
       {{"toilet", Mount::wall, 0.45, 0.7, 0.8, 0, 1, 1, 1.0},
        {"sink", Mount::wall, 0.6, 0.5, 0.9, 0, 1, 1, 1.0},
        {"mirror", Mount::hung, 0.6, 0.05, 0.8, 1.1, 1, 1, 0.9},
        {"bathtub", Mount::wall, 1.7, 0.75, 0.6, 0, 1, 1, 0.7},
        {"shower", Mount::wall, 0.9, 0.9, 2.0, 0, 1, 1, 0.3},
        {"towel", Mount::hung, 0.5, 0.05, 0.8, 0.9, 1, 2, 0.8},
        {"bath#cabinet", Mount::hung, 0.6, 0.2, 0.6, 1.3, 1, 1, 0.5},
        {"toilet#paper", Mount::hung, 0.12, 0.12, 0.12, 0.7, 1, 1, 0.5},
        light}},
      {"bedroom",
       {{"bed", Mount::wall, 1.6, 2.0, 0.6, 0, 1, 1, 1.0},
        {"pillow", Mount::on, 0.6, 0.4, 0.15, 0, 2, 2, 1.0},
        {"nightstand", Mount::wall, 0.5, 0.4, 0.6, 0, 1, 2, 0.9},
        {"lamp", Mount::on, 0.3, 0.3, 0.5, 0, 1, 1, 0.7},
        {"dresser", Mount::wall, 1.2, 0.5, 0.9, 0, 1, 1, 0.6},
        {"wardrobe", Mount::wall, 1.0, 0.6, 2.0, 0, 1, 1, 0.5},
        picture,
        window,
        {"curtain", Mount::hung, 1.4, 0.1, 2.2, 0.2, 1, 1, 0.4},
        {"rug", Mount::center, 1.6, 1.2, 0.02, 0, 1, 1, 0.4},
        light}},
      {"kitchen",
       {{"refrigerator", Mount::wall, 0.9, 0.75, 1.8, 0, 1, 1, 1.0},
        {"stove", Mount::wall, 0.75, 0.65, 0.9, 0, 1, 1, 1.0},
        {"sink", Mount::wall, 0.8, 0.6, 0.9, 0, 1, 1, 1.0},
        {"kitchen#counter", Mount::wall, 1.6, 0.6, 0.9, 0, 1, 1, 0.8},
        {"microwave", Mount::on, 0.5, 0.35, 0.3, 0, 1, 1, 0.6},
        {"kitchen#cabinet", Mount::hung, 1.2, 0.35, 0.7, 1.5, 1, 2, 0.9},
        {"dishwasher", Mount::wall, 0.6, 0.6, 0.85, 0, 1, 1, 0.4},
        {"kitchen#island", Mount::center, 1.8, 0.9, 0.9, 0, 1, 1, 0.4},
        light}},
      {"living room",
       {{"couch", Mount::wall, 2.2, 0.9, 0.8, 0, 1, 1, 1.0},
        {"cushion", Mount::on, 0.45, 0.45, 0.15, 0, 1, 2, 0.7},
        {"tv", Mount::wall, 1.2, 0.4, 1.1, 0, 1, 1, 1.0},
        {"coffee#table", Mount::center, 1.1, 0.6, 0.45, 0, 1, 1, 0.9},
        {"armchair", Mount::wall, 0.8, 0.8, 0.9, 0, 1, 2, 0.8},
        {"fireplace", Mount::wall, 1.4, 0.5, 1.1, 0, 1, 1, 0.4},
        lamp,
        plant,
        picture,
        window,
        light}},
      {"dining room",
       {{"dining#table", Mount::center, 1.8, 1.0, 0.75, 0, 1, 1, 1.0},
        {"dining#chair", Mount::around, 0.45, 0.45, 0.9, 0, 4, 4, 1.0},
        {"chandelier", Mount::ceiling, 0.7, 0.7, 0.6, 2.2, 1, 1, 0.8},
        {"cabinet", Mount::wall, 1.2, 0.45, 0.9, 0, 1, 1, 0.6},
        plant,
        picture,
        window}},
      {"hallway",
       {{"picture", Mount::hung, 0.8, 0.05, 0.6, 1.4, 1, 2, 0.9},
        plant,
        {"bench", Mount::wall, 1.2, 0.4, 0.45, 0, 1, 1, 0.4},
        {"mirror", Mount::hung, 0.6, 0.05, 0.9, 1.1, 1, 1, 0.3},
        {"coat#rack", Mount::wall, 0.5, 0.5, 1.8, 0, 1, 1, 0.3},
        light}},
      {"office",
       {{"desk", Mount::wall, 1.4, 0.7, 0.75, 0, 1, 1, 1.0},
        {"monitor", Mount::on, 0.6, 0.2, 0.45, 0, 1, 1, 0.9},
        {"office#chair", Mount::around, 0.55, 0.55, 1.0, 0, 1, 1, 1.0},
        {"bookshelf", Mount::wall, 1.0, 0.35, 1.9, 0, 1, 1, 0.8},
        {"file#cabinet", Mount::wall, 0.5, 0.6, 1.0, 0, 1, 1, 0.4},
        {"printer", Mount::wall, 0.5, 0.4, 0.35, 0, 1, 1, 0.4},
        lamp,
        window,
        light}},
      {"laundry room",
       {{"washing#machine", Mount::wall, 0.6, 0.6, 0.85, 0, 1, 1, 1.0},
        {"dryer", Mount::wall, 0.6, 0.6, 0.85, 0, 1, 1, 0.8},
        {"laundry#basket", Mount::wall, 0.5, 0.4, 0.5, 0, 1, 1, 0.7},
        {"shelf", Mount::hung, 1.0, 0.3, 0.4, 1.5, 1, 1, 0.7},
        {"sink", Mount::wall, 0.6, 0.5, 0.9, 0, 1, 1, 0.5},
        {"ironing#board", Mount::wall, 1.3, 0.4, 0.9, 0, 1, 1, 0.3},
        light}},
      {"family room",
       {{"couch", Mount::wall, 2.0, 0.9, 0.8, 0, 1, 1, 1.0},
        {"tv", Mount::wall, 1.0, 0.4, 1.1, 0, 1, 1, 0.8},
        {"armchair", Mount::wall, 0.8, 0.8, 0.9, 0, 1, 1, 0.7},
        {"piano", Mount::wall, 1.5, 0.6, 1.2, 0, 1, 1, 0.3},
        {"bookshelf", Mount::wall, 1.0, 0.35, 1.9, 0, 1, 1, 0.6},
        plant,
        picture,
        light}},
  };
  return specs;
}

struct Box2 {
  double x0, y0, x1, y1;
  bool overlaps(const Box2& o, double margin) const {
    return x0 < o.x1 + margin && o.x0 < x1 + margin && y0 < o.y1 + margin && o.y0 < y1 + margin;
  }
};

Box2 footprint(const Object& o) { return {o.lo.x(), o.lo.y(), o.hi.x(), o.hi.y()}; }

class Furnisher {
 public:
  Furnisher(House& house, Random& rng) : house_(house), rng_(rng) {
    if (house.stairs) {
      const Stairs& s = *house.stairs;
      keep_free_.push_back(
          {0, Box2{std::min(s.bottom.x(), s.top.x()) - 0.6, std::min(s.bottom.y(), s.top.y()) - 0.6,
                   std::max(s.bottom.x(), s.top.x()) + 0.6, std::max(s.bottom.y(), s.top.y()) + 0.6}});
      keep_free_.push_back({1, Box2{s.top.x() - 0.8, s.top.y() - 0.8, s.top.x() + 0.8, s.top.y() + 0.8}});
    }
  }

  void furnish(int room) {
    const auto& kinds = catalog();
    auto it = kinds.find(house_.rooms[static_cast<std::size_t>(room)].kind);
    if (it == kinds.end()) return;
    std::optional<std::size_t> base;  // the object that On / Around objects go on or around
    for (const Spec& spec : it->second) {
      if (!rng_.chance(spec.probability)) continue;
      const int count = rng_.between(spec.min_count, spec.max_count);
      const std::size_t before = house_.objects.size();
      for (int k = 0; k < count; ++k) place(room, spec, base, k, count);
      if (spec.mount != Mount::on && spec.mount != Mount::around)
        base = house_.objects.size() > before ? std::optional<std::size_t>(before) : std::nullopt;
    }
  }

 private:
  double floor_z(int room) const { return house_.rooms[static_cast<std::size_t>(room)].level * kFloorHeight; }

  bool free_at(int room, const Object& o) const {
    const Room& r = house_.rooms[static_cast<std::size_t>(room)];
    const Box2 b = footprint(o);
    if (b.x0 < r.box.x0 - 1e-9 || b.x1 > r.box.x1 + 1e-9 || b.y0 < r.box.y0 - 1e-9 || b.y1 > r.box.y1 + 1e-9)
      return false;
    const bool on_floor = o.lo.z() - floor_z(room) < 0.05;
    const bool rug = o.hi.z() - o.lo.z() < 0.05;
    if (on_floor && !rug) {
      for (const auto& [level, keep] : keep_free_)
        if (level == r.level && b.overlaps(keep, 0)) return false;
      for (const Door& d : house_.doors) {
        if (d.level != r.level) continue;
        const Box2 opening{d.center.x() - 0.9, d.center.y() - 0.9, d.center.x() + 0.9, d.center.y() + 0.9};
        if (b.overlaps(opening, 0)) return false;
      }
    }
    for (const Object& other : house_.objects) {
      if (other.room != room) continue;
      const bool other_rug = other.hi.z() - other.lo.z() < 0.05;
      if (rug || other_rug) continue;
      const bool z_overlap = o.lo.z() < other.hi.z() + 0.05 && other.lo.z() < o.hi.z() + 0.05;
      if (z_overlap && b.overlaps(footprint(other), 0.1)) return false;
    }
    return true;
  }

  void add(int room, const Spec& spec, Eigen::Vector3d lo, Eigen::Vector3d hi) {
    Object o;
    o.id = static_cast<int>(house_.objects.size()) + 1;
    o.name = spec.name;
    o.room = room;
    o.lo = lo;
    o.hi = hi;
    o.blocks = (spec.mount == Mount::wall || spec.mount == Mount::center || spec.mount == Mount::around) &&
               spec.h > 0.3;
    if (free_at(room, o)) house_.objects.push_back(o);
  }

  void place(int room, const Spec& spec, std::optional<std::size_t> base, int k, int count) {
    const Rect& b = house_.rooms[static_cast<std::size_t>(room)].box;
    const double z0 = floor_z(room);
    switch (spec.mount) {
      case Mount::wall:
      case Mount::hung:
        for (int attempt = 0; attempt < 12; ++attempt) {
          const std::size_t before = house_.objects.size();
          const int side = rng_.between(0, 3);
          const bool along_y = side < 2;
          const double span_lo = along_y ? b.y0 : b.x0;
          const double span_hi = along_y ? b.y1 : b.x1;
          if (span_hi - span_lo < spec.w + 0.3) continue;
          const double t = rng_.uniform(span_lo + spec.w / 2 + 0.1, span_hi - spec.w / 2 - 0.1);
          const double gap = spec.mount == Mount::hung ? 0.0 : 0.05;
          double a0 = 0, a1 = 0;  // across the wall
          if (side == 0) a0 = b.x0 + gap, a1 = a0 + spec.d;
          if (side == 1) a1 = b.x1 - gap, a0 = a1 - spec.d;
          if (side == 2) a0 = b.y0 + gap, a1 = a0 + spec.d;
          if (side == 3) a1 = b.y1 - gap, a0 = a1 - spec.d;
          const double zb = z0 + (spec.mount == Mount::hung ? spec.z : 0.0);
          Eigen::Vector3d lo =
              along_y ? Eigen::Vector3d(a0, t - spec.w / 2, zb) : Eigen::Vector3d(t - spec.w / 2, a0, zb);
          Eigen::Vector3d hi = along_y ? Eigen::Vector3d(a1, t + spec.w / 2, zb + spec.h)
                                       : Eigen::Vector3d(t + spec.w / 2, a1, zb + spec.h);
          if (blocks_a_door(room, side, t, spec.w)) continue;
          add(room, spec, lo, hi);
          if (house_.objects.size() > before) return;
        }
        return;
      case Mount::center:
      case Mount::ceiling: {
        const Eigen::Vector2d c =
            b.center() + Eigen::Vector2d(rng_.uniform(-0.3, 0.3), rng_.uniform(-0.3, 0.3));
        const bool turn = b.depth() > b.width();
        const double w = turn ? spec.d : spec.w, d = turn ? spec.w : spec.d;
        const double zb = z0 + (spec.mount == Mount::ceiling ? spec.z : 0.0);
        add(room, spec, {c.x() - w / 2, c.y() - d / 2, zb}, {c.x() + w / 2, c.y() + d / 2, zb + spec.h});
        return;
      }
      case Mount::on: {
        if (!base) return;
        const Object previous = house_.objects[*base];
        const double span = previous.hi.x() - previous.lo.x();
        const double x = previous.lo.x() + span * (k + 1) / (count + 1);
        const double y = (previous.lo.y() + previous.hi.y()) / 2;
        const double zb = previous.hi.z();
        Object o;
        o.id = static_cast<int>(house_.objects.size()) + 1;
        o.name = spec.name;
        o.room = room;
        o.lo = {x - spec.d / 2, y - spec.d / 2, zb};
        o.hi = {x + spec.d / 2, y + spec.d / 2, zb + spec.h};
        house_.objects.push_back(o);
        return;
      }
      case Mount::around: {
        if (!base) return;
        const Object previous = house_.objects[*base];
        const Eigen::Vector3d c = previous.center();
        const Eigen::Vector3d half = (previous.hi - previous.lo) / 2;
        const double reach = spec.w / 2 + 0.25;
        const std::vector<Eigen::Vector2d> spots{{c.x() - half.x() - reach, c.y()},
                                                 {c.x() + half.x() + reach, c.y()},
                                                 {c.x(), c.y() - half.y() - reach},
                                                 {c.x(), c.y() + half.y() + reach}};
        for (std::size_t s = static_cast<std::size_t>(k); s < spots.size() + static_cast<std::size_t>(k);
             ++s) {
          const Eigen::Vector2d p = spots[s % spots.size()];
          const std::size_t before = house_.objects.size();
          add(room, spec, {p.x() - spec.w / 2, p.y() - spec.d / 2, z0},
              {p.x() + spec.w / 2, p.y() + spec.d / 2, z0 + spec.h});
          if (house_.objects.size() > before) return;
        }
        return;
      }
    }
  }

  // True when an object of width w centred at t along wall `side` of the room would cover a door.
  bool blocks_a_door(int room, int side, double t, double w) const {
    const Room& r = house_.rooms[static_cast<std::size_t>(room)];
    const double line = side == 0 ? r.box.x0 : side == 1 ? r.box.x1 : side == 2 ? r.box.y0 : r.box.y1;
    for (const Door& d : house_.doors) {
      if (d.level != r.level || d.along_y != (side < 2)) continue;
      const double at = d.along_y ? d.center.x() : d.center.y();
      const double along = d.along_y ? d.center.y() : d.center.x();
      if (std::fabs(at - line) < 1e-9 && std::fabs(along - t) < w / 2 + kDoorHalfWidth + 0.3) return true;
    }
    return false;
  }

  House& house_;
  Random& rng_;
  std::vector<std::pair<int, Box2>> keep_free_;
};

}  // namespace

void furnish_house(House& house, Random& rng) {
  Furnisher furnisher(house, rng);
  for (std::size_t r = 0; r < house.rooms.size(); ++r) furnisher.furnish(static_cast<int>(r));
}

}  // namespace avln::graph::synth
