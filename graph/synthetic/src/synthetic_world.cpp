// The synthetic world: houses from per-house seeds, loaded back through Scan::parse so that routes
// come from the same ShortestPaths the rest of the toolkit uses, then every file in the real formats.
#include <fmt/format.h>

#include <avln/graph/error.hpp>
#include <avln/graph/io.hpp>
#include <avln/synthetic/synthetic_world.hpp>

#include "synthetic_house.hpp"

namespace avln::graph {
namespace {

using namespace synth;

const std::string kWhere = "synthetic world";

std::uint64_t mix(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

void check(bool ok, const std::string& option, const std::string& message) {
  if (!ok) throw Error(kWhere, option, message);
}

void validate(const SyntheticWorldOptions& o) {
  check(o.houses >= 1 && o.houses <= 1000, "houses", fmt::format("must be in 1..1000, got {}", o.houses));
  check(o.unseen_houses >= 0 && o.unseen_houses <= o.houses, "unseen houses",
        fmt::format("must be in 0..{} (the number of houses), got {}", o.houses, o.unseen_houses));
  for (auto [name, value] : {std::pair{"train paths per house", o.train_paths_per_house},
                             std::pair{"val_seen paths per house", o.val_seen_paths_per_house},
                             std::pair{"val_unseen paths per house", o.val_unseen_paths_per_house},
                             std::pair{"test paths per house", o.test_paths_per_house}})
    check(value >= 0 && value <= 10000, name, fmt::format("must be in 0..10000, got {}", value));
  check(o.instructions_per_path >= 1 && o.instructions_per_path <= 10, "instructions per path",
        fmt::format("must be in 1..10, got {}", o.instructions_per_path));
  check(o.min_rooms >= 4 && o.min_rooms <= o.max_rooms && o.max_rooms <= 12, "rooms",
        fmt::format("need 4 <= min_rooms <= max_rooms <= 12, got {}..{}", o.min_rooms, o.max_rooms));
  check(o.two_floor_fraction >= 0 && o.two_floor_fraction <= 1, "two floor fraction",
        fmt::format("must be in [0, 1], got {}", o.two_floor_fraction));
  check(o.viewpoint_spacing >= 1.0 && o.viewpoint_spacing <= 4.0, "viewpoint spacing",
        fmt::format("must be in [1, 4] m, got {}", o.viewpoint_spacing));
  check(o.max_edge_length >= o.viewpoint_spacing + 0.5 && o.max_edge_length <= 10, "max edge length",
        fmt::format("must be in [viewpoint spacing + 0.5, 10] m, got {}", o.max_edge_length));
}

House build_house(std::uint64_t seed, int index, const SyntheticWorldOptions& options) {
  Random rng(seed);
  for (int attempt = 0; attempt < 200; ++attempt) {
    House house;
    if (!lay_out_house(house, rng, options)) continue;
    furnish_house(house, rng);
    if (!place_viewpoints(house, rng, options)) continue;
    static const std::string digits = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";
    house.scan = fmt::format("syn{:02d}", index);
    while (house.scan.size() < 11) house.scan += digits[rng.below(digits.size())];
    return house;
  }
  throw Error(kWhere, fmt::format("house {}", index), "no valid layout in 200 attempts");
}

RouteRecord record(const House& house, const Scan& scan, const std::vector<std::vector<Sighting>>& sightings,
                   const Route& route, Random& rng, int instructions, bool has_goal) {
  RouteRecord r;
  r.scan = house.scan;
  for (VertexId v : route.path) r.path.push_back(scan.viewpoint_id(v));
  if (!has_goal) r.path.resize(1);
  r.heading = route.heading;
  r.distance = route.distance;
  r.has_goal = has_goal;
  r.instructions = describe_route(house, scan, sightings, route, rng, instructions);
  return r;
}

}  // namespace

SyntheticWorld SyntheticWorld::generate(const SyntheticWorldOptions& options) {
  validate(options);
  SyntheticWorld world;
  const std::vector<std::string> splits{"train", "val_seen", "val_unseen", "test"};
  std::map<std::string, std::vector<RouteRecord>> records;
  std::string scans_txt;
  for (int h = 0; h < options.houses; ++h) {
    const bool unseen = h >= options.houses - options.unseen_houses;
    const House house = build_house(mix(options.seed, static_cast<std::uint64_t>(2 * h)), h, options);
    const std::string connectivity = connectivity_json(house);
    const std::string connectivity_path = "connectivity/" + house.scan + "_connectivity.json";
    const Scan scan = Scan::parse(connectivity, house.scan, connectivity_path);
    const ShortestPaths paths(scan);
    world.files_[connectivity_path] = connectivity;
    world.files_["geometry/" + house.scan + "_geometry.json"] = geometry_json(house);
    scans_txt += house.scan + "\n";
    (unseen ? world.unseen_scans_ : world.train_scans_).push_back(house.scan);

    std::vector<std::vector<Sighting>> sightings;
    for (const Viewpoint& v : house.viewpoints) {
      sightings.push_back(sight_objects(house, v));
      if (v.included)
        world.files_["BBox/" + house.scan + "_" + v.id + ".json"] = bbox_json(house, v, sightings.back());
    }

    Random rng(mix(options.seed, static_cast<std::uint64_t>(2 * h + 1)));
    const std::vector<Route> routes = sample_routes(house, scan, paths, rng);
    const std::vector<std::pair<std::string, int>> wanted =
        unseen ? std::vector<std::pair<std::string, int>>{{"val_unseen", options.val_unseen_paths_per_house},
                                                          {"test", options.test_paths_per_house}}
               : std::vector<std::pair<std::string, int>>{{"train", options.train_paths_per_house},
                                                          {"val_seen", options.val_seen_paths_per_house}};
    std::size_t next = 0;
    for (const auto& [split, count] : wanted) {
      for (int k = 0; k < count && next < routes.size(); ++k, ++next)
        records[split].push_back(record(house, scan, sightings, routes[next], rng,
                                        options.instructions_per_path, split != "test"));
    }
    world.summary_.viewpoints += scan.size();
    world.summary_.edges += scan.num_edges();
    world.summary_.objects += house.objects.size();
  }
  world.files_["connectivity/scans.txt"] = scans_txt;

  long long path_id = 0;
  for (const std::string& split : splits) {
    auto& list = records[split];
    std::size_t instructions = 0;
    for (RouteRecord& r : list) {
      r.path_id = path_id++;
      instructions += r.instructions.size();
    }
    world.files_["R2R/R2R_" + split + ".json"] = r2r_json(list);
    world.summary_.paths[split] = list.size();
    world.summary_.instructions[split] = instructions;
  }
  world.summary_.houses = static_cast<std::size_t>(options.houses);
  world.summary_.unseen_houses = static_cast<std::size_t>(options.unseen_houses);
  return world;
}

void SyntheticWorld::write(const std::filesystem::path& dir) const {
  for (const auto& [relative, content] : files_) {
    const std::filesystem::path path = dir / relative;
    std::error_code error;
    std::filesystem::create_directories(path.parent_path(), error);
    if (error) throw Error(path.parent_path().string(), "", "cannot create folder (" + error.message() + ")");
    write_text_file_atomic(path, content);
  }
}

}  // namespace avln::graph
