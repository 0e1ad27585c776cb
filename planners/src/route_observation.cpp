#include <algorithm>
#include <avln/planners/error.hpp>
#include <avln/planners/route_observation.hpp>

#include "navigation_episode.hpp"

namespace avln::planners {

RouteObservation observe_route(const graph::ScanSet& scans, const ObservationSource& features,
                               const graph::Episode& route, std::span<const graph::VertexId> path) {
  if (path.empty()) throw Error(route.scan, detail::episode_item(route), "empty path");
  if (!scans.contains(route.scan))
    throw Error(scans.directory().string(), detail::episode_item(route), "unknown scan " + route.scan);
  const auto& scan = scans.scan(route.scan);
  graph::Episode start = route;  // start_episode reads the start viewpoint from the path
  start.path = {scan.viewpoint_id(path.front())};
  auto run = detail::start_episode(scans, start, false);
  const auto f = static_cast<Eigen::Index>(features.feature_size());
  const auto steps = static_cast<Eigen::Index>(path.size());
  RouteObservation out;
  out.panoramas.resize(graph::kViewCount * steps, f);
  out.actions = FeatureMatrix::Zero(steps, f);
  for (Eigen::Index s = 0; s < steps; ++s) {
    run.candidates = graph::panorama_candidates(scan, run.state.viewpoint, run.state.view_index);
    const auto obs = detail::observe(run, run.state, run.candidates, 0, start, &features);
    out.panoramas.middleRows(graph::kViewCount * s, graph::kViewCount) = obs.panorama;
    if (s + 1 == steps) break;
    const auto next = path[static_cast<std::size_t>(s + 1)];
    const auto it = std::find_if(run.candidates.begin(), run.candidates.end(),
                                 [next](const graph::Candidate& c) { return c.viewpoint == next; });
    if (it == run.candidates.end())
      throw Error(scan.name(), detail::episode_item(route),
                  "viewpoint " + scan.viewpoint_id(next) + " is not a candidate of " +
                      scan.viewpoint_id(run.state.viewpoint) + " (step " + std::to_string(s + 1) + ")");
    out.actions.row(s) = obs.candidate_features.row(it - run.candidates.begin());
    detail::move_episode(run, *it);
  }
  return out;
}

RouteObservation observe_route(const graph::ScanSet& scans, const ObservationSource& features,
                               const graph::Episode& route) {
  if (route.path.empty()) throw Error(route.scan, detail::episode_item(route), "empty path");
  if (!scans.contains(route.scan))
    throw Error(scans.directory().string(), detail::episode_item(route), "unknown scan " + route.scan);
  const auto& scan = scans.scan(route.scan);
  std::vector<graph::VertexId> path;
  for (const auto& id : route.path) {
    const auto v = scan.find(id);
    if (!v) throw Error(scan.name(), detail::episode_item(route), "unknown viewpoint " + id);
    path.push_back(*v);
  }
  return observe_route(scans, features, route, path);
}

}  // namespace avln::planners
