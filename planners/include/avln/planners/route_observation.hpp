// What an agent sees walking a given route: at each viewpoint of the route, the panorama and the
// feature row of the candidate it takes next (a row of zeros at the last viewpoint, where it stops).
// The walk is EnvDrop's move rule from the episode's start heading (Navigator's), so the rows are those
// a follower sees when it is teacher-forced along the route. The speaker reads routes this way.
// Usage: auto route = avln::planners::observe_route(scans, features, episode);  // episode.path = route
//        route.panoramas.rows() == 36 * route.steps();  route.actions.rows() == route.steps();
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/observation_source.hpp>
#include <span>
#include <string>
#include <vector>

namespace avln::planners {

struct RouteObservation {
  FeatureMatrix panoramas;  // (36 * S) x F: step s's panorama in rows 36 s .. 36 s + 35
  FeatureMatrix actions;    // S x F: the candidate row taken at step s; the last row (STOP) zeros

  std::size_t steps() const noexcept { return static_cast<std::size_t>(actions.rows()); }
};

// Walks `route.path` (viewpoint ids, start first) of `route.scan` from `route.heading`. Throws
// planners::Error (file: the scan, item: "episode <instr_id>") for an unknown scan or viewpoint, an
// empty path, or a viewpoint that is not a candidate of the one before it; features' own errors for
// viewpoints without features.
RouteObservation observe_route(const graph::ScanSet& scans, const ObservationSource& features,
                               const graph::Episode& route);

// The same for a route given as vertices of `route.scan`, starting at `path[0]` with `route.heading`
// (route.path is not read).
RouteObservation observe_route(const graph::ScanSet& scans, const ObservationSource& features,
                               const graph::Episode& route, std::span<const graph::VertexId> path);

}  // namespace avln::planners
