// Statistics of a data folder in the shared layout (connectivity/, R2R/R2R_<split>.json, BBox/), to
// compare a synthetic world with the real data: viewpoints per scan, degrees, edge lengths, path
// edges and lengths, instruction lengths in tokens (the R2R tokenizer), vocabulary, objects per viewpoint.
// Usage: auto real = avln::graph::compute_world_stats("../shared/data");
//        auto synthetic = avln::graph::compute_world_stats("synthetic");
//        std::cout << avln::graph::format_world_stats({{"real", real}, {"synthetic", synthetic}});
#pragma once

#include <avln/graph/graph_stats.hpp>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace avln::graph {

struct SplitStats {
  std::string split;
  std::size_t paths = 0;
  std::size_t instructions = 0;
  std::size_t scans = 0;
  std::map<std::size_t, std::size_t> edges_per_path;  // path edges -> paths (records with a goal)
  std::vector<double> distances;                      // `distance` fields, sorted
  std::vector<double> tokens;                         // tokens per instruction (split_sentence), sorted
};

struct WorldStats {
  std::size_t scans = 0;
  std::vector<double> viewpoints_per_scan;  // connectivity entries, sorted
  GraphStats graph;                         // all scans combined
  std::vector<SplitStats> splits;  // the R2R files present, in train, val_seen, val_unseen, test order
  std::size_t vocabulary = 0;      // distinct lowercase words over all instructions
  std::size_t bbox_files = 0;
  std::size_t object_entries = 0;   // (viewpoint, object) entries
  std::size_t visible_entries = 0;  // of these, seen in at least one view
  std::size_t object_names = 0;     // distinct names
};

// Reads `dir`; connectivity/ is required, R2R/ and BBox/ are used when present. Throws graph::Error
// naming the file and item on bad input.
WorldStats compute_world_stats(const std::filesystem::path& dir);

// A text table with one column per (label, stats).
std::string format_world_stats(const std::vector<std::pair<std::string, WorldStats>>& columns);

}  // namespace avln::graph
