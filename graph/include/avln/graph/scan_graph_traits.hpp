// Boost Graph concepts over a Scan's own compressed adjacency, so that BGL algorithms run on the Scan
// itself (no copy): VertexListGraph, IncidenceGraph and AdjacencyGraph, undirected, with the vertex
// index and edge weight (the edge length) property maps.
// Usage: std::vector<int> component(scan.size());
//        boost::connected_components(scan, component.data());
//        std::vector<double> d(scan.size());
//        boost::dijkstra_shortest_paths(scan, source, boost::distance_map(d.data()));
//
// Vertices are the viewpoint indices 0 .. size() - 1 (excluded and isolated viewpoints included, as
// vertices without edges). out_edges(u) lists u's neighbours in ascending index order, the order of
// Scan::neighbors; each undirected edge appears once from each end. Views only: the Scan must outlive
// every iterator and property map taken from it; they are as thread-safe as the const Scan.
#pragma once

#include <avln/graph/scan.hpp>
#include <boost/graph/graph_traits.hpp>
#include <boost/graph/properties.hpp>
#include <boost/iterator/counting_iterator.hpp>
#include <boost/iterator/iterator_facade.hpp>
#include <boost/property_map/property_map.hpp>
#include <cstdint>
#include <utility>

namespace avln::graph {

// An edge of the Scan seen from `source`: slot indexes Scan::adjacency() and Scan::lengths().
struct ScanEdge {
  VertexId source = kNoVertex;
  VertexId target = kNoVertex;
  std::uint32_t slot = 0;
  // Undirected: (u, v) and (v, u) are the same edge.
  friend bool operator==(const ScanEdge& a, const ScanEdge& b) noexcept {
    return (a.source == b.source && a.target == b.target) || (a.source == b.target && a.target == b.source);
  }
};

// The out-edges of one vertex, by adjacency slot.
class ScanOutEdgeIterator
    : public boost::iterator_facade<ScanOutEdgeIterator, ScanEdge, std::random_access_iterator_tag, ScanEdge,
                                    std::ptrdiff_t> {
 public:
  ScanOutEdgeIterator() = default;
  ScanOutEdgeIterator(const Scan* scan, VertexId source, std::uint32_t slot)
      : scan_(scan), source_(source), slot_(slot) {}

 private:
  friend class boost::iterator_core_access;
  ScanEdge dereference() const { return {source_, scan_->adjacency()[slot_], slot_}; }
  bool equal(const ScanOutEdgeIterator& other) const { return slot_ == other.slot_; }
  void increment() { ++slot_; }
  void decrement() { --slot_; }
  void advance(std::ptrdiff_t n) { slot_ = static_cast<std::uint32_t>(slot_ + n); }
  std::ptrdiff_t distance_to(const ScanOutEdgeIterator& other) const {
    return static_cast<std::ptrdiff_t>(other.slot_) - static_cast<std::ptrdiff_t>(slot_);
  }

  const Scan* scan_ = nullptr;
  VertexId source_ = kNoVertex;
  std::uint32_t slot_ = 0;
};

// The edge weight map: the length of an edge (Scan::lengths at its slot).
class ScanEdgeLengthMap {
 public:
  using key_type = ScanEdge;
  using value_type = double;
  using reference = double;
  using category = boost::readable_property_map_tag;

  ScanEdgeLengthMap() = default;
  explicit ScanEdgeLengthMap(const Scan& scan) : scan_(&scan) {}
  explicit ScanEdgeLengthMap(const Scan&& scan) = delete;  // would keep a dangling pointer
  double operator[](const ScanEdge& e) const { return scan_->lengths()[e.slot]; }

 private:
  const Scan* scan_ = nullptr;
};

inline double get(const ScanEdgeLengthMap& map, const ScanEdge& e) { return map[e]; }

}  // namespace avln::graph

namespace boost {

struct avln_scan_traversal_tag : vertex_list_graph_tag, incidence_graph_tag, adjacency_graph_tag {};

template <>
struct graph_traits<avln::graph::Scan> {
  using vertex_descriptor = avln::graph::VertexId;
  using edge_descriptor = avln::graph::ScanEdge;
  using directed_category = undirected_tag;
  using edge_parallel_category = disallow_parallel_edge_tag;
  using traversal_category = avln_scan_traversal_tag;
  using vertex_iterator = counting_iterator<avln::graph::VertexId>;
  using out_edge_iterator = avln::graph::ScanOutEdgeIterator;
  using adjacency_iterator = const avln::graph::VertexId*;
  using vertices_size_type = std::size_t;
  using edges_size_type = std::size_t;
  using degree_size_type = std::size_t;
  static vertex_descriptor null_vertex() { return avln::graph::kNoVertex; }
};

template <>
struct property_map<avln::graph::Scan, edge_weight_t> {
  using type = avln::graph::ScanEdgeLengthMap;
  using const_type = avln::graph::ScanEdgeLengthMap;
};

template <>
struct property_map<avln::graph::Scan, vertex_index_t> {
  using type = typed_identity_property_map<avln::graph::VertexId>;
  using const_type = typed_identity_property_map<avln::graph::VertexId>;
};

}  // namespace boost

namespace avln::graph {

// The BGL free functions, found by argument-dependent lookup.
inline std::pair<boost::counting_iterator<VertexId>, boost::counting_iterator<VertexId>> vertices(
    const Scan& scan) {
  return {boost::counting_iterator<VertexId>(0),
          boost::counting_iterator<VertexId>(static_cast<VertexId>(scan.size()))};
}
inline std::size_t num_vertices(const Scan& scan) { return scan.size(); }
inline std::pair<ScanOutEdgeIterator, ScanOutEdgeIterator> out_edges(VertexId u, const Scan& scan) {
  return {ScanOutEdgeIterator(&scan, u, scan.offsets()[u]),
          ScanOutEdgeIterator(&scan, u, scan.offsets()[u + 1])};
}
inline std::size_t out_degree(VertexId u, const Scan& scan) { return scan.degree(u); }
inline std::pair<const VertexId*, const VertexId*> adjacent_vertices(VertexId u, const Scan& scan) {
  const auto nb = scan.neighbors(u);
  return {nb.data(), nb.data() + nb.size()};
}
inline VertexId source(const ScanEdge& e, const Scan&) { return e.source; }
inline VertexId target(const ScanEdge& e, const Scan&) { return e.target; }
inline ScanEdgeLengthMap get(boost::edge_weight_t, const Scan& scan) { return ScanEdgeLengthMap(scan); }
ScanEdgeLengthMap get(boost::edge_weight_t, const Scan&& scan) = delete;
inline boost::typed_identity_property_map<VertexId> get(boost::vertex_index_t, const Scan&) { return {}; }

}  // namespace avln::graph
