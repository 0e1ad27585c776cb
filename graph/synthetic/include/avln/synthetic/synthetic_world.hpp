// A synthetic world for tests, demos and quick training: seeded houses (typed rooms, doors, one or two
// floors joined by stairs, furniture from the REVERIE vocabulary), their navigation graphs, object
// annotations, and R2R-protocol routes with grammar-generated instructions, all in the real formats.
// Usage: auto world = avln::graph::SyntheticWorld::generate({.seed = 7});
//        world.write("synthetic");  // then ScanSet::load("synthetic/connectivity"), ...
//
// Files (relative to the output folder, mirroring ../shared/data):
//   connectivity/<scan>_connectivity.json, connectivity/scans.txt      (docs/conventions.md 1.1)
//   BBox/<scan>_<viewpoint>.json, one per included viewpoint           (docs/conventions.md 7)
//   R2R/R2R_train.json, R2R_val_seen.json (training houses), R2R_val_unseen.json, R2R_test.json
//   (held-out houses; test records hold the start only and no distance)  (docs/conventions.md 3.1)
//   geometry/<scan>_geometry.json: the occupancy geometry, every solid as an axis-aligned box
//   [xmin, ymin, zmin, xmax, ymax, zmax] in metres, world z up:
//     {"scan", "floors": [{"level", "z", "height", "slab": box}], "walls": [{"level", "box"}],
//      "rooms": [{"id", "kind", "level", "box"}], "doors": [{"level", "rooms": [a, b], "box"}],
//      "stairs": [{"rooms": [lower, upper], "steps": [box...]}], "objects": [{"id", "name", "room", "box"}]}
//     Door boxes are the openings (free space) cut into the walls.
// The same options (seed included) always give the same bytes in every file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace avln::graph {

struct SyntheticWorldOptions {
  std::uint64_t seed = 1;
  int houses = 12;                   // in all
  int unseen_houses = 4;             // of these, held out for val_unseen and test
  int train_paths_per_house = 25;    // training houses
  int val_seen_paths_per_house = 4;  // new routes in the training houses
  int val_unseen_paths_per_house = 10;
  int test_paths_per_house = 10;  // in the held-out houses, distinct from the val_unseen routes
  int instructions_per_path = 3;
  int min_rooms = 6;  // per house; a two-floor house splits them between its floors
  int max_rooms = 10;
  double two_floor_fraction = 0.5;  // chance that a house has an upper floor joined by stairs
  double viewpoint_spacing = 1.8;   // metres between viewpoints inside a room (at least)
  double max_edge_length = 4.0;     // navigation edges join viewpoints in free sight up to this range
};

struct SyntheticWorldSummary {
  std::size_t houses = 0;
  std::size_t unseen_houses = 0;
  std::size_t viewpoints = 0;  // connectivity entries, excluded duplicates too
  std::size_t edges = 0;       // undirected navigation edges
  std::size_t objects = 0;
  std::map<std::string, std::size_t> paths;         // split -> path records
  std::map<std::string, std::size_t> instructions;  // split -> instructions
};

class SyntheticWorld {
 public:
  // Throws graph::Error("synthetic world", "<option>", ...) for options out of range.
  static SyntheticWorld generate(const SyntheticWorldOptions& options);

  // Every file, keyed by its path relative to the output folder ("connectivity/scans.txt", ...).
  const std::map<std::string, std::string>& files() const noexcept { return files_; }
  const SyntheticWorldSummary& summary() const noexcept { return summary_; }
  const std::vector<std::string>& train_scans() const noexcept { return train_scans_; }
  const std::vector<std::string>& unseen_scans() const noexcept { return unseen_scans_; }

  // Writes all files under `dir` (created if needed; existing files of the same names are replaced).
  void write(const std::filesystem::path& dir) const;

 private:
  std::map<std::string, std::string> files_;
  SyntheticWorldSummary summary_;
  std::vector<std::string> train_scans_;
  std::vector<std::string> unseen_scans_;
};

}  // namespace avln::graph
