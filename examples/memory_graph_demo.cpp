// What an agent's memory graph holds as it walks a val_seen reference path: visited viewpoints, ghosts
// (seen as neighbours only), edges, and the hop-count vs metric shortest paths back to the start.
// Usage: memory_graph_demo [DATA_DIR]   (default AVLN_DATA, else ../shared/data)
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/memory_graph.hpp>
#include <avln/graph/scan_set.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace {

std::string short_id(const avln::graph::Scan& scan, avln::graph::VertexId v) {
  return scan.viewpoint_id(v).substr(0, 6);
}

void print_path(const char* label, const avln::graph::MemoryGraph& memory,
                const std::vector<avln::graph::VertexId>& p) {
  std::printf("  %-34s", label);
  for (auto v : p) std::printf(" %s%s", short_id(memory.scan(), v).c_str(), memory.ghost(v) ? "*" : "");
  std::printf("   (%zu hops, %.2f m)\n", p.size() - 1, memory.path_length(p));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string data = argc > 1                   ? argv[1]
                           : std::getenv("AVLN_DATA") ? std::getenv("AVLN_DATA")
                                                      : "../shared/data";
  try {
    const auto val_seen = avln::graph::Dataset::load(data + "/R2R/R2R_val_seen.json");
    const auto& episode = val_seen.paths().front();
    const auto scans = avln::graph::ScanSet::load(data + "/connectivity", {episode.scan});
    const auto& scan = scans.scan(episode.scan);
    std::printf("scan %s, val_seen path_id %lld, %zu viewpoints on the reference path\n", scan.name().c_str(),
                episode.path_id, episode.path.size());
    avln::graph::MemoryGraph memory(scan);
    const auto start = scan.index(episode.path.front());
    for (const auto& vp : episode.path) {
      const auto v = scan.index(vp);
      memory.observe(v);
      std::printf("observe %s: %zu visited, %zu ghosts, %zu edges\n", short_id(scan, v).c_str(),
                  memory.num_visited(), memory.num_known() - memory.num_visited(), memory.num_edges());
    }
    const auto here = scan.index(episode.path.back());
    std::printf("paths from the goal %s back to the start %s (* = ghost):\n", short_id(scan, here).c_str(),
                short_id(scan, start).c_str());
    // A ghost seen from the start: the hop-count path may cut through other ghosts, the visited-only one
    // cannot.
    avln::graph::VertexId ghost = start;
    for (auto v : memory.known_vertices())
      if (memory.ghost(v) && scan.adjacent(v, start)) ghost = v;
    print_path("hop count, through ghosts:", memory, memory.shortest_path(here, start));
    print_path("metres, through ghosts:", memory,
               memory.shortest_path(here, start, {avln::graph::MemoryWeight::metres, true}));
    print_path("metres, visited viewpoints only:", memory,
               memory.shortest_path(here, start, {avln::graph::MemoryWeight::metres, false}));
    std::printf("scan's true distance: %.2f m\nto the ghost %s beside the start:\n",
                scans.paths(scan.name()).distance(here, start), short_id(scan, ghost).c_str());
    print_path("hop count, through ghosts:", memory, memory.shortest_path(here, ghost));
    print_path("metres, visited viewpoints only:", memory,
               memory.shortest_path(here, ghost, {avln::graph::MemoryWeight::metres, false}));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "memory_graph_demo: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
