// What the navigation graph says about a candidate step and a camera does not: the step's length, its
// change of height (stairs), how many ways lead on from the candidate, and whether the agent has stood
// there this episode. ObservationFeatures appends them to the candidate rows when asked to.
// Usage: auto g = avln::planners::candidate_graph_features(scan, here, candidate.viewpoint, &path);
//        // g = {length m, height change m, onward neighbours * 0.1, visited 0 | 1}
#pragma once

#include <array>
#include <avln/graph/scan.hpp>
#include <vector>

namespace avln::planners {

inline constexpr int kGraphFeatureSize = 4;
// Scale of the onward-neighbour count, so that a typical count (1-10) is of the size of the others.
inline constexpr float kOnwardNeighbourScale = 0.1f;

// The graph features of the step from `from` to its neighbour `to`:
//   [0] the edge length in metres (graph::Scan::edge_length);
//   [1] the height change z(to) - z(from) in metres, positive upwards;
//   [2] the neighbours of `to` other than `from`, times kOnwardNeighbourScale;
//   [3] 1 when `to` is in `visited` (the episode's navigation path), else 0 (0 with a null `visited`).
// Throws graph::Error (Scan::edge_length's) when they are not neighbours.
std::array<float, kGraphFeatureSize> candidate_graph_features(const graph::Scan& scan, graph::VertexId from,
                                                              graph::VertexId to,
                                                              const std::vector<graph::VertexId>* visited);

}  // namespace avln::planners
