// Internal: one single-source Dijkstra run over a scan's compressed adjacency, in networkx's order.
// Usage: Dijkstra dijkstra; dijkstra.run(scan, source, dist_row, next_row, pred_row);
//
// The order is networkx's `_dijkstra_multisource`: a heap of (distance, counter, vertex) entries, the
// counter rising with every push, so equal distances pop in push order; a vertex is pushed again on a
// strictly shorter distance only (its predecessor changes then and only then), and entries of a vertex
// already reached by a shorter path are skipped when they pop. Ties therefore resolve exactly as in
// the Python reference, and the distances are the same sums in the same order, bit for bit.
// The heap's buffer is reused from run to run: keep one Dijkstra per thread.
#pragma once

#include <avln/graph/scan.hpp>
#include <cstdint>
#include <vector>

namespace avln::graph {

class Dijkstra {
 public:
  // Fills the rows of `source`, n entries each: the distances always; the next hops (the second vertex
  // of each shortest path, the source itself for the source) and predecessors when `next` and `pred`
  // are not null. Unreached vertices get +infinity and kNoVertex.
  void run(const Scan& scan, VertexId source, double* dist, VertexId* next, VertexId* pred);

 private:
  // A heap entry as one 128-bit number: the distance's bits (ordered as the distances are, since they
  // are never negative), then the counter, then the vertex. Comparing two entries compares
  // (distance, counter), since counters are unique: one integer comparison, no branches.
  __extension__ typedef unsigned __int128 Entry;  // a GCC and Clang type: __extension__ for -Wpedantic
  static constexpr Entry kSentinel = ~Entry{0};
  static Entry entry(double dist, std::uint32_t counter, VertexId vertex);
  static double dist_of(Entry e);
  static VertexId vertex_of(Entry e) { return static_cast<VertexId>(e); }
  void push(Entry e);
  Entry pop();

  // A binary min-heap in heap_[0, size_); stale entries stay until popped. heap_[size_] is always a
  // sentinel larger than any entry, so that a parent's second child can be compared without a check.
  std::vector<Entry> heap_;
  std::size_t size_ = 0;
};

}  // namespace avln::graph
