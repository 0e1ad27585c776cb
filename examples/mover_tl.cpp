// Trajectory length of each mover on a scripted exploration of the val_seen episodes: at every step of
// the reference path the agent explores every other direction (graph neighbour), 1..4 hops along the
// teacher's path to the goal from there (length drawn per direction from the seed), then moves on; it
// stops at the goal without exploring there. Prints the mean TL per mover and go-back / lazy.
// Usage: mover_tl [--data DIR] [--seed N] [--rate R]   (R: fraction of steps that explore, default 1)
#include <algorithm>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/graph/seeded_random.hpp>
#include <avln/planners/movers.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <random>
#include <string>

namespace {

using avln::graph::VertexId;
namespace planners = avln::planners;

planners::ExplorationPlan scripted_plan(const avln::graph::Scan& scan, const avln::graph::ShortestPaths& sp,
                                        const std::vector<VertexId>& reference, double rate,
                                        std::mt19937_64& rng) {
  const VertexId goal = reference.back();
  planners::ExplorationPlan plan{reference.front(), {}};
  for (std::size_t t = 0; t + 1 < reference.size(); ++t) {
    planners::NavigationStep step;
    step.next = reference[t + 1];
    const bool explore = static_cast<double>(avln::graph::uniform_below(rng, 1000000)) < rate * 1e6;
    for (VertexId c : scan.neighbors(reference[t])) {
      if (!explore || c == step.next) continue;
      planners::Walk e{c};
      const int hops = avln::graph::uniform_int(rng, 1, 4);
      for (int h = 1; h < hops && e.back() != goal; ++h) e.push_back(sp.next_hop(e.back(), goal));
      step.explorations.push_back(e);
    }
    plan.steps.push_back(step);
  }
  plan.steps.push_back({});  // stop at the goal
  return plan;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = std::getenv("AVLN_DATA") ? std::getenv("AVLN_DATA") : "../shared/data";
  std::uint64_t seed = 0;
  double rate = 1.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--data")
      data = argv[i + 1];
    else if (flag == "--seed")
      seed = std::stoull(argv[i + 1]);
    else if (flag == "--rate")
      rate = std::stod(argv[i + 1]);
  }
  try {
    const auto val_seen = avln::graph::Dataset::load(data + "/R2R/R2R_val_seen.json");
    const auto& episodes = val_seen.paths();
    std::vector<std::string> names;
    for (const auto& e : episodes)
      if (std::find(names.begin(), names.end(), e.scan) == names.end()) names.push_back(e.scan);
    const auto scans = avln::graph::ScanSet::load(data + "/connectivity", names);
    std::mt19937_64 rng(seed);
    const char* labels[] = {"shortest (no exploration)",   "go-back",
                            "lazy (metres, visited only)", "lazy (hops, through ghosts)",
                            "released rewrite (HEAD)",     "first visits (NB20)"};
    double total[6] = {0, 0, 0, 0, 0, 0};
    for (const auto& e : episodes) {
      const auto& scan = scans.scan(e.scan);
      const auto& sp = scans.paths(e.scan);
      std::vector<VertexId> reference;
      for (const auto& vp : e.path) reference.push_back(scan.index(vp));
      const auto plan = scripted_plan(scan, sp, reference, rate, rng);
      const auto obs = plan.observations();
      avln::graph::MemoryGraph memory(scan);
      for (VertexId v : obs) memory.observe(v);
      const auto raw = plan.raw_sequence();
      const planners::Walk walks[6] = {
          reference,
          planners::go_back_walk(scan, plan),
          planners::lazy_walk(scan, obs, plan.stop()),
          planners::lazy_walk(scan, obs, plan.stop(), {{avln::graph::MemoryWeight::hops, true}}),
          planners::released_lazy_rewrite(raw, memory),
          planners::first_visit_walk(raw)};
      for (int m = 0; m < 6; ++m) total[m] += avln::graph::geodesic_length(sp, walks[m]);
    }
    const double n = static_cast<double>(episodes.size());
    std::printf("val_seen: %zu episodes, explore rate %.2f, seed %llu\n", episodes.size(), rate,
                static_cast<unsigned long long>(seed));
    std::printf("%-30s %8s %8s\n", "mover", "TL (m)", "/ lazy");
    for (int m = 0; m < 6; ++m)
      std::printf("%-30s %8.2f %8.2f\n", labels[m], total[m] / n, total[m] / total[2]);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "mover_tl: error: %s\n", ex.what());
    return 1;
  }
  return 0;
}
