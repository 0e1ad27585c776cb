// What the fuzz targets and the seed generator (make_corpus) agree on: the synthetic world the routes
// are checked against, the names the BBox and feature-cache targets read, the feature dimension.
// Usage: auto world = avln::graph::SyntheticWorld::generate(avln::fuzz::world_options());
#pragma once

#include <avln/synthetic/synthetic_world.hpp>
#include <cstddef>
#include <string>

namespace avln::fuzz {

// A small world: two houses, a few routes each (the seeds stay small, the targets start fast).
inline graph::SyntheticWorldOptions world_options() {
  return {.seed = 3,
          .houses = 2,
          .unseen_houses = 1,
          .train_paths_per_house = 3,
          .val_seen_paths_per_house = 1,
          .val_unseen_paths_per_house = 2,
          .test_paths_per_house = 2,
          .instructions_per_path = 2,
          .min_rooms = 4,
          .max_rooms = 5};
}

// The one viewpoint of the BBox target's scan: the top-level key of every BBox seed.
inline const std::string kBBoxScan = "fuzzscan";
inline const std::string kBBoxViewpoint = "00000000000000000000000000000000";
// The feature TSV and cache targets read rows of kFeatureDim values per view; the cache seeds hold the
// viewpoints kCacheViewpoints[0..2] of scan kCacheScan.
inline constexpr std::size_t kFeatureDim = 2;
inline const std::string kCacheScan = "fuzzscan";
inline const std::string kCacheViewpoints[] = {"v0", "v1", "v2"};

}  // namespace avln::fuzz
