// Consumer of an installed avln::continuous: the free space of one connectivity file and a continuous
// path between its first and last graph nodes.
// Usage: consumer_continuous <scan>_connectivity.json
#include <avln/continuous/ompl_bridge.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/scan.hpp>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer_continuous <scan>_connectivity.json\n");
    return 2;
  }
  try {
    const auto scan = avln::graph::Scan::load(argv[1]);
    avln::graph::VertexId a = avln::graph::kNoVertex, b = avln::graph::kNoVertex;
    for (avln::graph::VertexId v = 0; v < scan.size(); ++v) {
      if (!scan.is_node(v)) continue;
      if (a == avln::graph::kNoVertex) a = v;
      b = v;
    }
    const avln::planners::OmplPlanner planner(scan, avln::graph::FreeSpaceMap::build(scan));
    const auto path = planner.plan(a, b);
    std::printf("continuous: solved %d, %.3f m\n", path.solved() ? 1 : 0, path.length);
  } catch (const avln::Error& e) {
    std::fprintf(stderr, "consumer_continuous: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
