// The synthetic world's files in the real formats: connectivity JSON (docs/conventions.md 1.1), REVERIE
// BBox JSON (7), R2R dataset JSON (3.1), and the occupancy geometry of synthetic_world.hpp.
#include <avln/detail/json.hpp>
#include <cmath>

#include "synthetic_house.hpp"

namespace avln::graph::synth {
namespace {

using detail::JsonWriter;

template <class Items, class Write>
void list(JsonWriter& w, const Items& items, Write write) {
  w.raw("[");
  bool first = true;
  for (const auto& item : items) {
    if (!first) w.raw(",");
    first = false;
    write(item);
  }
  w.raw("]");
}

void box(JsonWriter& w, double x0, double y0, double z0, double x1, double y1, double z1) {
  list(w, std::vector<double>{x0, y0, z0, x1, y1, z1}, [&](double v) { w.num(std::round(v * 1e4) / 1e4); });
}

void field(JsonWriter& w, std::string_view key, bool first = false) {
  if (!first) w.raw(",");
  w.str(key).raw(":");
}

}  // namespace

std::string connectivity_json(const House& house) {
  JsonWriter w;
  const std::size_t n = house.viewpoints.size();
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  list(w, order, [&](std::size_t i) {
    const Viewpoint& v = house.viewpoints[i];
    const double c = std::round(std::cos(v.yaw) * 1e6) / 1e6;
    const double s = std::round(std::sin(v.yaw) * 1e6) / 1e6;
    const std::vector<double> pose{c, -s, 0, v.position.x(), s, c, 0, v.position.y(),
                                   0, 0,  1, v.position.z(), 0, 0, 0, 1};
    w.raw("{");
    field(w, "image_id", true);
    w.str(v.id);
    field(w, "pose");
    list(w, pose, [&](double x) { w.num(x); });
    field(w, "included");
    w.raw(v.included ? "true" : "false");
    for (auto [key, matrix] :
         {std::pair{"visible", &house.visible}, std::pair{"unobstructed", &house.unobstructed}}) {
      field(w, key);
      list(w, (*matrix)[i], [&](std::uint8_t b) { w.raw(b ? "true" : "false"); });
    }
    field(w, "height");
    w.num(v.height);
    w.raw("}");
  });
  return w.take();
}

std::string bbox_json(const House& house, const Viewpoint& viewpoint,
                      const std::vector<Sighting>& sightings) {
  JsonWriter w;
  w.raw("{");
  w.str(viewpoint.id).raw(":{");
  bool first = true;
  for (const Sighting& s : sightings) {
    const Object& o = house.objects[static_cast<std::size_t>(s.object)];
    if (!first) w.raw(",");
    first = false;
    w.str(std::to_string(o.id)).raw(":{");
    field(w, "name", true);
    w.str(o.name);
    field(w, "visible_pos");
    list(w, s.views, [&](int view) { w.num(view); });
    field(w, "bbox2d");
    list(w, s.boxes, [&](const std::array<int, 4>& b) { list(w, b, [&](int x) { w.num(x); }); });
    w.raw("}");
  }
  w.raw("}}");
  return w.take();
}

std::string geometry_json(const House& house) {
  JsonWriter w;
  const double t = kWallThickness / 2;
  const Rect& f = house.footprint;
  w.raw("{");
  field(w, "scan", true);
  w.str(house.scan);
  field(w, "floors");
  std::vector<int> levels;
  for (int l = 0; l < house.levels; ++l) levels.push_back(l);
  list(w, levels, [&](int l) {
    w.raw("{");
    field(w, "level", true);
    w.num(l);
    field(w, "z");
    w.num(l * kFloorHeight);
    field(w, "height");
    w.num(kFloorHeight);
    field(w, "slab");
    box(w, f.x0, f.y0, l * kFloorHeight - kWallThickness, f.x1, f.y1, l * kFloorHeight);
    w.raw("}");
  });
  field(w, "walls");
  list(w, house.walls, [&](const Wall& wall) {
    const double z = wall.level * kFloorHeight;
    w.raw("{");
    field(w, "level", true);
    w.num(wall.level);
    field(w, "box");
    box(w, std::min(wall.a.x(), wall.b.x()) - t, std::min(wall.a.y(), wall.b.y()) - t, z,
        std::max(wall.a.x(), wall.b.x()) + t, std::max(wall.a.y(), wall.b.y()) + t, z + kFloorHeight);
    w.raw("}");
  });
  field(w, "rooms");
  std::vector<std::size_t> rooms(house.rooms.size());
  for (std::size_t i = 0; i < rooms.size(); ++i) rooms[i] = i;
  list(w, rooms, [&](std::size_t i) {
    const Room& r = house.rooms[i];
    const double z = r.level * kFloorHeight;
    w.raw("{");
    field(w, "id", true);
    w.num(i);
    field(w, "kind");
    w.str(r.kind);
    field(w, "level");
    w.num(r.level);
    field(w, "box");
    box(w, r.box.x0, r.box.y0, z, r.box.x1, r.box.y1, z + kFloorHeight);
    w.raw("}");
  });
  field(w, "doors");
  list(w, house.doors, [&](const Door& d) {
    const double z = d.level * kFloorHeight;
    const double ax = d.along_y ? t : kDoorHalfWidth;
    const double ay = d.along_y ? kDoorHalfWidth : t;
    w.raw("{");
    field(w, "level", true);
    w.num(d.level);
    field(w, "rooms");
    list(w, std::vector<int>{d.room_a, d.room_b}, [&](int r) { w.num(r); });
    field(w, "box");
    box(w, d.center.x() - ax, d.center.y() - ay, z, d.center.x() + ax, d.center.y() + ay, z + 2.1);
    w.raw("}");
  });
  field(w, "stairs");
  std::vector<Stairs> flights;
  if (house.stairs) flights.push_back(*house.stairs);
  list(w, flights, [&](const Stairs& s) {
    w.raw("{");
    field(w, "rooms", true);
    list(w, std::vector<int>{s.lower_room, s.upper_room}, [&](int r) { w.num(r); });
    field(w, "steps");
    constexpr int kSteps = 15;
    std::vector<int> steps(kSteps);
    for (int k = 0; k < kSteps; ++k) steps[static_cast<std::size_t>(k)] = k;
    const Eigen::Vector2d along = (s.top - s.bottom) / kSteps;
    const Eigen::Vector2d side(std::fabs(along.y()) > 0 ? 0.5 : 0.0, std::fabs(along.x()) > 0 ? 0.5 : 0.0);
    list(w, steps, [&](int k) {
      const Eigen::Vector2d a = s.bottom + along * k, b = s.bottom + along * (k + 1);
      box(w, std::min(a.x(), b.x()) - side.x(), std::min(a.y(), b.y()) - side.y(), 0,
          std::max(a.x(), b.x()) + side.x(), std::max(a.y(), b.y()) + side.y(),
          kFloorHeight * (k + 1) / kSteps);
    });
    w.raw("}");
  });
  field(w, "objects");
  list(w, house.objects, [&](const Object& o) {
    w.raw("{");
    field(w, "id", true);
    w.str(std::to_string(o.id));
    field(w, "name");
    w.str(o.name);
    field(w, "room");
    w.num(o.room);
    field(w, "box");
    box(w, o.lo.x(), o.lo.y(), o.lo.z(), o.hi.x(), o.hi.y(), o.hi.z());
    w.raw("}");
  });
  w.raw("}");
  return w.take();
}

std::string r2r_json(const std::vector<RouteRecord>& records) {
  JsonWriter w;
  w.raw("[");
  bool first = true;
  for (const RouteRecord& r : records) {
    w.raw(first ? "\n" : ",\n");
    first = false;
    w.raw("{");
    if (r.has_goal) {
      field(w, "distance", true);
      w.num(r.distance);
    }
    field(w, "scan", !r.has_goal);
    w.str(r.scan);
    field(w, "path_id");
    w.num(r.path_id);
    field(w, "path");
    list(w, r.path, [&](const std::string& id) { w.str(id); });
    field(w, "heading");
    w.num(r.heading);
    field(w, "instructions");
    list(w, r.instructions, [&](const std::string& s) { w.str(s); });
    w.raw("}");
  }
  w.raw("\n]\n");
  return w.take();
}

}  // namespace avln::graph::synth
