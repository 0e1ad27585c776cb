#include <fmt/format.h>

#include <algorithm>
#include <avln/graph/error.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <queue>

namespace avln::graph {
namespace {

// One Dijkstra run from `source` over the compressed adjacency, with an indexed 4-ary heap keyed by
// (distance, insertion counter). Like networkx, a vertex's predecessor changes only on a strictly
// shorter distance and equal distances pop in insertion order, so ties resolve as in the Python
// reference. networkx re-pushes a vertex on improvement with a fresh counter; decrease-key here
// refreshes the counter the same way.
struct DijkstraWorkspace {
  struct Key {
    double dist;
    std::uint32_t counter;
    bool operator<(const Key& o) const { return dist != o.dist ? dist < o.dist : counter < o.counter; }
  };
  std::vector<VertexId> heap;           // vertices
  std::vector<std::uint32_t> position;  // index of a vertex in `heap`, kAbsent if not queued
  std::vector<Key> key;
  static constexpr std::uint32_t kAbsent = std::numeric_limits<std::uint32_t>::max();
  static constexpr std::size_t kArity = 4;

  void place(std::size_t i, VertexId v) {
    heap[i] = v;
    position[v] = static_cast<std::uint32_t>(i);
  }
  void sift_up(std::size_t i) {
    const VertexId v = heap[i];
    while (i > 0) {
      const std::size_t parent = (i - 1) / kArity;
      if (!(key[v] < key[heap[parent]])) break;
      place(i, heap[parent]);
      i = parent;
    }
    place(i, v);
  }
  void sift_down(std::size_t i) {
    const VertexId v = heap[i];
    const std::size_t size = heap.size();
    while (true) {
      const std::size_t first = i * kArity + 1;
      if (first >= size) break;
      std::size_t best = first;
      const std::size_t last = std::min(first + kArity, size);
      for (std::size_t c = first + 1; c < last; ++c)
        if (key[heap[c]] < key[heap[best]]) best = c;
      if (!(key[heap[best]] < key[v])) break;
      place(i, heap[best]);
      i = best;
    }
    place(i, v);
  }
  VertexId pop() {
    const VertexId top = heap.front();
    position[top] = kAbsent;
    const VertexId last = heap.back();
    heap.pop_back();
    if (!heap.empty()) {
      heap[0] = last;
      sift_down(0);
    }
    return top;
  }

  // Fills the rows of `source`: distances always, next hops and predecessors when not null.
  void run(const Scan& scan, VertexId source, double* dist, VertexId* next, VertexId* pred) {
    const std::size_t n = scan.size();
    const auto offsets = scan.offsets();
    const auto adjacency = scan.adjacency();
    const auto lengths = scan.lengths();
    const bool trees = next != nullptr;
    std::fill(dist, dist + n, kInfinity);
    if (trees) {
      std::fill(next, next + n, kNoVertex);
      std::fill(pred, pred + n, kNoVertex);
    }
    position.assign(n, kAbsent);
    key.resize(n);
    heap.clear();
    if (offsets[source + 1] == offsets[source]) return;  // isolated or excluded: not a graph node
    std::uint32_t counter = 0;
    dist[source] = 0;
    if (trees) next[source] = source;
    key[source] = {0.0, counter++};
    heap.push_back(source);
    position[source] = 0;
    while (!heap.empty()) {
      const VertexId u = pop();
      const double du = dist[u];
      for (std::uint32_t e = offsets[u]; e < offsets[u + 1]; ++e) {
        const VertexId v = adjacency[e];
        const double candidate = du + lengths[e];
        if (candidate < dist[v]) {  // settled vertices can never improve (non-negative weights)
          dist[v] = candidate;
          if (trees) {
            pred[v] = u;
            next[v] = u == source ? v : next[u];  // next[u] is final once u is popped
          }
          key[v] = {candidate, counter++};
          if (position[v] == kAbsent) {
            heap.push_back(v);
            position[v] = static_cast<std::uint32_t>(heap.size() - 1);
          }
          sift_up(position[v]);
        }
      }
    }
  }
};

}  // namespace

ShortestPaths::ShortestPaths(const Scan& scan, Distances distances)
    : scan_(&scan),
      n_(scan.size()),
      dist_(new double[n_ * n_]),  // left untouched until a row is computed
      row_ready_(new std::atomic<bool>[n_]) {
  for (std::size_t s = 0; s < n_; ++s) row_ready_[s].store(false, std::memory_order_relaxed);
  if (distances == Distances::on_demand) return;
  DijkstraWorkspace workspace;
  for (std::size_t s = 0; s < n_; ++s) {
    workspace.run(scan, static_cast<VertexId>(s), &dist_[s * n_], nullptr, nullptr);
    row_ready_[s].store(true, std::memory_order_release);
  }
}

void ShortestPaths::compute_row(VertexId from) const {
  const std::lock_guard<std::mutex> lock(*row_mutex_);
  if (row_ready_[from].load(std::memory_order_acquire)) return;  // another thread was first
  thread_local DijkstraWorkspace workspace;
  workspace.run(*scan_, from, &dist_[static_cast<std::size_t>(from) * n_], nullptr, nullptr);
  row_ready_[from].store(true, std::memory_order_release);
}

const ShortestPaths::Trees& ShortestPaths::trees() const {
  std::call_once(trees_->built, [this] {
    Trees& t = *trees_;
    t.next.resize(n_ * n_);
    t.pred.resize(n_ * n_);
    std::vector<double> dist(n_);  // the same values as dist_'s row: the same runs in the same order
    DijkstraWorkspace workspace;
    for (std::size_t s = 0; s < n_; ++s)
      workspace.run(*scan_, static_cast<VertexId>(s), dist.data(), &t.next[s * n_], &t.pred[s * n_]);
  });
  return *trees_;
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
  const VertexId* pred = &trees().pred[static_cast<std::size_t>(from) * n_];
  for (VertexId v = to; v != from; v = pred[v]) out.push_back(v);
  out.push_back(from);
  std::reverse(out.begin(), out.end());
  return out;
}

VertexId ShortestPaths::next_hop(VertexId from, VertexId to) const {
  const std::size_t i = index(from, to);
  return trees().next[i];
}

VertexId ShortestPaths::predecessor(VertexId from, VertexId to) const {
  const std::size_t i = index(from, to);
  return trees().pred[i];
}

}  // namespace avln::graph
