// Graph and route invariants of synthetic worlds as RapidCheck properties over seeds (small worlds).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <cmath>
#include <numbers>
#include <set>

#include "synthetic_fixture.hpp"

namespace {

using avln::graph::Dataset;
using avln::graph::kNoVertex;
using avln::graph::Scan;
using avln::graph::ShortestPaths;
using avln::graph::SyntheticWorld;
using avln::graph::VertexId;

constexpr double kTolerance = 1e-9;

std::vector<Scan> scans_of(const SyntheticWorld& world) {
  std::vector<Scan> out;
  for (const auto& [path, content] : world.files()) {
    if (!path.starts_with("connectivity/") || !path.ends_with("_connectivity.json")) continue;
    const std::string name = path.substr(13, path.size() - 13 - 18);
    out.push_back(Scan::parse(content, name, path));
  }
  return out;
}

// The first violated graph invariant, or "".
std::string graph_violation(const Scan& scan, const ShortestPaths& sp) {
  const auto n = static_cast<VertexId>(scan.size());
  VertexId root = kNoVertex;
  for (VertexId v = 0; v < n; ++v) {
    if (scan.included(v) && root == kNoVertex) root = v;
    for (VertexId u : scan.neighbors(v))
      if (!scan.adjacent(u, v)) return fmt::format("{}: edge {}-{} not symmetric", scan.name(), v, u);
  }
  for (VertexId v = 0; v < n; ++v) {
    if (!scan.included(v)) continue;
    if (!scan.is_node(v)) return fmt::format("{}: viewpoint {} isolated", scan.name(), v);
    if (!std::isfinite(sp.distance(root, v)))
      return fmt::format("{}: {} not connected to {}", scan.name(), v, root);
  }
  for (VertexId u = 0; u < n; ++u) {
    if (!scan.included(u)) continue;
    for (VertexId g = 0; g < n; ++g) {
      if (!scan.included(g) || u == g) continue;
      const VertexId nh = sp.next_hop(u, g);
      if (nh == kNoVertex || !scan.adjacent(u, nh))
        return fmt::format("{}: next hop {}->{} not a neighbour", scan.name(), u, g);
      const double via = scan.edge_length(u, nh) + sp.distance(nh, g);
      if (std::fabs(sp.distance(u, g) - via) > kTolerance)
        return fmt::format("{}: d({},{}) = {} but w + d(next hop) = {}", scan.name(), u, g, sp.distance(u, g),
                           via);
      for (VertexId m = 0; m < n; ++m) {
        if (!scan.included(m)) continue;
        if (sp.distance(u, g) > sp.distance(u, m) + sp.distance(m, g) + kTolerance)
          return fmt::format("{}: triangle inequality fails for {}, {}, {}", scan.name(), u, m, g);
      }
    }
    for (VertexId v : scan.neighbors(u))
      if (std::fabs(sp.distance(u, v) - scan.edge_length(u, v)) > kTolerance)
        return fmt::format("{}: edge {}-{} longer than the shortest path", scan.name(), u, v);
  }
  return "";
}

RC_GTEST_PROP(SyntheticProperties, GraphInvariantsHoldForAnySeed, ()) {
  const auto seed = *rc::gen::inRange<std::uint64_t>(0, std::uint64_t{1} << 48);
  const SyntheticWorld world = SyntheticWorld::generate(avln::test::small_world(seed));
  for (const Scan& scan : scans_of(world)) {
    const ShortestPaths sp(scan);
    const std::string violation = graph_violation(scan, sp);
    RC_ASSERT(violation == "");
  }
}

// The first record of `data` that breaks the R2R protocol, or "".
std::string route_violation(const Dataset& data, const std::map<std::string, Scan>& scans, bool has_goal) {
  for (const auto& r : data.paths()) {
    const std::string where = fmt::format("path {}", r.path_id);
    if (!scans.count(r.scan)) return where + ": unknown scan";
    const Scan& scan = scans.at(r.scan);
    if (r.heading < 0 || r.heading >= 2 * std::numbers::pi) return where + ": heading out of [0, 2pi)";
    if (std::fabs(r.heading * 1000 - std::round(r.heading * 1000)) > 1e-6)
      return where + ": heading not 3 decimals";
    if (r.instructions.size() != 3) return where + ": not 3 instructions";
    if (std::set<std::string>(r.instructions.begin(), r.instructions.end()).size() != 3)
      return where + ": repeated instruction";
    if (!has_goal) {
      if (r.path.size() != 1 || r.distance) return where + ": test record holds more than the start";
      continue;
    }
    if (r.path.size() < 5 || r.path.size() > 7) return where + ": not 4-6 edges";
    const ShortestPaths sp(scan);
    double length = 0;
    std::set<std::string> seen;
    for (std::size_t i = 0; i < r.path.size(); ++i) {
      if (!seen.insert(r.path[i]).second) return where + ": repeated viewpoint";
      if (i > 0) length += scan.edge_length(scan.index(r.path[i - 1]), scan.index(r.path[i]));
    }
    const double shortest = sp.distance(scan.index(r.path.front()), scan.index(r.path.back()));
    if (std::fabs(length - shortest) > kTolerance) return where + ": not a shortest path";
    if (length < 5.0) return where + ": shorter than 5 m";
    if (!r.distance || *r.distance != std::round(length * 100) / 100)
      return where + ": distance is not the length";
  }
  return "";
}

RC_GTEST_PROP(SyntheticProperties, RoutesFollowTheR2RProtocolForAnySeed, ()) {
  const auto seed = *rc::gen::inRange<std::uint64_t>(0, std::uint64_t{1} << 48);
  const SyntheticWorld world = SyntheticWorld::generate(avln::test::small_world(seed));
  std::map<std::string, Scan> scans;
  for (Scan& s : scans_of(world)) scans.emplace(s.name(), std::move(s));
  std::set<long long> ids;
  std::set<std::string> routes;
  for (const std::string split : {"train", "val_seen", "val_unseen", "test"}) {
    const std::string file = "R2R/R2R_" + split + ".json";
    const Dataset data = Dataset::parse(world.files().at(file), file);
    const std::string violation = route_violation(data, scans, split != "test");
    RC_ASSERT(violation == "");
    const auto& home = split == "train" || split == "val_seen" ? world.train_scans() : world.unseen_scans();
    for (const auto& r : data.paths()) {
      RC_ASSERT(std::find(home.begin(), home.end(), r.scan) != home.end());
      RC_ASSERT(ids.insert(r.path_id).second);
      // New routes in every split: no start/goal pair twice (test records keep only the start).
      if (split != "test") RC_ASSERT(routes.insert(r.scan + r.path.front() + r.path.back()).second);
    }
  }
}

}  // namespace
