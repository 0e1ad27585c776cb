// Fuzz target: a connectivity JSON document (graph::Scan::parse), then the shortest paths over it;
// and, differentially, a document the fast On-Demand reader accepts must be read by the DOM reader to
// the same values (graph/src/connectivity_file.hpp), or the target traps.
// Usage: connectivity_fuzz CORPUS_DIR   (tests/fuzz/run.sh builds and runs it)
#include <avln/graph/error.hpp>
#include <avln/graph/scan.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <cstdint>
#include <string>
#include <string_view>

#include "connectivity_file.hpp"

namespace {

void check_readers_agree(std::string_view json) {
  thread_local simdjson::ondemand::parser parser;
  std::string padded;
  padded.reserve(json.size() + simdjson::SIMDJSON_PADDING);
  padded.assign(json);
  const auto fast = avln::graph::read_connectivity_on_demand(
      parser, simdjson::padded_string_view(padded.data(), padded.size(), padded.capacity()));
  if (!fast) return;
  try {
    if (!avln::graph::same_values(*fast, avln::graph::read_connectivity_dom(json, "fuzz"))) __builtin_trap();
  } catch (const avln::Error&) {
    __builtin_trap();  // the fast reader accepted what the DOM reader refuses
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const std::string_view json(reinterpret_cast<const char*>(data), size);
    check_readers_agree(json);
    const auto scan = avln::graph::Scan::parse(json, "fuzz", "fuzz_connectivity.json");
    if (scan.size() == 0) return 0;
    // One row (the all-pairs table of a large input would only measure memory).
    const avln::graph::ShortestPaths paths(scan, avln::graph::Distances::on_demand);
    for (avln::graph::VertexId v = 0; v < scan.size(); ++v) (void)paths.path(0, v);
  } catch (const avln::Error&) {
  }
  return 0;
}
