#include <fmt/format.h>

#include <algorithm>
#include <avln/graph/error.hpp>
#include <avln/graph/shortest_paths.hpp>

#include "all_pairs.hpp"
#include "dijkstra.hpp"

namespace avln::graph {

ShortestPaths::ShortestPaths(const Scan& scan, Distances distances)
    : scan_(&scan),
      n_(scan.size()),
      dist_(new double[n_ * n_]),  // left untouched until a row is computed
      row_ready_(new std::atomic<bool>[n_]) {
  for (std::size_t s = 0; s < n_; ++s) row_ready_[s].store(false, std::memory_order_relaxed);
  if (distances == Distances::on_demand) return;
  if (distances == Distances::all_and_trees) {
    std::call_once(trees_->built, [this] { build_trees(true); });
    return;
  }
  all_pairs(scan, dist_.get(), nullptr, nullptr);
  for (std::size_t s = 0; s < n_; ++s) row_ready_[s].store(true, std::memory_order_release);
}

void ShortestPaths::compute_row(VertexId from) const {
  const std::lock_guard<std::mutex> lock(*row_mutex_);
  if (row_ready_[from].load(std::memory_order_acquire)) return;  // another thread was first
  thread_local Dijkstra dijkstra;
  dijkstra.run(*scan_, from, &dist_[static_cast<std::size_t>(from) * n_], nullptr, nullptr);
  row_ready_[from].store(true, std::memory_order_release);
}

void ShortestPaths::build_trees(bool fill_distances) const {
  Trees& t = *trees_;
  t.next.reset(new VertexId[n_ * n_]);  // every entry is written by all_pairs
  t.pred.reset(new VertexId[n_ * n_]);
  // Without fill_distances the rows already computed stay as they are: the same values (all_pairs.hpp).
  std::vector<double> scratch(fill_distances ? 0 : n_ * n_);
  all_pairs(*scan_, fill_distances ? dist_.get() : scratch.data(), t.next.get(), t.pred.get());
  if (fill_distances)
    for (std::size_t s = 0; s < n_; ++s) row_ready_[s].store(true, std::memory_order_release);
}

const ShortestPaths::Trees& ShortestPaths::trees() const {
  std::call_once(trees_->built, [this] { build_trees(false); });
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
