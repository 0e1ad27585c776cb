#include <algorithm>
#include <avln/graph/quantile.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/route_distribution.hpp>
#include <cmath>

namespace avln::planners {

namespace {

// (edges, distance) of every record, checked.
void append_routes(std::span<const graph::PathRecord> routes, const std::string& source,
                   std::vector<std::pair<std::size_t, double>>& out) {
  if (routes.empty()) throw Error(source, "routes", "empty: no reference routes to match");
  for (const graph::PathRecord& r : routes) {
    const std::string item = "path_id " + std::to_string(r.path_id);
    if (r.path.empty()) throw Error(source, item, "empty path");
    if (!r.distance || !std::isfinite(*r.distance))
      throw Error(source, item, "no finite 'distance': cannot match route lengths");
    out.push_back({r.path.size() - 1, *r.distance});
  }
}

}  // namespace

RouteDistribution::RouteDistribution(std::span<const graph::PathRecord> routes, const std::string& source) {
  std::vector<std::pair<std::size_t, double>> all;
  append_routes(routes, source, all);
  build(all);
}

RouteDistribution RouteDistribution::load(std::span<const std::filesystem::path> files) {
  if (files.empty()) throw Error("route distribution", "files", "empty: name at least one route file");
  std::vector<std::pair<std::size_t, double>> all;
  for (const auto& file : files) {
    const graph::Dataset data = graph::Dataset::load(file);
    append_routes(data.paths(), file.string(), all);
  }
  RouteDistribution d;
  d.build(all);
  return d;
}

void RouteDistribution::build(const std::vector<std::pair<std::size_t, double>>& routes) {
  std::vector<double> lengths;
  for (const auto& [edges, length] : routes) lengths.push_back(length);
  std::sort(lengths.begin(), lengths.end());
  for (std::size_t k = 1; k < kLengthBins; ++k)
    bin_edges_.push_back(
        graph::linear_quantile(lengths, static_cast<double>(k) / static_cast<double>(kLengthBins)));
  const double unit = 1.0 / static_cast<double>(routes.size());
  for (const auto& [edges, length] : routes) {
    auto& row = shares_[edges];
    row.resize(kLengthBins, 0.0);
    row[length_bin(length)] += unit;
  }
}

std::size_t RouteDistribution::length_bin(double metres) const {
  return static_cast<std::size_t>(std::upper_bound(bin_edges_.begin(), bin_edges_.end(), metres) -
                                  bin_edges_.begin());
}

double RouteDistribution::share(std::size_t edges, std::size_t bin) const {
  const auto it = shares_.find(edges);
  return it == shares_.end() || bin >= kLengthBins ? 0.0 : it->second[bin];
}

}  // namespace avln::planners
