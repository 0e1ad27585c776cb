// Path-fidelity metrics on graph distances: DTW, nDTW, SDTW (Ilharco et al. 2019) and CLS (Jain et al.
// 2019), as google-research `r4r/dtw.py` and `r4r/cls.py` define them (docs/conventions.md section 4.5).
// Usage: auto q = avln::graph::without_consecutive_repeats(query);  // turns in place removed
//        double n = avln::evaluation::ndtw(paths, reference, q);
//
// `reference` R and `query` Q are vertex sequences of one scan; d is the source-rooted shortest-path
// distance of graph::ShortestPaths, d_th the distance threshold (3 m for R2R). Path lengths PL are
// graph::geodesic_length. Plain functions of their arguments: safe to call from several threads.
#pragma once

#include <avln/graph/data/trajectory.hpp>
#include <avln/graph/shortest_paths.hpp>
#include <span>
#include <vector>

namespace avln::evaluation {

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
// SDTW's success weighting on its own: `ndtw` when the navigation error d(q_last, r_last) is within
// `success_distance`, else 0 (what sdtw() and the Evaluator both apply).
double success_weighted_ndtw(double ndtw, double navigation_error, double success_distance);

// CLS = PC * LS with PC = mean over r in R of exp(-min over q in Q of d(r, q) / d_th), EPL = PC * PL(R),
// LS = EPL / (EPL + |EPL - PL(Q)|). When EPL and PL(Q) are both 0 (one-node reference, agent never
// moves) LS is taken as 1; GR's code would divide 0 by 0 there.
double cls(const graph::ShortestPaths& paths, std::span<const graph::VertexId> reference,
           std::span<const graph::VertexId> query, double threshold = 3.0);

}  // namespace avln::evaluation
