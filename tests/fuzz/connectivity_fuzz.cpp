// Fuzz target: a connectivity JSON document (graph::Scan::parse), then the shortest paths over it.
// Usage: connectivity_fuzz CORPUS_DIR   (tests/fuzz/run.sh builds and runs it)
#include <avln/graph/error.hpp>
#include <avln/graph/scan.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const std::string_view json(reinterpret_cast<const char*>(data), size);
    const auto scan = avln::graph::Scan::parse(json, "fuzz", "fuzz_connectivity.json");
    if (scan.size() == 0) return 0;
    // One row (the all-pairs table of a large input would only measure memory).
    const avln::graph::ShortestPaths paths(scan, avln::graph::Distances::on_demand);
    for (avln::graph::VertexId v = 0; v < scan.size(); ++v) (void)paths.path(0, v);
  } catch (const avln::Error&) {
  }
  return 0;
}
