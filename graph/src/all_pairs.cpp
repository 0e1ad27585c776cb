#include "all_pairs.hpp"

#include <algorithm>
#include <avln/graph/shortest_paths.hpp>
#include <cstdint>
#include <span>
#include <vector>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "dijkstra.hpp"

namespace avln::graph {
namespace {

constexpr std::size_t kBlock = 16;  // sources per block

// The scan's adjacency, and the order the sweeps visit its nodes in: breadth-first, component after
// component, so that a sweep walks the building outwards.
struct SweepGraph {
  std::size_t n;
  std::span<const std::uint32_t> offsets;
  std::span<const VertexId> adjacency;
  std::span<const double> lengths;
  std::vector<VertexId> order;

  explicit SweepGraph(const Scan& scan)
      : n(scan.size()), offsets(scan.offsets()), adjacency(scan.adjacency()), lengths(scan.lengths()) {
    std::vector<std::uint8_t> seen(n, 0);
    for (VertexId root = 0; root < n; ++root) {
      if (!scan.is_node(root) || seen[root]) continue;
      seen[root] = 1;
      order.push_back(root);
      for (std::size_t head = order.size() - 1; head < order.size(); ++head)
        for (const VertexId v : scan.neighbors(order[head]))
          if (!seen[v]) {
            seen[v] = 1;
            order.push_back(v);
          }
    }
  }
};

// The kernel once per instruction set: 2 doubles per vector (SSE2, the x86-64 baseline, or any other
// target's 128-bit vectors), and 4 (AVX2) where the processor has it.
namespace portable {
constexpr std::size_t kLanes = 2;
#define AVLN_KERNEL_TARGET
#include "all_pairs_kernel.inc"
#undef AVLN_KERNEL_TARGET
}  // namespace portable
#if defined(__x86_64__)
namespace avx2 {
constexpr std::size_t kLanes = 4;
#define AVLN_KERNEL_TARGET __attribute__((target("avx2")))
#include "all_pairs_kernel.inc"
#undef AVLN_KERNEL_TARGET
}  // namespace avx2
#endif

struct Kernel {
  void (*solve)(const SweepGraph&, const VertexId*, double*, std::uint8_t*);
  std::uint32_t (*predecessors)(const SweepGraph&, const double*, VertexId*);
};

Kernel kernel(AllPairsKernel which) {
#if defined(__x86_64__)
  if (which == AllPairsKernel::avx2) return {avx2::solve, avx2::predecessors};
#endif
  (void)which;
  return {portable::solve, portable::predecessors};
}

// The row of next hops of `source` (n entries), from its predecessors: the vertex after the source on
// the tree's path to v, kNoVertex where v is unreached. A vertex whose predecessor's next hop is known
// takes it (or itself, as a child of the source); the others, few where `nodes` visits predecessors
// first, walk towards the source up to a known one, and the walk is unwound. `walk` has room for n
// vertices.
void next_hops(VertexId source, const VertexId* pred, std::span<const VertexId> nodes, std::size_t n,
               VertexId* next, VertexId* walk) {
  std::fill(next, next + n, kNoVertex);
  next[source] = source;
  for (const VertexId v : nodes) {
    const VertexId p = pred[v];
    if (p == kNoVertex) continue;  // the source, or unreached
    if (next[p] != kNoVertex) {
      next[v] = p == source ? v : next[p];
      continue;
    }
    std::size_t length = 0;
    VertexId x = v;
    for (; next[x] == kNoVertex; x = pred[x]) walk[length++] = x;
    VertexId hop = next[x];
    while (length > 0) {
      const VertexId y = walk[--length];
      hop = pred[y] == source ? y : hop;
      next[y] = hop;
    }
  }
}

}  // namespace

bool all_pairs_kernel_available(AllPairsKernel which) {
#if defined(__x86_64__)
  if (which == AllPairsKernel::avx2) return __builtin_cpu_supports("avx2");
#endif
  return which == AllPairsKernel::portable;
}

AllPairsKernel best_all_pairs_kernel() {
  static const AllPairsKernel best =
      all_pairs_kernel_available(AllPairsKernel::avx2) ? AllPairsKernel::avx2 : AllPairsKernel::portable;
  return best;
}

std::size_t all_pairs(const Scan& scan, double* dist, VertexId* next, VertexId* pred, AllPairsKernel which) {
  const std::size_t n = scan.size();
  const bool trees = next != nullptr;
  const SweepGraph graph(scan);
  // The rows of vertices without an edge, which no block writes, are unreached everywhere (and their
  // columns in the other rows, which the blocks write as such). Every other entry is written once.
  for (VertexId s = 0; s < n; ++s) {
    if (scan.is_node(s)) continue;
    std::fill(dist + s * n, dist + (s + 1) * n, kInfinity);
    if (!trees) continue;
    std::fill(next + s * n, next + (s + 1) * n, kNoVertex);
    std::fill(pred + s * n, pred + (s + 1) * n, kNoVertex);
  }
  if (graph.order.empty()) return 0;
  const Kernel run = kernel(which);
  std::vector<double> block(n * kBlock);
  std::vector<VertexId> block_pred(trees ? n * kBlock : 0);
  std::vector<std::uint8_t> dirty(n, 0);
  std::vector<VertexId> walk(n);
  Dijkstra dijkstra;
  std::size_t dijkstra_runs = 0;
  for (std::size_t first = 0; first < graph.order.size(); first += kBlock) {
    const std::size_t count = std::min(kBlock, graph.order.size() - first);
    VertexId sources[kBlock];
    for (std::size_t b = 0; b < kBlock; ++b) sources[b] = graph.order[first + std::min(b, count - 1)];
    run.solve(graph, sources, block.data(), dirty.data());
    const std::uint32_t ambiguous = trees ? run.predecessors(graph, block.data(), block_pred.data()) : 0;
    for (VertexId v = 0; v < n; ++v)
      for (std::size_t b = 0; b < count; ++b) dist[sources[b] * n + v] = block[v * kBlock + b];
    if (!trees) continue;
    for (VertexId v = 0; v < n; ++v)
      for (std::size_t b = 0; b < count; ++b) {
        pred[sources[b] * n + v] = block_pred[v * kBlock + b];
      }
    for (std::size_t b = 0; b < count; ++b) {
      const std::size_t row = sources[b] * n;
      if (ambiguous >> b & 1) {  // the heap's order decides a predecessor: Dijkstra's own run
        dijkstra.run(scan, sources[b], &dist[row], &next[row], &pred[row]);
        ++dijkstra_runs;
      } else {
        next_hops(sources[b], &pred[row], graph.order, n, &next[row], walk.data());
      }
    }
  }
  return dijkstra_runs;
}

}  // namespace avln::graph
