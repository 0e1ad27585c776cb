// Fuzz target: a routes file (R2R format, read as route exclusions), its statistics, and its validation
// against the synthetic world the routes seeds come from (scan, viewpoints, edges).
// Usage: routes_fuzz CORPUS_DIR   (tests/fuzz/run.sh builds and runs it)
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/scan.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/route_sampler.hpp>
#include <cstdint>
#include <fuzz_file.hpp>
#include <fuzz_inputs.hpp>
#include <string>

namespace {

const avln::graph::ScanSet& world_scans() {
  static const avln::graph::ScanSet scans = [] {
    const auto world = avln::graph::SyntheticWorld::generate(avln::fuzz::world_options());
    std::vector<avln::graph::Scan> list;
    for (const auto& [file, text] : world.files()) {
      const std::string prefix = "connectivity/", suffix = "_connectivity.json";
      if (file.starts_with(prefix) && file.ends_with(suffix)) {
        std::string name = file.substr(prefix.size(), file.size() - prefix.size() - suffix.size());
        list.push_back(avln::graph::Scan::parse(text, std::move(name), file));
      }
    }
    return avln::graph::ScanSet::from_scans(std::move(list), 1);
  }();
  return scans;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& scans = world_scans();
  try {
    const auto file = avln::fuzz::write_input("routes.json", data, size);
    avln::planners::RouteExclusions exclusions;
    exclusions.add_file(file);
    const auto routes = avln::graph::Dataset::load(file);
    (void)avln::planners::route_stats(routes.paths());
    routes.validate(scans);
  } catch (const avln::Error&) {
  }
  return 0;
}
