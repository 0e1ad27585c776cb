// The joint distribution of a reference route set (for example R2R train) over (edge count, length
// bin), which route sampling can follow (RouteSamplerOptions::match).
// Usage: const std::vector<std::filesystem::path> files{"R2R/R2R_train.json"};
//        auto train = avln::planners::RouteDistribution::load(files);
//        double p = train.share(5, train.length_bin(9.3));  // share of 5-edge routes in 9.3 m's bin
//
// Length bins: the reference lengths' deciles (the k/10 quantiles, k = 1..9, linear interpolation as
// numpy.percentile, over all reference routes pooled) split lengths into 10 bins; bin b holds lengths
// in [edge b-1, edge b) (edges -inf / +inf at the ends). Shares are reference route counts per cell
// over all reference routes. Lengths are the records' `distance` fields.
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace avln::planners {

class RouteDistribution {
 public:
  static constexpr std::size_t kLengthBins = 10;

  // Throws planners::Error(source, item, ...) for an empty set or a record without a distance.
  RouteDistribution(std::span<const graph::PathRecord> routes, const std::string& source);
  // The routes of R2R-format files pooled; throws graph::Error (not R2R format) or planners::Error
  // (a file with no routes, a record without a distance) naming the file and the item.
  static RouteDistribution load(std::span<const std::filesystem::path> files);

  std::size_t length_bin(double metres) const;
  // Share of the reference routes in cell (edges, bin); 0 for cells it has none in.
  double share(std::size_t edges, std::size_t bin) const;
  const std::vector<double>& bin_edges() const noexcept { return bin_edges_; }  // kLengthBins - 1

 private:
  RouteDistribution() = default;
  void build(const std::vector<std::pair<std::size_t, double>>& routes);

  std::vector<double> bin_edges_;
  std::map<std::size_t, std::vector<double>> shares_;  // edges -> share per length bin
};

}  // namespace avln::planners
