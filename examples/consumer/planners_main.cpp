// Consumer of an installed avln::planners and avln::synthetic (no OMPL or OctoMap headers): generates
// a small synthetic world, samples R2R-protocol routes in it and prints how many it found.
// Usage: consumer_planners <empty output folder>
#include <avln/graph/error.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/route_sampler.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer_planners <output folder>\n");
    return 2;
  }
  try {
    const auto world = avln::graph::SyntheticWorld::generate({.seed = 3, .houses = 2, .unseen_houses = 1});
    world.write(argv[1]);
    const auto scans = avln::graph::ScanSet::load(std::string(argv[1]) + "/connectivity");
    std::vector<std::string> names;
    for (std::size_t i = 0; i < scans.size(); ++i) names.push_back(scans.scan_at(i).name());
    const auto sample = avln::planners::sample_routes(scans, names, 10, {}, {.seed = 1});
    std::printf("synthetic: %zu scans, %zu routes sampled\n", scans.size(), sample.routes.size());
  } catch (const avln::Error& e) {
    std::fprintf(stderr, "consumer_planners: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
