// R2R-protocol route sampling on one real scan: how many start/goal pairs pass the filters, a few
// sampled routes, and their statistics next to the scan's R2R train routes.
// Usage: route_sampling_demo [DATA_DIR] [SCAN]   (defaults: AVLN_DATA or ../shared/data, 17DRP5sb8fy)
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/route_sampler.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  const std::string data = argc > 1                   ? argv[1]
                           : std::getenv("AVLN_DATA") ? std::getenv("AVLN_DATA")
                                                      : "../shared/data";
  const std::string name = argc > 2 ? argv[2] : "17DRP5sb8fy";
  namespace planners = avln::planners;
  try {
    const auto scans = avln::graph::ScanSet::load(data + "/connectivity", {name});
    planners::RouteExclusions train;
    std::vector<avln::graph::PathRecord> train_routes;
    const auto train_set = avln::graph::Dataset::load(data + "/R2R/R2R_train.json");
    for (const auto& r : train_set.paths())
      if (r.scan == name) {
        train.add(r.scan, r.path.front(), r.path.back());
        train_routes.push_back(r);
      }
    const std::vector<std::string> names{name};
    const auto all = planners::sample_routes(scans, names, planners::kAllRoutes, train, {{}, 1});
    std::printf(
        "scan %s: %zu viewpoints, %zu candidate routes (4-6 edges, >= 5 m) besides its %zu train routes\n",
        name.c_str(), scans.scan(name).size(), all.available, train_routes.size());
    const auto sample = planners::sample_routes(scans, names, 5, train, {{}, 1});
    for (const auto& r : sample.routes) {
      std::printf("  heading %.3f  %.2f m  %zu edges:", r.heading, r.distance, r.path.size() - 1);
      for (auto v : r.path) std::printf(" %s", scans.scan(name).viewpoint_id(v).substr(0, 6).c_str());
      std::printf("\n");
    }
    std::vector<avln::graph::PathRecord> sampled;
    for (const auto& r : all.routes)
      sampled.push_back({0, name, std::vector<std::string>(r.path.size()), r.heading, r.distance, {}});
    const planners::RouteStats stats[2] = {planners::route_stats(train_routes),
                                           planners::route_stats(sampled)};
    const char* labels[2] = {"R2R train", "all candidates"};
    for (int k = 0; k < 2; ++k) {
      std::printf("%-15s %5zu routes, edges", labels[k], stats[k].routes);
      for (auto [e, n] : stats[k].edges)
        std::printf(" %zu:%.1f%%", e, 100.0 * static_cast<double>(n) / static_cast<double>(stats[k].routes));
      std::printf(", length quartiles %.2f / %.2f / %.2f m\n", stats[k].quartiles[0], stats[k].quartiles[1],
                  stats[k].quartiles[2]);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "route_sampling_demo: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
