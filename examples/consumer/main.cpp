// Consumer of an installed avln: loads one connectivity file and prints its size and a shortest path.
// Usage: consumer <scan>_connectivity.json
#include <avln/graph/error.hpp>
#include <avln/graph/scan.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer <scan>_connectivity.json\n");
    return 2;
  }
  try {
    const auto scan = avln::graph::Scan::load(argv[1]);
    const avln::graph::ShortestPaths paths(scan);
    avln::graph::VertexId a = avln::graph::kNoVertex, b = avln::graph::kNoVertex;
    for (avln::graph::VertexId v = 0; v < scan.size(); ++v) {
      if (!scan.is_node(v)) continue;
      if (a == avln::graph::kNoVertex) a = v;
      b = v;
    }
    std::printf("%s: %zu nodes, %zu edges\n", scan.name().c_str(), scan.num_nodes(), scan.num_edges());
    if (a != avln::graph::kNoVertex)
      std::printf("d(first, last node) = %.6f m over %zu viewpoints\n", paths.distance(a, b),
                  paths.path(a, b).size());
  } catch (const avln::Error& e) {
    std::fprintf(stderr, "consumer: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
