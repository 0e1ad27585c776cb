// The vector kernel of all_pairs.cpp for one block of kBlock sources, included there once per
// instruction set: inside a namespace that defines kLanes (doubles per vector) and AVLN_KERNEL_TARGET
// (the function attribute that selects the instruction set), so that every function below is compiled
// for it. It includes no header (all_pairs.cpp does), and has no state of its own.
//
// A block's distances are `dist[v * kBlock + b]`: lane b holds the distance from the block's source b
// to vertex v, so that one vertex's lanes are kVectors whole vectors.

constexpr std::size_t kVectors = kBlock / kLanes;
typedef double Lanes __attribute__((vector_size(kLanes * sizeof(double)), aligned(sizeof(double))));
typedef std::int64_t Mask __attribute__((vector_size(kLanes * sizeof(double)), aligned(sizeof(double))));

// Whether any lane of m is true: one sign-bit extraction on x86-64, a loop over the lanes elsewhere.
// (A template, so that only the branch of this instance's vector size is compiled.)
template <class M>
AVLN_KERNEL_TARGET inline bool any(M m) {
#if defined(__x86_64__)
  if constexpr (sizeof(M) == 32) {
    return _mm256_movemask_pd(reinterpret_cast<__m256d>(m)) != 0;
  } else if constexpr (sizeof(M) == 16) {
    return _mm_movemask_pd(reinterpret_cast<__m128d>(m)) != 0;
  }
#endif
  std::int64_t bits = 0;
  for (std::size_t l = 0; l < sizeof(M) / sizeof(std::int64_t); ++l) bits |= m[l];
  return bits != 0;
}

AVLN_KERNEL_TARGET inline Lanes* lanes(double* dist, VertexId v) {
  return reinterpret_cast<Lanes*>(dist + std::size_t{v} * kBlock);
}
AVLN_KERNEL_TARGET inline const Lanes* lanes(const double* dist, VertexId v) {
  return reinterpret_cast<const Lanes*>(dist + std::size_t{v} * kBlock);
}

// dist(v) = min(dist(v), min over neighbours u of dist(u) + w(u, v)), lane by lane; when a lane
// changed, v's neighbours are left dirty. Returns whether one did.
AVLN_KERNEL_TARGET inline bool relax(const SweepGraph& g, VertexId v, double* dist, std::uint8_t* dirty) {
  dirty[v] = 0;
  Lanes* own = lanes(dist, v);
  Lanes acc[kVectors];
  for (std::size_t k = 0; k < kVectors; ++k) acc[k] = own[k];
  for (std::uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
    const Lanes* there = lanes(dist, g.adjacency[e]);
    const double w = g.lengths[e];
    for (std::size_t k = 0; k < kVectors; ++k) {
      const Lanes candidate = there[k] + w;
      acc[k] = candidate < acc[k] ? candidate : acc[k];
    }
  }
  Mask changed{};
  for (std::size_t k = 0; k < kVectors; ++k) {
    changed |= acc[k] != own[k];
    own[k] = acc[k];
  }
  if (!any(changed)) return false;
  for (std::uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) dirty[g.adjacency[e]] = 1;
  return true;
}

// Distances from the block's sources (kBlock vertices, repeats allowed) to every vertex: Gauss-Seidel
// sweeps, forwards then backwards over the sweep order, of the vertices a neighbour's change left
// dirty, until a pair of sweeps changes nothing. `dirty` (n bytes) is all zero on entry and on return.
AVLN_KERNEL_TARGET void solve(const SweepGraph& g, const VertexId* sources, double* dist, std::uint8_t* dirty) {
  const Lanes unreached = Lanes{} + kInfinity;
  for (VertexId v = 0; v < g.n; ++v)
    for (std::size_t k = 0; k < kVectors; ++k) lanes(dist, v)[k] = unreached;
  for (std::size_t b = 0; b < kBlock; ++b) {
    dist[std::size_t{sources[b]} * kBlock + b] = 0;
    for (std::uint32_t e = g.offsets[sources[b]]; e < g.offsets[sources[b] + 1]; ++e) dirty[g.adjacency[e]] = 1;
  }
  const VertexId* order = g.order.data();
  const std::size_t m = g.order.size();
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < m; ++i)
      if (dirty[order[i]]) changed = relax(g, order[i], dist, dirty) || changed;
    for (std::size_t i = m; i-- > 0;)
      if (dirty[order[i]]) changed = relax(g, order[i], dist, dirty) || changed;
  }
}

// networkx's predecessor of every vertex in every lane (kNoVertex for the source and where unreached)
// into pred[v * kBlock + b]: among the neighbours u with dist(u) + w(u, v) == dist(v), the one with the
// smallest dist(u). Returns the lanes (bit b) where that does not decide it, because two such
// neighbours have equal distances or one has dist(u) == dist(v): there the heap's push order does.
AVLN_KERNEL_TARGET std::uint32_t predecessors(const SweepGraph& g, const double* dist, VertexId* pred) {
  const Mask none = Mask{} + static_cast<std::int64_t>(kNoVertex);
  Mask ambiguous[kVectors] = {};
  for (VertexId v = 0; v < g.n; ++v) {
    const Lanes* own = lanes(dist, v);
    Lanes best[kVectors];  // the smallest distance of a neighbour on a shortest path
    Mask best_at[kVectors], tie[kVectors];
    for (std::size_t k = 0; k < kVectors; ++k) {
      best[k] = Lanes{} + kInfinity;
      best_at[k] = none;
      tie[k] = Mask{};
    }
    for (std::uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
      const Lanes* there = lanes(dist, g.adjacency[e]);
      const double w = g.lengths[e];
      const Mask at = Mask{} + static_cast<std::int64_t>(g.adjacency[e]);
      for (std::size_t k = 0; k < kVectors; ++k) {
        const Mask on_path = there[k] + w == own[k];
        const Mask closer = on_path & (there[k] < best[k]);
        tie[k] = (tie[k] & ~closer) | (on_path & (there[k] == best[k]));
        best[k] = closer ? there[k] : best[k];
        best_at[k] = closer ? at : best_at[k];
      }
    }
    for (std::size_t k = 0; k < kVectors; ++k) {
      const Mask reached = own[k] < kInfinity;
      ambiguous[k] |= reached & (tie[k] | (best[k] == own[k]));
      best_at[k] = reached ? best_at[k] : none;
      for (std::size_t l = 0; l < kLanes; ++l)
        pred[std::size_t{v} * kBlock + k * kLanes + l] = static_cast<VertexId>(best_at[k][l]);
    }
  }
  std::uint32_t bits = 0;
  for (std::size_t k = 0; k < kVectors; ++k)
    for (std::size_t l = 0; l < kLanes; ++l)
      if (ambiguous[k][l]) bits |= 1u << (k * kLanes + l);
  return bits;
}
