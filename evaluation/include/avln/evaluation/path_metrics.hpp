// Path-fidelity metrics on graph distances: DTW, nDTW, SDTW (Ilharco et al. 2019) and CLS (Jain et al.
// 2019), as google-research `r4r/dtw.py` and `r4r/cls.py` define them (r2r-conventions section 4.5).
// Usage: double n = avln::evaluation::ndtw(paths, reference, remove_repeats(query));
//
// `reference` R and `query` Q are vertex sequences of one scan; d is the source-rooted shortest-path
// distance of graph::ShortestPaths, d_th the distance threshold (3 m for R2R).
#pragma once

#include <avln/graph/shortest_paths.hpp>
#include <span>
#include <vector>

namespace avln::evaluation {

// Q with consecutive duplicates removed (heading-only trajectory entries dropped).
std::vector<graph::VertexId> remove_repeats(std::span<const graph::VertexId> query);

// DTW(R, Q): M[0][0] = 0, M[i][0] = M[0][j] = inf, M[i][j] = d(q_i, r_j) + min(M[i-1][j], M[i][j-1],
// M[i-1][j-1]).
double dtw(const graph::ShortestPaths& paths, std::span<const graph::VertexId> reference,
           std::span<const graph::VertexId> query);
// exp(-DTW(R, Q) / (|R| * d_th)).
double ndtw(const graph::ShortestPaths& paths, std::span<const graph::VertexId> reference,
            std::span<const graph::VertexId> query, double threshold = 3.0);
// nDTW * [d(q_last, r_last) <= d_th].
double sdtw(const graph::ShortestPaths& paths, std::span<const graph::VertexId> reference,
            std::span<const graph::VertexId> query, double threshold = 3.0);

// Sum of d(p_k-1, p_k) along a sequence (its edge lengths when consecutive vertices are neighbours).
double path_length(const graph::ShortestPaths& paths, std::span<const graph::VertexId> path);

// CLS = PC * LS with PC = mean over r in R of exp(-min over q in Q of d(r, q) / d_th), EPL = PC * PL(R),
// LS = EPL / (EPL + |EPL - PL(Q)|). When EPL and PL(Q) are both 0 (one-node reference, agent never
// moves) LS is taken as 1; GR's code would divide 0 by 0 there.
double cls(const graph::ShortestPaths& paths, std::span<const graph::VertexId> reference,
           std::span<const graph::VertexId> query, double threshold = 3.0);

}  // namespace avln::evaluation
