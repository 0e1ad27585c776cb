// An OctoMap free-space map of one scan, built from what the connectivity file knows.
// Usage: auto map = avln::graph::FreeSpaceMap::build(scan);
//        bool ok = map.segment_free(scan.position(u), scan.position(v)); map.save("scan.ot");
//
// Free space is swept by the agent's body along every navigation edge (two included viewpoints that
// are `unobstructed`), and along any extra ray given (e.g. the `visible` pairs, load_visible_pairs):
// the vertical quadrilateral from the segment between the two cameras down to the floor below them
// (`height`: camera height above the floor), thickened by `radius`. A voxel is free when its centre
// lies within `radius` of that quadrilateral; the radius must be at least the resolution, so that
// every voxel a camera-to-camera segment passes through is free. Occupied boxes (load_boxes) win
// over free space. Everything else is unknown. OctoMap types stay out of this header.
#pragma once

#include <Eigen/Core>
#include <avln/graph/scan.hpp>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace avln::graph {

// An axis-aligned box of occupied space, in scan coordinates (metres).
struct Box {
  Eigen::Vector3d min;
  Eigen::Vector3d max;
};

// Parses `{"boxes": [{"min": [x, y, z], "max": [x, y, z]}, ...]}` (min <= max in every axis, finite
// numbers). `source` names the document in errors, which name the box ("boxes[3].max[1]").
std::vector<Box> parse_boxes(std::string_view json, const std::string& source);
// Reads a box file (.gz transparently) with parse_boxes.
std::vector<Box> load_boxes(const std::filesystem::path& file);

using ViewpointPair = std::pair<VertexId, VertexId>;

// The pairs (u < v) of included viewpoints that the connectivity file marks `visible` (either way)
// and that are not navigation edges of `scan`, which must have been loaded from the same file.
std::vector<ViewpointPair> load_visible_pairs(const std::filesystem::path& connectivity, const Scan& scan);

struct FreeSpaceOptions {
  double resolution = 0.1;                // voxel edge (m)
  double radius = 0.25;                   // half-width of the swept body (m); at least `resolution`
  std::vector<ViewpointPair> extra_rays;  // swept like navigation edges
  std::vector<Box> occupied;              // occupied geometry, wins over free space
};

enum class Occupancy { unknown, free, occupied };

class FreeSpaceMap {
 public:
  // Throws graph::Error naming the scan for a bad option, a viewpoint index out of range in
  // extra_rays, or a degenerate box.
  static FreeSpaceMap build(const Scan& scan, const FreeSpaceOptions& options = {});
  // Reads an OctoMap .ot file (.ot.gz too) written by save(). Throws graph::Error naming the file.
  // OctoMap's own messages (it writes to std::cerr) are captured into the error: std::cerr is
  // redirected while the tree is read, so do not load while another thread writes to std::cerr.
  static FreeSpaceMap load(const std::filesystem::path& file);
  // Writes the map as an OctoMap .ot file (probabilities kept; ".gz" compresses), atomically.
  void save(const std::filesystem::path& file) const;

  // Queries; a point outside the map's key range is unknown. NaN or infinite coordinates throw
  // graph::Error naming the map and the point.
  Occupancy occupancy(const Eigen::Vector3d& point) const;
  bool is_free(const Eigen::Vector3d& point) const { return occupancy(point) == Occupancy::free; }
  // True when every voxel the segment passes through, both ends included, is free.
  bool segment_free(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  // Index of the first segment of a polyline that is not free; nullopt when the whole path is free.
  // A single point counts as a zero-length segment.
  std::optional<std::size_t> first_blocked_segment(std::span<const Eigen::Vector3d> polyline) const;

  // The scan name (build) or file path (load) used in errors.
  const std::string& name() const noexcept { return name_; }
  double resolution() const;
  std::size_t num_leaves() const;
  std::size_t num_free_leaves() const;
  std::size_t num_occupied_leaves() const;
  double free_volume() const;  // m^3 of the free leaves
  std::size_t memory_bytes() const;
  // Bounding box of the known (free or occupied) space.
  Box known_bounds() const;

 private:
  struct Tree;  // the OctoMap tree (defined in the .cpp)

  FreeSpaceMap(std::string name, std::shared_ptr<const Tree> tree);
  void check_point(const Eigen::Vector3d& point) const;

  std::string name_;
  std::shared_ptr<const Tree> tree_;
};

}  // namespace avln::graph
