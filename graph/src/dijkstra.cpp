#include "dijkstra.hpp"

#include <algorithm>
#include <avln/graph/shortest_paths.hpp>
#include <bit>

namespace avln::graph {

inline Dijkstra::Entry Dijkstra::entry(double dist, std::uint32_t counter, VertexId vertex) {
  return static_cast<Entry>(std::bit_cast<std::uint64_t>(dist)) << 64 | static_cast<Entry>(counter) << 32 |
         vertex;
}

inline double Dijkstra::dist_of(Entry e) {
  return std::bit_cast<double>(static_cast<std::uint64_t>(e >> 64));
}

inline void Dijkstra::push(Entry e) {
  std::size_t hole = size_++;
  heap_[size_] = kSentinel;
  while (hole > 0) {
    const std::size_t parent = (hole - 1) / 2;
    if (!(e < heap_[parent])) break;
    heap_[hole] = heap_[parent];
    hole = parent;
  }
  heap_[hole] = e;
}

inline Dijkstra::Entry Dijkstra::pop() {
  const Entry top = heap_[0];
  const Entry last = heap_[--size_];
  heap_[size_] = kSentinel;
  // Move the hole down along the smaller children to the bottom, then let the last entry rise into it.
  std::size_t hole = 0;
  for (std::size_t child = 1; child < size_; child = 2 * hole + 1) {
    child += heap_[child + 1] < heap_[child] ? 1 : 0;
    heap_[hole] = heap_[child];
    hole = child;
  }
  while (hole > 0) {
    const std::size_t parent = (hole - 1) / 2;
    if (!(last < heap_[parent])) break;
    heap_[hole] = heap_[parent];
    hole = parent;
  }
  heap_[hole] = last;
  return top;
}

void Dijkstra::run(const Scan& scan, VertexId source, double* dist, VertexId* next, VertexId* pred) {
  const std::size_t n = scan.size();
  const std::uint32_t* offsets = scan.offsets().data();
  const VertexId* adjacency = scan.adjacency().data();
  const double* lengths = scan.lengths().data();
  const bool trees = next != nullptr;
  std::fill(dist, dist + n, kInfinity);
  if (trees) {
    std::fill(next, next + n, kNoVertex);
    std::fill(pred, pred + n, kNoVertex);
  }
  if (offsets[source + 1] == offsets[source]) return;  // isolated or excluded: not a graph node
  // At most one push per improvement, that is per edge, plus the source's; one slot for the sentinel.
  if (heap_.size() < scan.adjacency().size() + 2) heap_.resize(scan.adjacency().size() + 2);
  std::uint32_t counter = 0;
  size_ = 0;
  dist[source] = 0;
  push(entry(0.0, counter++, source));
  while (size_ > 0) {
    const Entry top = pop();
    const VertexId u = vertex_of(top);
    const double du = dist_of(top);
    if (du != dist[u]) continue;  // u was pushed again with a shorter distance, and popped then
    if (trees) next[u] = u == source || pred[u] == source ? u : next[pred[u]];
    for (std::uint32_t e = offsets[u]; e < offsets[u + 1]; ++e) {
      const VertexId v = adjacency[e];
      const double candidate = du + lengths[e];
      if (candidate < dist[v]) {  // never true for a popped v: weights are non-negative
        dist[v] = candidate;
        if (trees) pred[v] = u;
        push(entry(candidate, counter++, v));
      }
    }
  }
}

}  // namespace avln::graph
