#include <fmt/format.h>

#include <algorithm>
#include <avln/graph/error.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <queue>

namespace avln::graph {
namespace {

// One Dijkstra run from `source` over the compressed adjacency. Like networkx, the heap is ordered
// by (distance, insertion counter) and a vertex's predecessor changes only on a strictly shorter
// distance, so ties resolve the way the Python reference resolves them.
struct DijkstraWorkspace {
  struct Item {
    double dist;
    std::uint32_t counter;
    VertexId vertex;
    bool operator>(const Item& o) const { return dist != o.dist ? dist > o.dist : counter > o.counter; }
  };
  std::vector<Item> heap;
  std::vector<VertexId> order;
  std::vector<std::uint8_t> settled;

  void run(const Scan& scan, VertexId source, double* dist, VertexId* next, VertexId* pred) {
    const std::size_t n = scan.size();
    const auto offsets = scan.offsets();
    const auto adjacency = scan.adjacency();
    const auto lengths = scan.lengths();
    std::fill(dist, dist + n, kInfinity);
    std::fill(next, next + n, kNoVertex);
    std::fill(pred, pred + n, kNoVertex);
    settled.assign(n, 0);
    order.clear();
    heap.clear();
    if (offsets[source + 1] == offsets[source]) return;  // isolated or excluded: not a graph node
    std::uint32_t counter = 0;
    dist[source] = 0;
    heap.push_back({0.0, counter++, source});
    const auto cmp = std::greater<Item>();
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), cmp);
      const Item top = heap.back();
      heap.pop_back();
      if (settled[top.vertex]) continue;
      settled[top.vertex] = 1;
      order.push_back(top.vertex);
      for (std::uint32_t e = offsets[top.vertex]; e < offsets[top.vertex + 1]; ++e) {
        const VertexId v = adjacency[e];
        if (settled[v]) continue;
        const double candidate = top.dist + lengths[e];
        if (candidate < dist[v]) {
          dist[v] = candidate;
          pred[v] = top.vertex;
          heap.push_back({candidate, counter++, v});
          std::push_heap(heap.begin(), heap.end(), cmp);
        }
      }
    }
    next[source] = source;
    for (VertexId v : order) {
      if (v == source) continue;
      next[v] = pred[v] == source ? v : next[pred[v]];
    }
  }
};

}  // namespace

ShortestPaths::ShortestPaths(const Scan& scan) : scan_(&scan), n_(scan.size()) {
  dist_.resize(n_ * n_);
  next_.resize(n_ * n_);
  pred_.resize(n_ * n_);
  DijkstraWorkspace workspace;
  for (std::size_t s = 0; s < n_; ++s)
    workspace.run(scan, static_cast<VertexId>(s), &dist_[s * n_], &next_[s * n_], &pred_[s * n_]);
}

std::size_t ShortestPaths::index(VertexId from, VertexId to) const {
  if (from >= n_ || to >= n_)
    throw Error(scan_->name(), fmt::format("vertex pair ({}, {})", from, to), "vertex index out of range");
  return static_cast<std::size_t>(from) * n_ + to;
}

std::vector<VertexId> ShortestPaths::path(VertexId from, VertexId to) const {
  if (from == to && from < n_) return {from};
  if (next_hop(from, to) == kNoVertex)
    throw Error(scan_->name(),
                fmt::format("viewpoints {} -> {}", scan_->viewpoint_id(from), scan_->viewpoint_id(to)),
                "no path (isolated viewpoint or different component)");
  // Walk the shortest-path tree rooted at `from` (as networkx's paths[from][to]).
  std::vector<VertexId> out;
  const VertexId* pred = &pred_[static_cast<std::size_t>(from) * n_];
  for (VertexId v = to; v != from; v = pred[v]) out.push_back(v);
  out.push_back(from);
  std::reverse(out.begin(), out.end());
  return out;
}

VertexId ShortestPaths::next_hop(VertexId from, VertexId to) const { return next_[index(from, to)]; }

}  // namespace avln::graph
