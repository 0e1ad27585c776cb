// One Matterport3D building: its viewpoints and its navigation graph, built by the R2R rules.
// Usage: auto scan = avln::graph::Scan::load("connectivity/2t7WUuJeko7_connectivity.json");
//        for (VertexId n : scan.neighbors(scan.index("cc34e917..."))) ...
//
// Vertices are the viewpoints in file (array) order, the simulator's `ix`, excluded ones included, so
// that indices match MatterSim. Edges join two *included* viewpoints whose `unobstructed` entries are
// true, weighted by the Euclidean distance of the pose translations (pose[3], pose[7], pose[11]),
// computed in double from the JSON decimals exactly as the Python envs do. A viewpoint is a graph
// *node* (as in networkx) only if it owns an edge: the 8 isolated included viewpoints of the 90 scans
// are vertices without edges; distances from or to them are +infinity.
// A Scan is immutable once loaded: its const members may be called from any number of threads, and the
// spans and references they return live as long as the Scan.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace avln::graph {

using VertexId = std::uint32_t;
inline constexpr VertexId kNoVertex = std::numeric_limits<VertexId>::max();

class Scan {
 public:
  // Parses a connectivity JSON document; `source` names it in errors (usually the file path).
  static Scan parse(std::string_view json, std::string name, const std::string& source);
  // Loads `<dir>/<name>_connectivity.json`-style files; the scan name is the file name before
  // "_connectivity".
  static Scan load(const std::filesystem::path& file);

  const std::string& name() const noexcept { return name_; }
  // Viewpoints in the file, excluded ones too.
  std::size_t size() const noexcept { return ids_.size(); }

  std::optional<VertexId> find(std::string_view viewpoint) const;
  // Like find, but throws graph::Error("<scan>", "viewpoint <id>", "unknown viewpoint") when absent.
  VertexId index(std::string_view viewpoint) const;
  const std::string& viewpoint_id(VertexId v) const { return ids_.at(v); }

  bool included(VertexId v) const { return included_.at(v) != 0; }
  // True for included viewpoints with at least one edge (the networkx graph's nodes).
  bool is_node(VertexId v) const { return degree(v) > 0; }
  // Camera position (double, from the JSON decimals).
  const Eigen::Vector3d& position(VertexId v) const { return positions_.at(v); }
  // Camera position as MatterSim holds it (parsed as float32).
  const Eigen::Vector3f& position_f32(VertexId v) const { return positions_f32_.at(v); }
  float height(VertexId v) const { return heights_.at(v); }

  // Neighbours in ascending index order (the simulator's adjacency order), and the matching lengths.
  std::span<const VertexId> neighbors(VertexId v) const;
  std::span<const double> neighbor_lengths(VertexId v) const;
  std::size_t degree(VertexId v) const { return offsets_.at(std::size_t{v} + 1) - offsets_[v]; }
  bool adjacent(VertexId u, VertexId v) const;
  // Throws graph::Error when u and v are not neighbours.
  double edge_length(VertexId u, VertexId v) const;

  std::size_t num_included() const noexcept;
  std::size_t num_nodes() const noexcept;
  std::size_t num_edges() const noexcept { return adjacency_.size() / 2; }
  // Included viewpoints without any edge: vertices here, absent from the reference graph.
  std::vector<VertexId> isolated_viewpoints() const;

  // Compressed adjacency, for tight loops: neighbours of v are adjacency()[offsets()[v] .. offsets()[v+1]).
  // <avln/graph/scan_graph_traits.hpp> makes the Scan a Boost Graph over it.
  std::span<const std::uint32_t> offsets() const noexcept { return offsets_; }
  std::span<const VertexId> adjacency() const noexcept { return adjacency_; }
  std::span<const double> lengths() const noexcept { return lengths_; }

 private:
  Scan() = default;
  // parse, from a buffer of `capacity` bytes (simdjson reads it without a copy when that leaves room
  // for its padding).
  static Scan parse_padded(std::string_view json, std::size_t capacity, std::string name, const std::string& source);

  // Inserts viewpoint v into id_slots_; false if its id is there already.
  bool index_id(VertexId v);

  std::string name_;
  std::vector<std::string> ids_;
  // The index of ids_: open addressing with linear probing over a power-of-two table at most half
  // full. A slot holds the id hash's upper 32 bits and the vertex + 1 (0: empty), so that a probe
  // compares an id only when the hashes agree.
  std::vector<std::uint64_t> id_slots_;
  std::vector<std::uint8_t> included_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<Eigen::Vector3f> positions_f32_;
  std::vector<float> heights_;
  std::vector<std::uint32_t> offsets_;
  std::vector<VertexId> adjacency_;
  std::vector<double> lengths_;
};

// Euclidean distance of two positions as the R2R utilities compute it: squares summed in x, y, z
// order, then `** 0.5`.
double r2r_edge_length(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace avln::graph
