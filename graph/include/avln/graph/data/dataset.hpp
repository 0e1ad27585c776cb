// R2R-format datasets (any split or path): path records and their expansion into episodes.
// Usage: auto data = avln::graph::Dataset::load("R2R_val_seen.json");
//        for (const auto& ep : data.episodes()) use(ep.instr_id, ep.scan, ep.start(), ep.goal());
//
// A path record with k instructions expands into k episodes with instr_id "<path_id>_<j>", j = 0..k-1,
// in file order. Test-split records hold only the start viewpoint and no distance: their episodes
// have has_goal() == false.
#pragma once

#include <avln/graph/scan_set.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace avln::graph {

struct PathRecord {
  long long path_id = 0;
  std::string scan;
  std::vector<std::string> path;   // start first, goal last (start only on the test split)
  double heading = 0;              // initial heading, radians
  std::optional<double> distance;  // metres, as written in the file (never used for scoring)
  std::vector<std::string> instructions;
};

struct Episode {
  std::string instr_id;  // "<path_id>_<instruction_index>"
  long long path_id = 0;
  int instruction_index = 0;
  std::string scan;
  std::vector<std::string> path;  // reference path (start only when there is no goal)
  double heading = 0;
  std::string instruction;  // empty for route files without instructions

  const std::string& start() const { return path.front(); }
  const std::string& goal() const { return path.back(); }
  bool has_goal() const { return path.size() > 1; }
};

class Dataset {
 public:
  // Parses an R2R-format JSON list. Throws graph::Error naming the file and the record on bad input.
  static Dataset load(const std::filesystem::path& file);
  static Dataset parse(const std::string& json, const std::string& source);

  // Checks every scan and viewpoint against `scans` and that consecutive path viewpoints are
  // neighbours; throws graph::Error naming the file, the path_id and the item.
  void validate(const ScanSet& scans) const;

  const std::string& source() const noexcept { return source_; }
  const std::vector<PathRecord>& paths() const noexcept { return paths_; }
  // Every instruction as an episode, in file order. A record without instructions gives one episode
  // "<path_id>_0" with an empty instruction (sampled routes).
  const std::vector<Episode>& episodes() const noexcept { return episodes_; }
  // Scans used, in order of first appearance.
  std::vector<std::string> scans() const;

 private:
  std::string source_;
  std::vector<PathRecord> paths_;
  std::vector<Episode> episodes_;
};

}  // namespace avln::graph
