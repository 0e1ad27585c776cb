// Private to the synthetic world generator: the house model shared by its steps (layout, furniture,
// viewpoints and sight, views, routes, instructions, writers), and the seeded random source.
// Usage: synth::Random rng(seed); synth::House house; synth::lay_out_house(house, rng, options); ...
#pragma once

#include <Eigen/Core>
#include <array>
#include <avln/graph/scan.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace avln::graph::synth {

// std::mt19937_64 with hand-written distributions, so that every standard library gives the same draws.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  std::uint64_t bits() { return engine_(); }
  // Uniform in [0, 1) from the top 53 bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform in [0, n), by rejection (n > 0).
  std::size_t below(std::size_t n);
  // Uniform in [lo, hi], both included.
  int between(int lo, int hi) { return lo + static_cast<int>(below(static_cast<std::size_t>(hi - lo + 1))); }
  bool chance(double p) { return uniform() < p; }
  template <class T>
  const T& pick(const std::vector<T>& items) {
    return items[below(items.size())];
  }
  template <class T>
  void shuffle(std::vector<T>& items) {
    for (std::size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[below(i)]);
  }

 private:
  std::mt19937_64 engine_;
};

inline constexpr double kFloorHeight = 3.0;
inline constexpr double kDoorHalfWidth = 0.45;
inline constexpr double kWallThickness = 0.1;

struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double width() const { return x1 - x0; }
  double depth() const { return y1 - y0; }
  Eigen::Vector2d center() const { return {(x0 + x1) / 2, (y0 + y1) / 2}; }
  bool contains(const Eigen::Vector2d& p, double margin = 0) const {
    return p.x() >= x0 + margin && p.x() <= x1 - margin && p.y() >= y0 + margin && p.y() <= y1 - margin;
  }
};

struct Room {
  int level = 0;
  Rect box;
  std::string kind;  // "bathroom", "bedroom", "living room", ...
};

// An opening of 2 * kDoorHalfWidth in the wall shared by two rooms of one level.
struct Door {
  int level = 0;
  int room_a = 0, room_b = 0;
  Eigen::Vector2d center;
  bool along_y = false;  // the wall runs along y (x = const)
};

// An axis-aligned wall piece on one level: from a to b (a.x == b.x or a.y == b.y).
struct Wall {
  int level = 0;
  Eigen::Vector2d a, b;
};

// A straight flight from `bottom` (lower level) to `top` (upper level), both in xy.
struct Stairs {
  int lower_room = 0, upper_room = 0;
  Eigen::Vector2d bottom, top;
};

struct Object {
  int id = 0;        // unique in the house, written as a decimal string
  std::string name;  // REVERIE label, '#' between words
  int room = 0;
  Eigen::Vector3d lo, hi;  // box corners
  bool blocks = false;     // stands on the floor and blocks walking
  Eigen::Vector3d center() const { return (lo + hi) / 2; }
};

enum class Place { room, door, stairs };

struct Viewpoint {
  std::string id;  // 32 hex characters
  Eigen::Vector3d position;
  double height = 1.5;  // camera above the floor
  double yaw = 0;       // rotation of the pose about z (orients the skybox only)
  int level = 0;
  Place place = Place::room;
  int where = 0;  // room index (Room), door index (Door), step index (Stairs)
  bool included = true;
};

struct House {
  std::string scan;
  int levels = 1;
  Rect footprint;
  std::vector<Room> rooms;
  std::vector<Door> doors;
  std::vector<Wall> walls;
  std::optional<Stairs> stairs;
  std::vector<Object> objects;
  std::vector<Viewpoint> viewpoints;
  std::vector<std::vector<std::uint8_t>> visible, unobstructed;
};

// An object seen from a viewpoint: within 3 m; the views (0..35) that show it, with integer
// [x, y, w, h] boxes in the 640x480 image (both empty when walls hide it).
struct Sighting {
  int object = 0;  // index into House::objects
  double distance = 0;
  std::vector<int> views;
  std::vector<std::array<int, 4>> boxes;
};

struct Route {
  std::vector<VertexId> path;
  double heading = 0;   // radians, 3 decimals
  double distance = 0;  // metres, 2 decimals
};

// --- steps, one file each ---
// synthetic_layout.cpp: footprint, rooms and kinds, doors, walls, stairs. False when no stairs fit.
bool lay_out_house(House& house, Random& rng, const SyntheticWorldOptions& options);
// synthetic_objects.cpp: characteristic furniture of every room.
void furnish_house(House& house, Random& rng);
// synthetic_viewpoints.cpp: viewpoints in rooms, doorways and on the stairs; visible / unobstructed.
// False when the navigation graph cannot be made connected.
bool place_viewpoints(House& house, Random& rng, const SyntheticWorldOptions& options);
// synthetic_sight.cpp: free straight lines on one level.
bool clear_of_walls(const House& house, int level, const Eigen::Vector2d& a, const Eigen::Vector2d& b);
bool clear_to_walk(const House& house, int level, const Eigen::Vector2d& a, const Eigen::Vector2d& b);
// synthetic_views.cpp: the objects within 3 m of a viewpoint and the 36 views that show them.
std::vector<Sighting> sight_objects(const House& house, const Viewpoint& viewpoint);
// synthetic_routes.cpp: every start/goal pair that satisfies the R2R protocol, shuffled.
std::vector<Route> sample_routes(const House& house, const Scan& scan, const ShortestPaths& paths,
                                 Random& rng);
// synthetic_instructions.cpp: `count` distinct instructions for a route.
std::vector<std::string> describe_route(const House& house, const Scan& scan,
                                        const std::vector<std::vector<Sighting>>& sightings,
                                        const Route& route, Random& rng, int count);
// synthetic_writers.cpp: the file formats.
std::string connectivity_json(const House& house);
std::string bbox_json(const House& house, const Viewpoint& viewpoint, const std::vector<Sighting>& sightings);
std::string geometry_json(const House& house);
struct RouteRecord {
  long long path_id = 0;
  std::string scan;
  std::vector<std::string> path;
  double heading = 0;
  double distance = 0;
  bool has_goal = true;  // false on the test split: start only, no distance
  std::vector<std::string> instructions;
};
std::string r2r_json(const std::vector<RouteRecord>& records);

// Horizontal heading of a world offset: 0 along +y, positive to the right (docs/conventions.md 2.1).
double heading_of(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

}  // namespace avln::graph::synth
