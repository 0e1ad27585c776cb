// The default synthetic world, generated once per test process and written to a temp folder.
// Usage: const auto& w = avln::test::default_world(); ScanSet::load(w.dir / "connectivity");
#pragma once

#include <simdjson.h>
#include <unistd.h>

#include <avln/synthetic/synthetic_world.hpp>
#include <filesystem>
#include <string>

#include "test_data.hpp"

namespace avln::test {

// Written to a folder of this process (ctest runs tests in parallel processes), removed at exit.
struct WrittenWorld {
  graph::SyntheticWorld world;
  std::filesystem::path dir;
  ~WrittenWorld() {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
  }
};

inline const WrittenWorld& default_world() {
  static const WrittenWorld written{graph::SyntheticWorld::generate({}),
                                    temp_dir("synthetic-default-" + std::to_string(::getpid()))};
  static const bool once = (written.world.write(written.dir), true);
  (void)once;
  return written;
}

// A small world for properties over seeds (two houses, one held out, few paths).
inline graph::SyntheticWorldOptions small_world(std::uint64_t seed) {
  graph::SyntheticWorldOptions o;
  o.seed = seed;
  o.houses = 2;
  o.unseen_houses = 1;
  o.train_paths_per_house = 3;
  o.val_seen_paths_per_house = 1;
  o.val_unseen_paths_per_house = 2;
  o.test_paths_per_house = 1;
  o.two_floor_fraction = 0.5;
  return o;
}

// Parses one of a world's files with simdjson (the parser must outlive the element).
inline simdjson::dom::element parse_file(simdjson::dom::parser& parser, const graph::SyntheticWorld& world,
                                         const std::string& relative) {
  return parser.parse(world.files().at(relative));
}

}  // namespace avln::test
