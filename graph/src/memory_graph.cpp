#include <fmt/format.h>

#include <algorithm>
#include <avln/graph/error.hpp>
#include <avln/graph/memory_graph.hpp>
#include <limits>

namespace avln::graph {
namespace {

constexpr std::size_t kNoSlot = std::numeric_limits<std::size_t>::max();

struct HeapItem {
  double dist;
  std::uint32_t counter;
  VertexId vertex;
  bool operator>(const HeapItem& o) const { return dist != o.dist ? dist > o.dist : counter > o.counter; }
};

}  // namespace

MemoryGraph::MemoryGraph(const Scan& scan)
    : scan_(&scan), state_(scan.size(), kUnknown), half_edge_(scan.adjacency().size(), 0) {}

void MemoryGraph::reset() {
  std::fill(state_.begin(), state_.end(), kUnknown);
  std::fill(half_edge_.begin(), half_edge_.end(), 0);
  order_.clear();
  edges_.clear();
  num_visited_ = 0;
}

std::size_t MemoryGraph::slot(VertexId u, VertexId v) const {
  const auto nbrs = scan_->neighbors(u);
  const auto it = std::lower_bound(nbrs.begin(), nbrs.end(), v);
  if (it == nbrs.end() || *it != v) return kNoSlot;
  return scan_->offsets()[u] + static_cast<std::size_t>(it - nbrs.begin());
}

void MemoryGraph::make_known(VertexId v, std::uint8_t state) {
  if (state_[v] == kUnknown) order_.push_back(v);
  if (state == kVisited && state_[v] != kVisited) ++num_visited_;
  state_[v] = std::max(state_[v], state);
}

void MemoryGraph::mark_visited(VertexId v) {
  if (v >= state_.size())
    throw Error(scan_->name(), fmt::format("vertex {}", v), "viewpoint index out of range");
  if (!scan_->included(v))
    throw Error(scan_->name(), "viewpoint " + scan_->viewpoint_id(v),
                "excluded viewpoint cannot be observed");
  make_known(v, kVisited);
}

void MemoryGraph::add_edge(VertexId u, std::size_t slot_uv) {
  if (half_edge_[slot_uv]) return;
  const VertexId v = scan_->adjacency()[slot_uv];
  half_edge_[slot_uv] = 1;
  half_edge_[slot(v, u)] = 1;
  make_known(v, kGhost);
  edges_.push_back({u, v, scan_->lengths()[slot_uv]});
}

void MemoryGraph::observe(VertexId v) {
  mark_visited(v);
  for (std::size_t s = scan_->offsets()[v]; s < scan_->offsets()[v + 1]; ++s) add_edge(v, s);
}

void MemoryGraph::observe(VertexId v, std::span<const VertexId> seen) {
  mark_visited(v);
  for (VertexId c : seen) {
    const std::size_t s = c < state_.size() ? slot(v, c) : kNoSlot;
    if (s == kNoSlot)
      throw Error(scan_->name(), "viewpoint " + scan_->viewpoint_id(v),
                  fmt::format("observed neighbour {} is not a navigation-graph neighbour",
                              c < state_.size() ? scan_->viewpoint_id(c) : fmt::format("index {}", c)));
    add_edge(v, s);
  }
}

bool MemoryGraph::has_edge(VertexId u, VertexId v) const {
  if (u >= state_.size() || v >= state_.size()) return false;
  const std::size_t s = slot(u, v);
  return s != kNoSlot && half_edge_[s] != 0;
}

std::optional<std::vector<VertexId>> MemoryGraph::find_path(VertexId from, VertexId to,
                                                            PathOptions options) const {
  if (!known(from) || !known(to)) return std::nullopt;
  if (from == to) return std::vector<VertexId>{from};

  // Memory adjacency in edge-insertion order, over the scan's vertex ids (compressed rows).
  const std::size_t n = state_.size();
  std::vector<std::uint32_t> start(n + 1, 0);
  for (const Edge& e : edges_) {
    ++start[e.a + 1];
    ++start[e.b + 1];
  }
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  std::vector<std::uint32_t> adj_edge(2 * edges_.size());
  for (std::uint32_t i = 0; i < edges_.size(); ++i) {
    adj_edge[fill[edges_[i].a]++] = i;
    adj_edge[fill[edges_[i].b]++] = i;
  }

  std::vector<double> seen(n, std::numeric_limits<double>::infinity());
  std::vector<VertexId> pred(n, kNoVertex);
  std::vector<std::uint8_t> settled(n, 0);
  std::vector<HeapItem> heap;
  const auto cmp = std::greater<HeapItem>();
  std::uint32_t counter = 0;
  seen[from] = 0;
  heap.push_back({0.0, counter++, from});
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), cmp);
    const HeapItem top = heap.back();
    heap.pop_back();
    if (settled[top.vertex]) continue;
    settled[top.vertex] = 1;
    if (top.vertex == to) break;
    if (!options.through_ghosts && top.vertex != from && ghost(top.vertex)) continue;
    for (std::uint32_t k = start[top.vertex]; k < start[top.vertex + 1]; ++k) {
      const Edge& e = edges_[adj_edge[k]];
      const VertexId u = e.a == top.vertex ? e.b : e.a;
      if (settled[u]) continue;
      const double cost = options.weight == Weight::hops ? 1.0 : e.length;
      const double candidate = top.dist + cost;
      if (candidate < seen[u]) {
        seen[u] = candidate;
        pred[u] = top.vertex;
        heap.push_back({candidate, counter++, u});
        std::push_heap(heap.begin(), heap.end(), cmp);
      }
    }
  }
  if (!settled[to]) return std::nullopt;
  std::vector<VertexId> path;
  for (VertexId v = to; v != from; v = pred[v]) path.push_back(v);
  path.push_back(from);
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<VertexId> MemoryGraph::shortest_path(VertexId from, VertexId to, PathOptions options) const {
  auto name = [&](VertexId v) {
    return v < state_.size() ? scan_->viewpoint_id(v) : fmt::format("index {}", v);
  };
  if (!known(from)) throw Error(scan_->name(), "viewpoint " + name(from), "not in the memory graph");
  if (!known(to)) throw Error(scan_->name(), "viewpoint " + name(to), "not in the memory graph");
  auto path = find_path(from, to, options);
  if (!path)
    throw Error(scan_->name(), "viewpoint " + name(to),
                fmt::format("not reachable from {} in the memory graph{}", name(from),
                            options.through_ghosts ? "" : " without passing through ghost viewpoints"));
  return *std::move(path);
}

double MemoryGraph::path_length(std::span<const VertexId> path) const {
  double total = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (!has_edge(path[i - 1], path[i]))
      throw Error(scan_->name(), fmt::format("path entry {}", i),
                  "consecutive viewpoints are not a memory-graph edge");
    total += scan_->edge_length(path[i - 1], path[i]);
  }
  return total;
}

}  // namespace avln::graph
