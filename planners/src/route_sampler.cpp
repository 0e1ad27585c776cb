#include <fmt/format.h>

#include <algorithm>
#include <avln/detail/json.hpp>
#include <avln/graph/quantile.hpp>
#include <avln/graph/seeded_random.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/route_distribution.hpp>
#include <avln/planners/route_sampler.hpp>
#include <cmath>
#include <map>
#include <numeric>

namespace avln::planners {

using graph::VertexId;

namespace {

std::string route_key(const std::string& scan, const std::string& start, const std::string& goal) {
  return scan + '\n' + start + '\n' + goal;
}

double round_to(double v, double scale) { return std::round(v * scale) / scale; }

// Candidate routes of one scan as packed start * n + goal, and how many pass the filters before exclusions.
// With a match distribution, cells[i] is the (edges, length bin) cell of pairs[i]:
// (edges - min_edges) * kLengthBins + bin.
struct ScanCandidates {
  std::vector<std::uint64_t> pairs;
  std::vector<std::size_t> cells;
  std::size_t valid = 0;
  double weight = 0;
};

ScanCandidates scan_candidates(const graph::Scan& scan, const graph::ShortestPaths& sp,
                               const RouteBounds& bounds,
                               const std::vector<std::pair<std::string, std::string>>* excluded_ids,
                               const RouteDistribution* match) {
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
      if (g == s || !bounds.accepts_length(dist[g])) continue;
      // Edge count of path(s, g): depth in the shortest-path tree rooted at s.
      for (VertexId v = g; depth[v] == kUnset; v = sp.predecessor(s, v)) chain.push_back(v);
      for (auto it = chain.rbegin(); it != chain.rend(); ++it) depth[*it] = depth[sp.predecessor(s, *it)] + 1;
      chain.clear();
      if (!bounds.accepts_edges(depth[g])) continue;
      ++out.valid;
      const std::uint64_t key = std::uint64_t{s} * n + g;
      if (excluded.contains(key)) continue;
      out.pairs.push_back(key);
      if (match != nullptr)
        out.cells.push_back((depth[g] - bounds.min_edges) * RouteDistribution::kLengthBins +
                            match->length_bin(round_to(dist[g], 100.0)));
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

// Uniform double in [0, 1) from the top 53 bits.
double uniform_unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1p-53; }

// Uniform sample of `quota` pairs without replacement (partial Fisher-Yates, reorders `pairs`), handing
// each to `emit` as it is drawn.
template <class Emit>
void uniform_sample(std::vector<std::uint64_t>& pairs, std::size_t quota, std::mt19937_64& rng, Emit&& emit) {
  for (std::size_t j = 0; j < quota; ++j) {
    std::swap(pairs[j], pairs[j + graph::uniform_below(rng, pairs.size() - j)]);
    emit(pairs[j]);
  }
}

// Successive weighted sampling without replacement: each draw picks a cell with probability
// weight x remaining candidates in it, weight = target share / the scan's candidate share of the cell,
// then a uniform remaining candidate of that cell. When only zero-weight cells remain, they count
// their remaining candidates. Hands each pair to `emit` as it is drawn.
template <class Emit>
void matched_sample(const ScanCandidates& c, std::size_t quota, const RouteDistribution& match,
                    const RouteBounds& bounds, std::mt19937_64& rng, Emit&& emit) {
  const std::size_t bins = RouteDistribution::kLengthBins;
  const std::size_t num_cells = c.cells.empty() ? 0 : *std::max_element(c.cells.begin(), c.cells.end()) + 1;
  std::vector<std::vector<std::uint64_t>> bucket(num_cells);
  for (std::size_t i = 0; i < c.pairs.size(); ++i) bucket[c.cells[i]].push_back(c.pairs[i]);
  std::vector<double> weight(num_cells, 0.0);
  for (std::size_t k = 0; k < num_cells; ++k)
    if (!bucket[k].empty())
      weight[k] = match.share(bounds.min_edges + k / bins, k % bins) * static_cast<double>(c.pairs.size()) /
                  static_cast<double>(bucket[k].size());
  std::vector<std::size_t> taken(num_cells, 0);
  std::vector<double> mass(num_cells);
  for (std::size_t drawn = 0; drawn < quota; ++drawn) {
    double sum = 0;
    for (std::size_t k = 0; k < num_cells; ++k)
      sum += mass[k] = weight[k] * static_cast<double>(bucket[k].size() - taken[k]);
    if (sum == 0)
      for (std::size_t k = 0; k < num_cells; ++k)
        sum += mass[k] = static_cast<double>(bucket[k].size() - taken[k]);
    const double u = uniform_unit(rng) * sum;
    std::size_t k = num_cells;  // the cell whose mass interval holds u; the last non-empty on rounding
    double acc = 0;
    for (std::size_t j = 0; j < num_cells && (k == num_cells || acc <= u); ++j)
      if (mass[j] > 0) {
        k = j;
        acc += mass[j];
      }
    auto& b = bucket[k];
    std::swap(b[taken[k]], b[taken[k] + graph::uniform_below(rng, b.size() - taken[k])]);
    emit(b[taken[k]++]);
  }
}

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
  if (const auto problem = b.problem()) throw Error("route sampler", "bounds", *problem);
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
    candidates.push_back(scan_candidates(scans.scan_at(it->second), scans.paths_at(it->second), b,
                                         exclusions.of_scan(name),
                                         options.match ? &*options.match : nullptr));
    if (options.on_progress) options.on_progress(index.size(), 2 * scan_names.size());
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
    const auto& sp = scans.paths_at(index[k]);
    const std::uint64_t n = scans.scan_at(index[k]).size();
    const auto emit = [&](std::uint64_t pair) {
      const auto start = static_cast<VertexId>(pair / n), goal = static_cast<VertexId>(pair % n);
      SampledRoute r;
      r.scan = index[k];
      r.path = sp.path(start, goal);
      r.heading = static_cast<double>(graph::uniform_below(rng, 6284)) / 1000.0;  // 0.000 .. 6.283 < 2pi
      r.distance = round_to(sp.distance(start, goal), 100.0);
      out.routes.push_back(std::move(r));
    };
    if (options.match)
      matched_sample(candidates[k], quota[k], *options.match, b, rng, emit);
    else
      uniform_sample(candidates[k].pairs, quota[k], rng, emit);
    if (options.on_progress) options.on_progress(index.size() + k + 1, 2 * index.size());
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
  for (int q = 0; q < 3 && !lengths.empty(); ++q)
    s.quartiles[q] = graph::linear_quantile(lengths, 0.25 * (q + 1));
  return s;
}

}  // namespace avln::planners
