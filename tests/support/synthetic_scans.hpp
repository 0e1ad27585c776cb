// A small synthetic world in memory, for planners and evaluation tests that must run without the real
// data: its scans (with shortest paths) and its R2R splits, parsed from the generated files.
// Usage: const auto& w = avln::test::synthetic_scans();  // w.scans, w.train.episodes(), ...
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <string>
#include <vector>

namespace avln::test {

struct SyntheticScans {
  graph::SyntheticWorld world;
  graph::ScanSet scans;                        // every house, training ones first
  graph::Dataset train, val_seen, val_unseen;  // R2R_<split>.json of the world
};

// The options of synthetic_scans(): five houses (one held out), a few dozen routes.
inline graph::SyntheticWorldOptions synthetic_scans_options() {
  graph::SyntheticWorldOptions o;
  o.seed = 11;
  o.houses = 5;
  o.unseen_houses = 1;
  o.train_paths_per_house = 8;
  o.val_seen_paths_per_house = 3;
  o.val_unseen_paths_per_house = 6;
  o.test_paths_per_house = 2;
  return o;
}

inline SyntheticScans make_synthetic_scans(const graph::SyntheticWorldOptions& options) {
  graph::SyntheticWorld world = graph::SyntheticWorld::generate(options);
  std::vector<std::string> names = world.train_scans();
  names.insert(names.end(), world.unseen_scans().begin(), world.unseen_scans().end());
  std::vector<graph::Scan> scans;
  for (const std::string& name : names) {
    const std::string file = "connectivity/" + name + "_connectivity.json";
    scans.push_back(graph::Scan::parse(world.files().at(file), name, file));
  }
  auto split = [&](const std::string& name) {
    const std::string file = "R2R/R2R_" + name + ".json";
    return graph::Dataset::parse(world.files().at(file), file);
  };
  auto train = split("train"), val_seen = split("val_seen"), val_unseen = split("val_unseen");
  return {std::move(world), graph::ScanSet::from_scans(std::move(scans), 1), std::move(train),
          std::move(val_seen), std::move(val_unseen)};
}

// Generated once per test process.
inline const SyntheticScans& synthetic_scans() {
  static const SyntheticScans scans = make_synthetic_scans(synthetic_scans_options());
  return scans;
}

}  // namespace avln::test
