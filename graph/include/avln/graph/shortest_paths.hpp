// All-pairs shortest distances and next hops of one scan, exactly as networkx's Dijkstra computes them.
// Usage: avln::graph::ShortestPaths sp(scan); double d = sp.distance(u, goal); auto p = sp.path(u, goal);
//
// The single source of truth for the teacher and the evaluator. Distances are source-rooted
// (d(u, v) is the sum of the path's edge lengths added up from u, as networkx's run from u adds them),
// so they agree with the Python values to the last bit; next hops and predecessors follow networkx's
// tie order. Unreachable pairs, and any pair involving an isolated viewpoint, have distance +infinity
// and next hop kNoVertex.
// Cost: `Distances::all` (the default) computes every row in the constructor, with vectorized
// relaxation sweeps over blocks of 16 sources (the same bits as a Dijkstra run per source; see
// docs/conventions.md); the shortest-path trees behind next_hop, predecessor and path are computed on
// the first call of one of them, or with the distances in the constructor under
// `Distances::all_and_trees`. Consumers such as the evaluator, which read the rows of a few sources
// only, construct with `Distances::on_demand`: a row is then one Dijkstra run, on its first read.
// Lifetime: keeps a pointer to the scan, which must outlive it (constructing from a temporary does not
// compile). Immutable once built: its const members may be called from any number of threads.
#pragma once

#include <atomic>
#include <avln/graph/scan.hpp>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

namespace avln::graph {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// When ShortestPaths computes its rows of distances: all in the constructor, or each on first use; or
// all in the constructor together with the shortest-path trees (for consumers of next hops and paths,
// which would otherwise pay a second all-pairs run on their first call).
enum class Distances { all, on_demand, all_and_trees };

class ShortestPaths {
 public:
  explicit ShortestPaths(const Scan& scan, Distances distances = Distances::all);
  explicit ShortestPaths(const Scan&& scan, Distances = Distances::all) = delete;  // would dangle

  std::size_t size() const noexcept { return n_; }
  double distance(VertexId from, VertexId to) const {
    const std::size_t i = index(from, to);
    return row(from)[i - static_cast<std::size_t>(from) * n_];
  }
  // Second vertex of the shortest path from -> to; `to` itself when from == to; kNoVertex if unreachable.
  VertexId next_hop(VertexId from, VertexId to) const;
  // Vertex before `to` on path(from, to); kNoVertex when from == to or unreachable.
  VertexId predecessor(VertexId from, VertexId to) const;
  // The shortest path, both ends included ([from] when from == to). Throws graph::Error if unreachable.
  std::vector<VertexId> path(VertexId from, VertexId to) const;
  // Row of distances from one source (n entries).
  const double* distances_from(VertexId from) const {
    index(from, 0);
    return row(from);
  }

 private:
  // The shortest-path trees rooted at every source, n x n like the distances.
  struct Trees {
    std::once_flag built;
    std::unique_ptr<VertexId[]> next;  // first hop of the tree rooted at the source
    std::unique_ptr<VertexId[]> pred;  // predecessor in the tree rooted at the source
  };
  std::size_t index(VertexId from, VertexId to) const;
  // The distance row of an in-range source, computed on its first use (thread-safe).
  const double* row(VertexId from) const {
    if (!row_ready_[from].load(std::memory_order_acquire)) compute_row(from);
    return &dist_[static_cast<std::size_t>(from) * n_];
  }
  void compute_row(VertexId from) const;
  const Trees& trees() const;  // builds them on the first call (thread-safe)
  // Runs every source into the trees, and into the distance table too when `fill_distances`.
  void build_trees(bool fill_distances) const;

  const Scan* scan_;
  std::size_t n_;
  std::unique_ptr<double[]> dist_;                  // n x n, a row filled when row_ready_ says so
  std::unique_ptr<std::atomic<bool>[]> row_ready_;  // per source
  std::unique_ptr<std::mutex> row_mutex_ = std::make_unique<std::mutex>();
  std::unique_ptr<Trees> trees_ = std::make_unique<Trees>();  // a pointer, so that moves stay possible
};

// The length of a walk as the evaluator charges it (TL): the distances of consecutive entries summed,
// that is the edge lengths where they are neighbours, the geodesic distance for a jump, 0 for a repeat.
inline double geodesic_length(const ShortestPaths& paths, std::span<const VertexId> walk) {
  double total = 0;
  for (std::size_t i = 1; i < walk.size(); ++i)
    if (walk[i] != walk[i - 1]) total += paths.distance(walk[i - 1], walk[i]);
  return total;
}

}  // namespace avln::graph
