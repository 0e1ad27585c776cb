#include <algorithm>
#include <avln/planners/graph_features.hpp>

namespace avln::planners {

std::array<float, kGraphFeatureSize> candidate_graph_features(const graph::Scan& scan, graph::VertexId from,
                                                              graph::VertexId to,
                                                              const std::vector<graph::VertexId>* visited) {
  const double length = scan.edge_length(from, to);  // throws for viewpoints that are not neighbours
  const bool seen = visited && std::find(visited->begin(), visited->end(), to) != visited->end();
  return {static_cast<float>(length), static_cast<float>(scan.position(to).z() - scan.position(from).z()),
          static_cast<float>(scan.degree(to) - 1) * kOnwardNeighbourScale, seen ? 1.0f : 0.0f};
}

}  // namespace avln::planners
