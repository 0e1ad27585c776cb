// The key of one (scan, viewpoint) row in the feature stores (ObjectObservations, FeatureCache).
// Usage: rows_.emplace(feature_row_key(scan.name(), scan.viewpoint_id(v)), row);
#pragma once

#include <string>
#include <string_view>

namespace avln::graph {

// "<scan>\t<viewpoint>": ids never contain a tab, so distinct pairs get distinct keys.
inline std::string feature_row_key(std::string_view scan, std::string_view viewpoint) {
  std::string key;
  key.reserve(scan.size() + 1 + viewpoint.size());
  key.append(scan).append("\t").append(viewpoint);
  return key;
}

}  // namespace avln::graph
