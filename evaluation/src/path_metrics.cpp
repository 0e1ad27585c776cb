#include <algorithm>
#include <avln/evaluation/error.hpp>
#include <avln/evaluation/path_metrics.hpp>
#include <cmath>

namespace avln::evaluation {
namespace {

void require_nonempty(std::span<const graph::VertexId> reference, std::span<const graph::VertexId> query) {
  if (reference.empty() || query.empty())
    throw Error("", "path metrics", "reference and query must not be empty");
}

}  // namespace

double dtw(const graph::ShortestPaths& paths, std::span<const graph::VertexId> reference,
           std::span<const graph::VertexId> query) {
  require_nonempty(reference, query);
  const std::size_t m = reference.size();
  thread_local std::vector<double> previous, current;  // two rows of M, reused from call to call
  previous.assign(m + 1, graph::kInfinity);
  current.assign(m + 1, graph::kInfinity);
  previous[0] = 0.0;
  for (graph::VertexId q : query) {
    const double* row = paths.distances_from(q);
    current[0] = graph::kInfinity;
    for (std::size_t j = 1; j <= m; ++j) {
      const double best = std::min({previous[j], current[j - 1], previous[j - 1]});
      current[j] = row[reference[j - 1]] + best;
    }
    std::swap(previous, current);
  }
  return previous[m];
}

double ndtw(const graph::ShortestPaths& paths, std::span<const graph::VertexId> reference,
            std::span<const graph::VertexId> query, double threshold) {
  return std::exp(-dtw(paths, reference, query) / (static_cast<double>(reference.size()) * threshold));
}

double sdtw(const graph::ShortestPaths& paths, std::span<const graph::VertexId> reference,
            std::span<const graph::VertexId> query, double threshold) {
  const double value = ndtw(paths, reference, query, threshold);
  return success_weighted_ndtw(value, paths.distance(query.back(), reference.back()), threshold);
}

double success_weighted_ndtw(double ndtw, double navigation_error, double success_distance) {
  return navigation_error <= success_distance ? ndtw : 0.0;
}

double cls(const graph::ShortestPaths& paths, std::span<const graph::VertexId> reference,
           std::span<const graph::VertexId> query, double threshold) {
  require_nonempty(reference, query);
  double coverage = 0.0;
  for (graph::VertexId r : reference) {
    const double* row = paths.distances_from(r);
    double nearest = graph::kInfinity;
    for (graph::VertexId q : query) nearest = std::min(nearest, row[q]);
    coverage += std::exp(-nearest / threshold);
  }
  coverage /= static_cast<double>(reference.size());
  const double expected = coverage * graph::geodesic_length(paths, reference);
  const double denominator = expected + std::fabs(expected - graph::geodesic_length(paths, query));
  const double length_score = denominator == 0.0 ? 1.0 : expected / denominator;
  return coverage * length_score;
}

}  // namespace avln::evaluation
