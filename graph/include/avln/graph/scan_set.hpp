// The scans of a connectivity folder, with their all-pairs shortest paths, looked up by name.
// Usage: auto scans = avln::graph::ScanSet::load("../shared/data/connectivity");
//        const auto& sp = scans.paths("2t7WUuJeko7");
// The set owns its scans and paths (stable addresses: references stay valid as long as the set, moves
// included); it is immutable after load, so its const members may be called from any number of threads.
#pragma once

#include <avln/graph/scan.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace avln::graph {

class ScanSet {
 public:
  // Loads the scans of `dir`: those named in `names`, or, when empty, those of `dir/scans.txt` if it
  // exists, else every `*_connectivity.json`. Shortest paths are computed for all of them (threads:
  // 0 = hardware concurrency). Throws graph::Error naming the file and item on bad input, and
  // graph::Error("<dir>", "", "not a directory") when `dir` is missing, whether or not `names` is given.
  // `distances` says when each scan's rows of distances are computed (ShortestPaths).
  static ScanSet load(const std::filesystem::path& dir, const std::vector<std::string>& names = {},
                      unsigned threads = 0, Distances distances = Distances::all);
  // Builds from scans already in memory.
  static ScanSet from_scans(std::vector<Scan> scans, unsigned threads = 0);

  std::size_t size() const noexcept { return scans_.size(); }
  bool contains(const std::string& name) const;
  // Throws graph::Error("<dir>", "scan <name>", "unknown scan") when absent.
  const Scan& scan(const std::string& name) const;
  const ShortestPaths& paths(const std::string& name) const;
  // Scans in load order.
  const Scan& scan_at(std::size_t i) const { return *scans_.at(i).scan; }
  const ShortestPaths& paths_at(std::size_t i) const { return *scans_.at(i).paths; }
  const std::filesystem::path& directory() const noexcept { return dir_; }

 private:
  struct Entry {
    std::unique_ptr<Scan> scan;
    std::unique_ptr<ShortestPaths> paths;
  };
  std::size_t position(const std::string& name) const;

  std::filesystem::path dir_;
  std::vector<Entry> scans_;
};

// Scan names of a folder as load() would choose them (scans.txt, else the connectivity files, sorted).
std::vector<std::string> list_scans(const std::filesystem::path& dir);

}  // namespace avln::graph
