// A small synthetic world (3 houses, one held out) written once per test process, so that CLI tests
// run without the real data.
// Usage: const auto w = avln::test::small_world();  // w / "connectivity", w / "R2R" / "R2R_train.json"
#pragma once

#include <avln/synthetic/synthetic_world.hpp>
#include <filesystem>
#include <map>
#include <string>

#include "test_data.hpp"

namespace avln::test {

// `instructions` per path in every split.
inline graph::SyntheticWorldOptions small_world_options(int instructions = 3) {
  return {.seed = 4,
          .houses = 3,
          .unseen_houses = 1,
          .train_paths_per_house = 4,
          .val_seen_paths_per_house = 1,
          .val_unseen_paths_per_house = 2,
          .test_paths_per_house = 1,
          .instructions_per_path = instructions};
}

inline std::filesystem::path small_world(int instructions = 3) {
  static std::map<int, std::filesystem::path> worlds;
  auto& dir = worlds[instructions];
  if (dir.empty()) {
    dir = temp_dir("cli_world_" + std::to_string(instructions));
    graph::SyntheticWorld::generate(small_world_options(instructions)).write(dir);
  }
  return dir;
}

}  // namespace avln::test
