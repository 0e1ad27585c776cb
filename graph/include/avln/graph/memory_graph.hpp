// What one agent knows of a scan during an episode: the viewpoints it observed (visited), the ones it
// only saw as neighbours (ghosts), the edges between them, and shortest paths inside that knowledge.
// Usage: avln::graph::MemoryGraph memory(scan); memory.observe(start);
//        auto walk = memory.shortest_path(here, there, {.weight = MemoryGraph::Weight::metres});
//
// observe(v) marks v visited and adds the edge v—c for every neighbour c it saw (all of v's scan
// neighbours by default), as the released code's networkx memory graph does (`A:graph.py`). Edges keep
// their scan length; a path's hop count is its number of edges. The state is a few flat vectors, so a
// copy (one per beam-search hypothesis) costs a few kilobytes and no per-vertex allocation.
// Lifetime: keeps a pointer to the scan, which must outlive it and its copies (constructing from a
// temporary does not compile). Thread safety: concurrent const calls are safe; observe() and reset()
// need exclusive access; distinct copies are independent.
#pragma once

#include <avln/graph/enum_names.hpp>
#include <avln/graph/scan.hpp>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace avln::graph {

// Edge weight of memory-graph path searches: unit (hop count, the released code) or metres.
enum class MemoryWeight { hops, metres };

struct MemoryPathOptions {
  MemoryWeight weight = MemoryWeight::hops;
  // When false, a ghost can only be the source or the target of a path, never pass through it.
  bool through_ghosts = true;
};

class MemoryGraph {
 public:
  using Weight = MemoryWeight;
  using PathOptions = MemoryPathOptions;
  struct Edge {
    VertexId a = kNoVertex;  // the viewpoint observed when the edge was added
    VertexId b = kNoVertex;
    double length = 0;  // metres, from the scan
  };

  explicit MemoryGraph(const Scan& scan);
  explicit MemoryGraph(const Scan&& scan) = delete;  // would keep a dangling pointer

  const Scan& scan() const noexcept { return *scan_; }
  // Forgets everything (a new episode).
  void reset();
  // Marks v visited and adds an edge to each scan neighbour of v (ascending index order).
  // Throws graph::Error for an out-of-range or excluded viewpoint.
  void observe(VertexId v);
  // Same, adding only the neighbours the agent saw, in the order it saw them (for example the order
  // of graph::panorama_candidates). Throws graph::Error when one of them is not a scan neighbour of v.
  void observe(VertexId v, std::span<const VertexId> seen);

  bool visited(VertexId v) const { return v < state_.size() && state_[v] == kVisited; }
  bool known(VertexId v) const { return v < state_.size() && state_[v] != kUnknown; }
  bool ghost(VertexId v) const { return v < state_.size() && state_[v] == kGhost; }
  bool has_edge(VertexId u, VertexId v) const;

  // Known viewpoints in the order they became known.
  std::span<const VertexId> known_vertices() const noexcept { return order_; }
  // Edges in insertion order; a vertex's neighbour order in path searches is the order of its edges here.
  std::span<const Edge> edges() const noexcept { return edges_; }
  std::size_t num_visited() const noexcept { return num_visited_; }
  std::size_t num_known() const noexcept { return order_.size(); }
  std::size_t num_edges() const noexcept { return edges_.size(); }

  // Shortest path from -> to inside the memory graph, both ends included ([from] when equal), or
  // nullopt when either end is unknown or no path exists. Dijkstra ordered like networkx's
  // (distance, then insertion counter; a vertex's path changes only on a strictly shorter distance,
  // neighbours in edge-insertion order), so hop-count paths equal the released code's
  // `all_pairs_dijkstra_path` on the same graph.
  std::optional<std::vector<VertexId>> find_path(VertexId from, VertexId to, PathOptions options = {}) const;
  // Like find_path but throws graph::Error("<scan>", "viewpoint <to>", ...) saying why there is none.
  std::vector<VertexId> shortest_path(VertexId from, VertexId to, PathOptions options = {}) const;
  // Sum of the scan lengths of consecutive entries; throws graph::Error when two are not memory edges.
  double path_length(std::span<const VertexId> path) const;

 private:
  static constexpr std::uint8_t kUnknown = 0;
  static constexpr std::uint8_t kGhost = 1;
  static constexpr std::uint8_t kVisited = 2;

  // Index of v in u's scan adjacency (offsets()[u] + i), or npos when not neighbours.
  std::size_t slot(VertexId u, VertexId v) const;
  void add_edge(VertexId u, std::size_t slot_uv);
  void mark_visited(VertexId v);
  void make_known(VertexId v, std::uint8_t state);

  const Scan* scan_;
  std::vector<std::uint8_t> state_;      // per vertex: unknown, ghost or visited
  std::vector<std::uint8_t> half_edge_;  // per scan adjacency slot: 1 when the edge is known
  std::vector<VertexId> order_;
  std::vector<Edge> edges_;
  std::size_t num_visited_ = 0;
};

}  // namespace avln::graph

// Text names: "hops", "metres".
template <>
struct avln::EnumNames<avln::graph::MemoryWeight> {
  static constexpr std::array<std::pair<graph::MemoryWeight, std::string_view>, 2> table{
      {{graph::MemoryWeight::hops, "hops"}, {graph::MemoryWeight::metres, "metres"}}};
};
