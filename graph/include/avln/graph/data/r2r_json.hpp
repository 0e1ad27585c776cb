// Writing R2R-format files: the inverse of graph::Dataset::parse for its path records.
// Usage: write_text_file_atomic("spoken.json", avln::graph::r2r_json(records));
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <span>
#include <string>

namespace avln::graph {

// R2R-format JSON of `records`, one per line: distance (when known), scan, path_id, path, heading,
// instructions; Dataset::parse reads it back to the same records.
std::string r2r_json(std::span<const PathRecord> records);

}  // namespace avln::graph
