#include <fmt/format.h>

#include <algorithm>
#include <avln/detail/json.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/route_sampler.hpp>
#include <avln/planners/seeded_random.hpp>
#include <cmath>
#include <map>
#include <numeric>

namespace avln::planners {

using graph::VertexId;

namespace {

std::string route_key(const std::string& scan, const std::string& start, const std::string& goal) {
  return scan + '\n' + start + '\n' + goal;
}

// Candidate routes of one scan as packed start * n + goal, and how many pass the filters before exclusions.
struct ScanCandidates {
  std::vector<std::uint64_t> pairs;
  std::size_t valid = 0;
  double weight = 0;
};

ScanCandidates scan_candidates(const graph::Scan& scan, const graph::ShortestPaths& sp,
                               const RouteBounds& bounds,
                               const std::vector<std::pair<std::string, std::string>>* excluded_ids) {
  const std::size_t n = scan.size();
  std::unordered_set<std::uint64_t> excluded;
  if (excluded_ids != nullptr)
    for (const auto& [start, goal] : *excluded_ids) {
      const auto s = scan.find(start), g = scan.find(goal);
      if (s && g) excluded.insert(std::uint64_t{*s} * n + *g);
    }
  ScanCandidates out;
  constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> depth(n);
  std::vector<VertexId> chain;
  for (VertexId s = 0; s < n; ++s) {
    if (!scan.is_node(s)) continue;
    std::fill(depth.begin(), depth.end(), kUnset);
    depth[s] = 0;
    const double* dist = sp.distances_from(s);
    for (VertexId g = 0; g < n; ++g) {
      if (g == s || !std::isfinite(dist[g]) || dist[g] < bounds.min_length) continue;
      // Edge count of path(s, g): depth in the shortest-path tree rooted at s.
      for (VertexId v = g; depth[v] == kUnset; v = sp.predecessor(s, v)) chain.push_back(v);
      for (auto it = chain.rbegin(); it != chain.rend(); ++it) depth[*it] = depth[sp.predecessor(s, *it)] + 1;
      chain.clear();
      if (depth[g] < bounds.min_edges || depth[g] > bounds.max_edges) continue;
      ++out.valid;
      const std::uint64_t key = std::uint64_t{s} * n + g;
      if (!excluded.contains(key)) out.pairs.push_back(key);
    }
  }
  const std::size_t nodes = scan.num_nodes();
  // Expected yield of raw pairs drawn in proportion to the scan's size: nodes * valid / (nodes (nodes - 1)).
  if (nodes > 1) out.weight = static_cast<double>(out.valid) / static_cast<double>(nodes - 1);
  return out;
}

// Splits `total` over the scans in proportion to `weight`, capped at `cap`, by largest remainders.
std::vector<std::size_t> allocate(std::size_t total, const std::vector<double>& weight,
                                  const std::vector<std::size_t>& cap) {
  const std::size_t m = weight.size();
  std::vector<std::size_t> quota(m, 0);
  std::vector<bool> active(m);
  for (std::size_t i = 0; i < m; ++i) active[i] = cap[i] > 0 && weight[i] > 0;
  std::size_t remaining = total;
  while (remaining > 0) {
    double sum = 0;
    for (std::size_t i = 0; i < m; ++i)
      if (active[i]) sum += weight[i];
    if (sum == 0) break;
    std::vector<std::size_t> share(m, 0);
    std::vector<std::pair<double, std::size_t>> remainder;
    std::size_t given = 0;
    for (std::size_t i = 0; i < m; ++i) {
      if (!active[i]) continue;
      const double exact = static_cast<double>(remaining) * weight[i] / sum;
      share[i] = static_cast<std::size_t>(std::floor(exact));
      given += share[i];
      remainder.push_back({exact - std::floor(exact), i});
    }
    std::stable_sort(remainder.begin(), remainder.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (std::size_t k = 0; given < remaining && k < remainder.size(); ++k, ++given)
      ++share[remainder[k].second];
    bool capped = false;
    for (std::size_t i = 0; i < m; ++i) {
      if (active[i] && quota[i] + share[i] >= cap[i]) {
        remaining -= cap[i] - quota[i];
        quota[i] = cap[i];
        active[i] = false;
        capped = true;
      }
    }
    if (capped) continue;
    for (std::size_t i = 0; i < m; ++i) quota[i] += share[i];
    remaining = 0;
  }
  return quota;
}

double round_to(double v, double scale) { return std::round(v * scale) / scale; }

}  // namespace

void RouteExclusions::add(const std::string& scan, const std::string& start, const std::string& goal) {
  if (keys_.insert(route_key(scan, start, goal)).second) by_scan_[scan].push_back({start, goal});
}

void RouteExclusions::add_file(const std::filesystem::path& file) {
  const graph::Dataset data = graph::Dataset::load(file);  // named: paths() must not outlive it
  for (const graph::PathRecord& r : data.paths()) add(r.scan, r.path.front(), r.path.back());
}

bool RouteExclusions::contains(const std::string& scan, const std::string& start,
                               const std::string& goal) const {
  return keys_.contains(route_key(scan, start, goal));
}

const std::vector<std::pair<std::string, std::string>>* RouteExclusions::of_scan(
    const std::string& scan) const {
  const auto it = by_scan_.find(scan);
  return it == by_scan_.end() ? nullptr : &it->second;
}

RouteSample sample_routes(const graph::ScanSet& scans, std::span<const std::string> scan_names,
                          std::size_t count, const RouteExclusions& exclusions,
                          const RouteSamplerOptions& options) {
  if (scan_names.empty()) throw Error("route sampler", "scan list", "empty: name at least one scan");
  const RouteBounds& b = options.bounds;
  if (b.min_edges < 1 || b.min_edges > b.max_edges)
    throw Error("route sampler", "bounds",
                fmt::format("need 1 <= min_edges <= max_edges, got {}..{}", b.min_edges, b.max_edges));
  if (!std::isfinite(b.min_length) || b.min_length < 0)
    throw Error("route sampler", "bounds",
                fmt::format("min_length must be a finite non-negative number, got {}", b.min_length));
  std::map<std::string, std::size_t> index_of;
  for (std::size_t i = 0; i < scans.size(); ++i) index_of[scans.scan_at(i).name()] = i;

  std::vector<std::size_t> index;
  std::vector<ScanCandidates> candidates;
  for (const std::string& name : scan_names) {
    const auto it = index_of.find(name);
    if (it == index_of.end()) throw Error(scans.directory().string(), "scan " + name, "unknown scan");
    if (std::find(index.begin(), index.end(), it->second) != index.end())
      throw Error("route sampler", "scan " + name, "listed twice");
    index.push_back(it->second);
    candidates.push_back(
        scan_candidates(scans.scan_at(it->second), scans.paths_at(it->second), b, exclusions.of_scan(name)));
  }
  RouteSample out;
  out.requested = count;
  std::vector<double> weight;
  std::vector<std::size_t> cap;
  for (const auto& c : candidates) {
    weight.push_back(c.weight);
    cap.push_back(c.pairs.size());
    out.available += c.pairs.size();
  }
  const std::vector<std::size_t> quota = allocate(std::min(count, out.available), weight, cap);

  std::mt19937_64 rng(options.seed);
  for (std::size_t k = 0; k < index.size(); ++k) {
    auto& pairs = candidates[k].pairs;
    const auto& scan = scans.scan_at(index[k]);
    const auto& sp = scans.paths_at(index[k]);
    const std::uint64_t n = scan.size();
    for (std::size_t j = 0; j < quota[k]; ++j) {  // partial Fisher-Yates: pairs[0..j] is the sample so far
      std::swap(pairs[j], pairs[j + uniform_below(rng, pairs.size() - j)]);
      const auto start = static_cast<VertexId>(pairs[j] / n), goal = static_cast<VertexId>(pairs[j] % n);
      SampledRoute r;
      r.scan = index[k];
      r.path = sp.path(start, goal);
      r.heading = static_cast<double>(uniform_below(rng, 6284)) / 1000.0;  // 0.000 .. 6.283 < 2pi
      r.distance = round_to(sp.distance(start, goal), 100.0);
      out.routes.push_back(std::move(r));
    }
  }
  return out;
}

std::string routes_json(const graph::ScanSet& scans, std::span<const SampledRoute> routes,
                        long long first_path_id) {
  detail::JsonWriter w;
  w.out().reserve(routes.size() * 300);
  w.raw("[");
  for (std::size_t i = 0; i < routes.size(); ++i) {
    const SampledRoute& r = routes[i];
    const auto& scan = scans.scan_at(r.scan);
    w.raw(i ? ",\n{" : "\n{").key("path_id").num(first_path_id + static_cast<long long>(i));
    w.raw(", ").key("scan").str(scan.name()).raw(", ").key("path").raw("[");
    for (std::size_t j = 0; j < r.path.size(); ++j) {
      if (j) w.raw(", ");
      w.str(scan.viewpoint_id(r.path[j]));
    }
    w.raw("], ").key("heading").num(r.heading).raw(", ").key("distance").num(r.distance);
    w.raw(", ").key("instructions").raw("[]}");
  }
  w.raw("\n]\n");
  return w.take();
}

RouteStats route_stats(std::span<const graph::PathRecord> routes) {
  RouteStats s;
  s.routes = routes.size();
  std::map<std::size_t, std::size_t> edges;
  std::vector<double> lengths;
  for (const graph::PathRecord& r : routes) {
    ++edges[r.path.size() - 1];
    if (r.distance) lengths.push_back(*r.distance);
  }
  s.edges.assign(edges.begin(), edges.end());
  s.with_distance = lengths.size();
  std::sort(lengths.begin(), lengths.end());
  for (int q = 0; q < 3 && !lengths.empty(); ++q) {
    const double pos = 0.25 * (q + 1) * static_cast<double>(lengths.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, lengths.size() - 1);
    s.quartiles[q] = lengths[lo] + (pos - static_cast<double>(lo)) * (lengths[hi] - lengths[lo]);
  }
  return s;
}

}  // namespace avln::planners
