#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <avln/continuous/free_space_map.hpp>
#include <avln/detail/json.hpp>
#include <avln/graph/io.hpp>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <sstream>

namespace avln::graph {

struct FreeSpaceMap::Tree {
  std::unique_ptr<octomap::OcTree> octree;
};

namespace {

Eigen::Vector3d vector3(simdjson::dom::element e, const std::string& file, const std::string& item) {
  auto arr = detail::array(e, file, item);
  if (arr.size() != 3) detail::fail(file, item, fmt::format("has {} numbers, expected 3", arr.size()));
  Eigen::Vector3d out;
  Eigen::Index k = 0;
  for (auto value : arr) {
    out[k] = detail::number(value, file, fmt::format("{}[{}]", item, k));
    ++k;
  }
  return out;
}

std::string point_label(const Eigen::Vector3d& p) {
  return fmt::format("point ({}, {}, {})", p.x(), p.y(), p.z());
}

octomap::point3d to_point(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

// Distance from c to the vertical quadrilateral between the camera segment a-b and the floor below it
// (ha, hb: camera heights above the floor), computed in the quadrilateral's plane.
class SweptQuad {
 public:
  SweptQuad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ha, double hb) : a_(a.head<2>()) {
    Eigen::Vector2d d = b.head<2>() - a_;
    length_ = d.norm();
    dir_ = length_ > 1e-12 ? Eigen::Vector2d(d / length_) : Eigen::Vector2d(1, 0);
    corners_ = {Eigen::Vector2d(0, a.z()), Eigen::Vector2d(length_, b.z()),
                Eigen::Vector2d(length_, b.z() - hb), Eigen::Vector2d(0, a.z() - ha)};
  }

  // Position of a column (x, y) in the plane: along the segment and perpendicular distance.
  Eigen::Vector2d column(double x, double y) const {
    const Eigen::Vector2d rel = Eigen::Vector2d(x, y) - a_;
    return {rel.dot(dir_), std::abs(rel.x() * dir_.y() - rel.y() * dir_.x())};
  }

  // Middle of the quadrilateral's vertical extent above the nearest point of the segment to the column.
  double middle_height(const Eigen::Vector2d& column) const {
    const double t = length_ > 1e-12 ? std::clamp(column.x() / length_, 0.0, 1.0) : 0.5;
    const double top = corners_[0].y() + t * (corners_[1].y() - corners_[0].y());
    const double bottom = corners_[3].y() + t * (corners_[2].y() - corners_[3].y());
    return (top + bottom) / 2;
  }

  double distance(const Eigen::Vector2d& column, double z) const {
    const Eigen::Vector2d q(column.x(), z);
    double in_plane = 0;
    if (!inside(q)) {
      in_plane = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < 4; ++i)
        in_plane = std::min(in_plane, segment_distance(q, corners_[i], corners_[(i + 1) % 4]));
    }
    return std::hypot(in_plane, column.y());
  }

 private:
  bool inside(const Eigen::Vector2d& q) const {
    if (length_ <= 1e-12 || q.x() < 0 || q.x() > length_) return false;
    const double t = q.x() / length_;
    const double top = corners_[0].y() + t * (corners_[1].y() - corners_[0].y());
    const double bottom = corners_[3].y() + t * (corners_[2].y() - corners_[3].y());
    return q.y() <= top && q.y() >= bottom;
  }

  static double segment_distance(const Eigen::Vector2d& q, const Eigen::Vector2d& p0,
                                 const Eigen::Vector2d& p1) {
    const Eigen::Vector2d d = p1 - p0;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((q - p0).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (p0 + t * d - q).norm();
  }

  Eigen::Vector2d a_;
  Eigen::Vector2d dir_;
  double length_ = 0;
  std::array<Eigen::Vector2d, 4> corners_;
};

class MapBuilder {
 public:
  static constexpr double kMaxBoxVoxels = 1e8;  // a box beyond a building's size is a unit error

  MapBuilder(const Scan& scan, const FreeSpaceOptions& options)
      : scan_(scan), options_(options), tree_(std::make_unique<octomap::OcTree>(options.resolution)) {}

  void sweep(VertexId u, VertexId v) {
    const Eigen::Vector3d& a = scan_.position(u);
    const Eigen::Vector3d& b = scan_.position(v);
    const double ha = scan_.height(u);
    const double hb = scan_.height(v);
    const double r = options_.radius;
    const SweptQuad quad(a, b, ha, hb);
    const Eigen::Vector3d lo(std::min(a.x(), b.x()) - r, std::min(a.y(), b.y()) - r,
                             std::min(a.z() - ha, b.z() - hb) - r);
    const Eigen::Vector3d hi(std::max(a.x(), b.x()) + r, std::max(a.y(), b.y()) + r,
                             std::max(a.z(), b.z()) + r);
    const auto kl = key(lo, u);
    const auto kh = key(hi, v);
    octomap::OcTreeKey k;
    for (unsigned x = kl[0]; x <= kh[0]; ++x) {
      k[0] = static_cast<octomap::key_type>(x);
      for (unsigned y = kl[1]; y <= kh[1]; ++y) {
        k[1] = static_cast<octomap::key_type>(y);
        const Eigen::Vector2d column = quad.column(tree_->keyToCoord(k[0]), tree_->keyToCoord(k[1]));
        if (column.y() > r) continue;
        // The free voxels of a column form one run (the swept body is convex) around the body's middle
        // height; the voxel holding that height and the one below it may fall just outside.
        const unsigned middle =
            std::clamp<unsigned>(tree_->coordToKey(quad.middle_height(column)), kl[2], kh[2]);
        auto visit = [&](unsigned z) {
          k[2] = static_cast<octomap::key_type>(z);
          const bool inside = quad.distance(column, tree_->keyToCoord(k[2])) <= r;
          if (inside) free_.push_back(pack(k));
          return inside;
        };
        for (unsigned z = middle; z <= kh[2]; ++z)
          if (!visit(z) && z != middle) break;
        for (unsigned z = middle; z > kl[2]; --z)
          if (!visit(z - 1) && z != middle) break;
      }
    }
  }

  void occupy(const Box& box, std::size_t i) {
    octomap::OcTreeKey kl, kh;
    if (!tree_->coordToKeyChecked(to_point(box.min), kl) || !tree_->coordToKeyChecked(to_point(box.max), kh))
      detail::fail(scan_.name(), fmt::format("occupied box #{}", i), "outside the map's coordinate range");
    const double voxels = (kh[0] - kl[0] + 1.0) * (kh[1] - kl[1] + 1.0) * (kh[2] - kl[2] + 1.0);
    if (voxels > kMaxBoxVoxels)
      detail::fail(scan_.name(), fmt::format("occupied box #{}", i),
                   fmt::format("covers {:.3g} voxels, more than {:.0e}", voxels, kMaxBoxVoxels));
    octomap::OcTreeKey k;
    for (unsigned x = kl[0]; x <= kh[0]; ++x)
      for (unsigned y = kl[1]; y <= kh[1]; ++y)
        for (unsigned z = kl[2]; z <= kh[2]; ++z) {
          k[0] = static_cast<octomap::key_type>(x);
          k[1] = static_cast<octomap::key_type>(y);
          k[2] = static_cast<octomap::key_type>(z);
          occupied_.push_back(pack(k));
        }
  }

  std::unique_ptr<octomap::OcTree> finish() {
    for (auto* keys : {&free_, &occupied_}) {
      std::sort(keys->begin(), keys->end());
      keys->erase(std::unique(keys->begin(), keys->end()), keys->end());
    }
    const float free_log = tree_->getClampingThresMinLog();
    const float occupied_log = tree_->getClampingThresMaxLog();
    auto occupied = occupied_.begin();
    for (std::uint64_t k : free_) {
      while (occupied != occupied_.end() && *occupied < k) ++occupied;
      if (occupied == occupied_.end() || *occupied != k) tree_->setNodeValue(unpack(k), free_log, true);
    }
    for (std::uint64_t k : occupied_) tree_->setNodeValue(unpack(k), occupied_log, true);
    tree_->updateInnerOccupancy();
    tree_->prune();
    return std::move(tree_);
  }

 private:
  octomap::OcTreeKey key(const Eigen::Vector3d& p, VertexId near) const {
    octomap::OcTreeKey k;
    if (!tree_->coordToKeyChecked(to_point(p), k))
      detail::fail(scan_.name(), "viewpoint " + scan_.viewpoint_id(near),
                   "outside the map's coordinate range");
    return k;
  }

  const Scan& scan_;
  const FreeSpaceOptions& options_;
  std::unique_ptr<octomap::OcTree> tree_;
  // Voxel keys packed into 48 bits (x, y, z), collected then sorted and deduplicated.
  static std::uint64_t pack(const octomap::OcTreeKey& k) {
    return (std::uint64_t{k[0]} << 32) | (std::uint64_t{k[1]} << 16) | std::uint64_t{k[2]};
  }
  static octomap::OcTreeKey unpack(std::uint64_t k) {
    return {static_cast<octomap::key_type>(k >> 32), static_cast<octomap::key_type>((k >> 16) & 0xffff),
            static_cast<octomap::key_type>(k & 0xffff)};
  }

  std::vector<std::uint64_t> free_;
  std::vector<std::uint64_t> occupied_;
};

void check_options(const Scan& scan, const FreeSpaceOptions& options) {
  if (!std::isfinite(options.resolution) || options.resolution < 1e-3)
    detail::fail(scan.name(), "resolution",
                 fmt::format("{} is not a finite length >= 0.001 m", options.resolution));
  if (!std::isfinite(options.radius) || options.radius < options.resolution)
    detail::fail(scan.name(), "radius",
                 fmt::format("{} must be finite and at least the resolution ({})", options.radius,
                             options.resolution));
  for (const auto& [u, v] : options.extra_rays) {
    for (VertexId w : {u, v}) {
      if (w >= scan.size())
        detail::fail(scan.name(), fmt::format("extra ray {} -> {}", u, v),
                     fmt::format("viewpoint index {} out of range ({} viewpoints)", w, scan.size()));
      if (!scan.included(w))
        detail::fail(scan.name(), "viewpoint " + scan.viewpoint_id(w), "extra ray to an excluded viewpoint");
    }
  }
  for (std::size_t i = 0; i < options.occupied.size(); ++i) {
    const Box& box = options.occupied[i];
    if (!box.min.allFinite() || !box.max.allFinite() || (box.min.array() > box.max.array()).any())
      detail::fail(scan.name(), fmt::format("occupied box #{}", i), "needs finite corners with min <= max");
  }
}

// Redirects std::cerr while OctoMap reads (it reports there), to put its words into our error.
class CerrCapture {
 public:
  CerrCapture() : previous_(std::cerr.rdbuf(captured_.rdbuf())) {}
  ~CerrCapture() { std::cerr.rdbuf(previous_); }
  CerrCapture(const CerrCapture&) = delete;
  CerrCapture& operator=(const CerrCapture&) = delete;
  std::string text() const {
    std::string s = captured_.str();
    std::replace(s.begin(), s.end(), '\n', ' ');
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
  }

 private:
  std::ostringstream captured_;
  std::streambuf* previous_;
};

}  // namespace

std::vector<Box> parse_boxes(std::string_view json, const std::string& source) {
  simdjson::dom::parser parser;
  const std::string text(json);
  auto root = detail::object(detail::parse_json(parser, text, source), source, "top level");
  auto boxes = detail::array(detail::field(root, "boxes", source, "top level"), source, "boxes");
  std::vector<Box> out;
  for (auto entry : boxes) {
    const std::string item = fmt::format("boxes[{}]", out.size());
    auto obj = detail::object(entry, source, item);
    Box box{vector3(detail::field(obj, "min", source, item), source, item + ".min"),
            vector3(detail::field(obj, "max", source, item), source, item + ".max")};
    for (Eigen::Index k = 0; k < 3; ++k)
      if (box.min[k] > box.max[k])
        detail::fail(source, item,
                     fmt::format("min[{}] = {} is above max[{}] = {}", k, box.min[k], k, box.max[k]));
    out.push_back(box);
  }
  return out;
}

std::vector<Box> load_boxes(const std::filesystem::path& file) {
  return parse_boxes(read_text_file(file), file.string());
}

std::vector<ViewpointPair> load_visible_pairs(const std::filesystem::path& connectivity, const Scan& scan) {
  const std::string source = connectivity.string();
  const std::string text = read_text_file(connectivity);
  simdjson::dom::parser parser;
  auto entries = detail::array(detail::parse_json(parser, text, source), source, "top level");
  const std::size_t n = scan.size();
  if (entries.size() != n)
    detail::fail(source, "top level",
                 fmt::format("has {} viewpoints, scan {} has {}", entries.size(), scan.name(), n));
  std::vector<std::vector<std::uint8_t>> visible(n, std::vector<std::uint8_t>(n, 0));
  std::size_t u = 0;
  for (auto entry : entries) {
    const std::string item = "viewpoint " + scan.viewpoint_id(static_cast<VertexId>(u));
    auto obj = detail::object(entry, source, item);
    if (detail::string(detail::field(obj, "image_id", source, item), source, item + ".image_id") !=
        scan.viewpoint_id(static_cast<VertexId>(u)))
      detail::fail(source, item,
                   fmt::format("image_id differs from scan {}'s viewpoint #{}", scan.name(), u));
    auto flags = detail::array(detail::field(obj, "visible", source, item), source, item + ": visible");
    if (flags.size() != n)
      detail::fail(source, item + ": visible", fmt::format("has {} entries, expected {}", flags.size(), n));
    std::size_t v = 0;
    for (auto flag : flags) {
      visible[u][v] = detail::boolean(flag, source, fmt::format("{}: visible[{}]", item, v));
      ++v;
    }
    ++u;
  }
  std::vector<ViewpointPair> out;
  for (VertexId a = 0; a < n; ++a)
    for (VertexId b = a + 1; b < n; ++b)
      if ((visible[a][b] || visible[b][a]) && scan.included(a) && scan.included(b) && !scan.adjacent(a, b))
        out.emplace_back(a, b);
  return out;
}

FreeSpaceMap::FreeSpaceMap(std::string name, std::shared_ptr<const Tree> tree)
    : name_(std::move(name)), tree_(std::move(tree)) {}

FreeSpaceMap FreeSpaceMap::build(const Scan& scan, const FreeSpaceOptions& options) {
  check_options(scan, options);
  MapBuilder builder(scan, options);
  for (VertexId u = 0; u < scan.size(); ++u)
    for (VertexId v : scan.neighbors(u))
      if (u < v) builder.sweep(u, v);
  for (const auto& [u, v] : options.extra_rays) builder.sweep(u, v);
  for (std::size_t i = 0; i < options.occupied.size(); ++i) builder.occupy(options.occupied[i], i);
  auto tree = std::make_shared<Tree>();
  tree->octree = builder.finish();
  return FreeSpaceMap(scan.name(), std::move(tree));
}

FreeSpaceMap FreeSpaceMap::load(const std::filesystem::path& file) {
  const std::string source = file.string();
  const std::string content = read_text_file(file);
  static constexpr std::string_view kHeader = "# Octomap OcTree file";
  if (!content.starts_with(kHeader)) detail::fail(source, "header", "not an OctoMap .ot file");
  std::istringstream in(content);
  std::unique_ptr<octomap::AbstractOcTree> tree;
  std::string complaint;
  {
    CerrCapture capture;
    tree.reset(octomap::AbstractOcTree::read(in));
    complaint = capture.text();
  }
  if (!tree || in.fail())
    detail::fail(source, "octree",
                 "unreadable OctoMap data" + (complaint.empty() ? "" : " (" + complaint + ")"));
  auto* octree = dynamic_cast<octomap::OcTree*>(tree.get());
  if (!octree) detail::fail(source, "octree", "is a " + tree->getTreeType() + ", expected OcTree");
  tree.release();
  auto owned = std::make_shared<Tree>();
  owned->octree.reset(octree);
  return FreeSpaceMap(source, std::move(owned));
}

void FreeSpaceMap::save(const std::filesystem::path& file) const {
  std::ostringstream out;
  if (!tree_->octree->write(out))
    detail::fail(file.string(), "octree", "OctoMap could not serialise the map");
  write_text_file_atomic(file, out.str());
}

void FreeSpaceMap::check_point(const Eigen::Vector3d& point) const {
  if (!point.allFinite()) detail::fail(name_, point_label(point), "coordinates must be finite");
}

Occupancy FreeSpaceMap::occupancy(const Eigen::Vector3d& point) const {
  check_point(point);
  const octomap::OcTree& tree = *tree_->octree;
  octomap::OcTreeKey key;
  if (!tree.coordToKeyChecked(to_point(point), key)) return Occupancy::unknown;
  const octomap::OcTreeNode* node = tree.search(key);
  if (!node) return Occupancy::unknown;
  return tree.isNodeOccupied(node) ? Occupancy::occupied : Occupancy::free;
}

bool FreeSpaceMap::segment_free(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  check_point(a);
  check_point(b);
  const octomap::OcTree& tree = *tree_->octree;
  octomap::KeyRay ray;
  octomap::OcTreeKey end;
  if (!tree.computeRayKeys(to_point(a), to_point(b), ray) || !tree.coordToKeyChecked(to_point(b), end))
    return false;
  auto free_key = [&](const octomap::OcTreeKey& key) {
    const octomap::OcTreeNode* node = tree.search(key);
    return node && !tree.isNodeOccupied(node);
  };
  return free_key(end) && std::all_of(ray.begin(), ray.end(), free_key);
}

std::optional<std::size_t> FreeSpaceMap::first_blocked_segment(
    std::span<const Eigen::Vector3d> polyline) const {
  if (polyline.size() == 1)
    return segment_free(polyline[0], polyline[0]) ? std::nullopt : std::optional<std::size_t>(0);
  for (std::size_t i = 0; i + 1 < polyline.size(); ++i)
    if (!segment_free(polyline[i], polyline[i + 1])) return i;
  return std::nullopt;
}

double FreeSpaceMap::resolution() const { return tree_->octree->getResolution(); }

std::size_t FreeSpaceMap::num_leaves() const { return tree_->octree->getNumLeafNodes(); }

std::size_t FreeSpaceMap::num_free_leaves() const { return num_leaves() - num_occupied_leaves(); }

std::size_t FreeSpaceMap::num_occupied_leaves() const {
  const octomap::OcTree& tree = *tree_->octree;
  std::size_t count = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    count += tree.isNodeOccupied(*it) ? 1 : 0;
  return count;
}

double FreeSpaceMap::free_volume() const {
  const octomap::OcTree& tree = *tree_->octree;
  double volume = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    if (!tree.isNodeOccupied(*it)) volume += std::pow(it.getSize(), 3);
  return volume;
}

std::size_t FreeSpaceMap::memory_bytes() const { return tree_->octree->memoryUsage(); }

Box FreeSpaceMap::known_bounds() const {
  const octomap::OcTree& tree = *tree_->octree;
  if (tree.size() == 0) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const double half = it.getSize() / 2;
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    lo = lo.cwiseMin((c.array() - half).matrix());
    hi = hi.cwiseMax((c.array() + half).matrix());
  }
  return {lo, hi};
}

}  // namespace avln::graph
