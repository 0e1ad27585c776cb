// Internal: every source's distances of one scan, and networkx's shortest-path trees, by vectorized
// relaxation sweeps over blocks of sources; the same values, bit for bit, as Dijkstra from each source.
// Usage: all_pairs(scan, dist, next, pred);   // n x n rows, row s from source s; next, pred may be null
//
// Why sweeps give Dijkstra's bits: the distances Dijkstra computes from s (each the left-to-right sum,
// in double, of a shortest path's edge lengths) are the one solution of d(s) = 0 and
// d(v) = min over neighbours u of fl(d(u) + w(u, v)); a relaxation in any order that stops when nothing
// changes reaches that solution. The trees follow from the distances: networkx's predecessor of v is,
// among the neighbours u with fl(d(u) + w(u, v)) == d(v), the one its heap pops first, the one with the
// smallest d(u). Where two such neighbours have equal distances, or one has d(u) == d(v), the heap's
// push counter decides; those sources are run again by the Dijkstra kernel (dijkstra.hpp).
#pragma once

#include <avln/graph/scan.hpp>

namespace avln::graph {

// The vector kernels: the portable one (2 doubles per vector: SSE2 on x86-64) and, on x86-64
// processors that have it, AVX2 (4 doubles). Both give the same bits.
enum class AllPairsKernel { portable, avx2 };
bool all_pairs_kernel_available(AllPairsKernel kernel);
AllPairsKernel best_all_pairs_kernel();  // AVX2 where available

// Fills dist (n x n: row s holds the distances from s) and, when next and pred are not null, the next
// hops and predecessors of networkx's shortest-path trees, exactly as Dijkstra::run from every source.
// `kernel` must be available. Returns the number of sources that Dijkstra::run settled (ties).
std::size_t all_pairs(const Scan& scan, double* dist, VertexId* next, VertexId* pred,
                      AllPairsKernel kernel = best_all_pairs_kernel());

}  // namespace avln::graph
