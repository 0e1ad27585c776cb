// The 36 discretized views of a panorama, the angle feature, and EnvDrop's navigable candidates of a
// viewpoint (pointId, idx, relative heading, absolute elevation) in first-discovery order.
// Usage: auto cands = avln::graph::panorama_candidates(scan, v, /*agent view index*/ 12);
//        auto f = avln::graph::angle_feature(cands[0].heading, cands[0].elevation);  // 128 floats
#pragma once

#include <avln/graph/scan.hpp>
#include <vector>

namespace avln::graph {

inline constexpr int kViewCount = 36;
inline constexpr int kAngleFeatureSize = 128;

// Heading (view mod 12) * 30 deg and elevation (view div 12 - 1) * 30 deg of a view index, as the
// simulator holds them. Throw graph::Error for a view outside 0..35.
double view_heading(int view);
double view_elevation(int view);

// EnvDrop's angle feature: [sin h, cos h, sin e, cos e] tiled size/4 times (interleaved).
// Throws graph::Error unless size is a positive multiple of 4.
std::vector<float> angle_feature(double heading, double elevation, int size = kAngleFeatureSize);

struct Candidate {
  VertexId viewpoint = kNoVertex;
  int point_id = 0;             // the view (0..35) that sees it most centrally
  int nav_index = 0;            // its index in that view's navigableLocations (makeAction index)
  double heading = 0;           // relative to the agent's snapped heading, not wrapped (EnvDrop)
  double elevation = 0;         // absolute elevation of the neighbour
  double absolute_heading = 0;  // view heading + rel_heading (EnvDrop's normalized_heading)
  double angular_distance = 0;  // sqrt(rel_heading^2 + rel_elevation^2) in view point_id
  double distance = 0;          // metres
};

// EnvDrop candidates of viewpoint v for an agent whose view index is `agent_view` (only its heading
// column matters), by the 36-view sweep of docs/conventions.md 2.5/2.6. Throws graph::Error for an
// excluded or unknown viewpoint or a view outside 0..35.
std::vector<Candidate> panorama_candidates(const Scan& scan, VertexId v, int agent_view);

// pointId of neighbour `to` seen from `from` by the closed form of docs/conventions.md 2.6. Throws
// graph::Error when they are not neighbours or have no horizontal offset.
int closed_form_point_id(const Scan& scan, VertexId from, VertexId to);

}  // namespace avln::graph
