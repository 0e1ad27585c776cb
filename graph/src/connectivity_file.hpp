// Internal: a connectivity document read into flat arrays in viewpoint order, every value checked;
// the two readers that fill it, and what Scan::parse builds the graph from.
// Usage: auto file = read_connectivity_on_demand(parser, padded_json);
//        if (!file) file = read_connectivity_dom(json, path);  // names the error, if any
#pragma once

#include <simdjson.h>

#include <Eigen/Core>
#include <avln/graph/scan.hpp>
#include <bit>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace avln::graph {

struct ConnectivityFile {
  std::vector<std::string> ids;
  std::vector<std::uint8_t> included;
  std::vector<Eigen::Vector3d> positions;  // pose[3], pose[7], pose[11]
  std::vector<float> heights;
  std::vector<std::uint8_t> unobstructed;   // n x n: row u is viewpoint u's `unobstructed`
  std::vector<VertexId> open;               // the true entries of the rows, row by row, ascending
  std::vector<std::uint32_t> open_offsets;  // row u's are open[open_offsets[u] .. open_offsets[u + 1])
};

// Whether two readings hold the same values, bit for bit.
inline bool same_values(const ConnectivityFile& a, const ConnectivityFile& b) {
  if (a.ids != b.ids || a.included != b.included || a.unobstructed != b.unobstructed || a.open != b.open ||
      a.open_offsets != b.open_offsets || a.heights != b.heights || a.positions.size() != b.positions.size())
    return false;
  for (std::size_t i = 0; i < a.positions.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (std::bit_cast<std::uint64_t>(a.positions[i][k]) != std::bit_cast<std::uint64_t>(b.positions[i][k]))
        return false;
  return true;
}

// The fast reader (simdjson On-Demand, one pass, no document tree). It reads a document only when each
// viewpoint object has exactly the fields of the format (image_id, pose, included, unobstructed, and
// optionally visible and height), each once, and everything is valid; it returns nullopt for anything
// else, and the caller then runs the DOM reader, which accepts what the format allows (fields in any
// order, unknown fields) and names the first error. What this one accepts, the DOM reader reads to the
// same values. `json` must have simdjson's padding readable after it.
std::optional<ConnectivityFile> read_connectivity_on_demand(simdjson::ondemand::parser& parser,
                                                            simdjson::padded_string_view json);

// The DOM reader: reads any document of the format, or throws graph::Error naming `source` and the
// first offending item.
ConnectivityFile read_connectivity_dom(std::string_view json, const std::string& source);

}  // namespace avln::graph
