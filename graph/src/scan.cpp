#include <algorithm>
#include <avln/detail/json.hpp>
#include <avln/graph/io.hpp>
#include <avln/graph/scan.hpp>
#include <cmath>

namespace avln::graph {

double r2r_edge_length(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double dx = a.x() - b.x();
  const double dy = a.y() - b.y();
  const double dz = a.z() - b.z();
  return std::pow(dx * dx + dy * dy + dz * dz, 0.5);
}

namespace {

struct RawViewpoint {
  std::string id;
  double pose[16];
  bool included = false;
  float height = 0;
  std::vector<std::uint8_t> unobstructed;
};

std::vector<std::uint8_t> bool_array(simdjson::dom::element e, std::size_t expected, const std::string& file,
                                     const std::string& item) {
  auto arr = detail::array(e, file, item);
  if (arr.size() != expected)
    detail::fail(file, item,
                 fmt::format("has {} entries, expected {} (one per viewpoint)", arr.size(), expected));
  std::vector<std::uint8_t> out;
  out.reserve(expected);
  for (auto value : arr) {
    bool flag = false;
    if (value.get(flag))
      detail::fail(file, fmt::format("{}[{}]", item, out.size()), "expected true or false");
    out.push_back(flag ? 1 : 0);
  }
  return out;
}

}  // namespace

Scan Scan::parse(std::string_view json, std::string name, const std::string& source) {
  // One parser per thread, kept from file to file: its buffers are reused rather than allocated anew.
  thread_local simdjson::dom::parser parser;
  auto root = detail::parse_json(parser, json, source);
  auto entries = detail::array(root, source, "top level");
  const std::size_t n = entries.size();

  std::vector<RawViewpoint> raw(n);
  std::size_t i = 0;
  for (auto entry : entries) {
    RawViewpoint& vp = raw[i];
    const std::string where = fmt::format("viewpoint #{}", i);
    auto obj = detail::object(entry, source, where);
    vp.id = detail::string(detail::field(obj, "image_id", source, where), source, where + ".image_id");
    const std::string item = "viewpoint " + vp.id;
    if (vp.id.empty()) detail::fail(source, where, "empty image_id");
    auto pose = detail::array(detail::field(obj, "pose", source, item), source, item + ".pose");
    if (pose.size() != 16)
      detail::fail(source, item, fmt::format("pose has {} numbers, expected 16", pose.size()));
    std::size_t k = 0;
    for (auto value : pose) {
      if (!value.is_number() || !std::isfinite(vp.pose[k] = double(value)))
        detail::number(value, source, fmt::format("{}: pose[{}]", item, k));  // throws the precise error
      ++k;
    }
    vp.included = detail::boolean(detail::field(obj, "included", source, item), source, item + ".included");
    vp.unobstructed =
        bool_array(detail::field(obj, "unobstructed", source, item), n, source, item + ": unobstructed");
    if (detail::has_field(obj, "visible"))
      bool_array(detail::field(obj, "visible", source, item), n, source, item + ": visible");
    if (detail::has_field(obj, "height"))
      vp.height = static_cast<float>(detail::number(obj["height"], source, item + ".height"));
    ++i;
  }

  Scan scan;
  scan.name_ = std::move(name);
  scan.ids_.reserve(n);
  scan.included_.resize(n);
  scan.positions_.resize(n);
  scan.positions_f32_.resize(n);
  scan.heights_.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    const RawViewpoint& vp = raw[v];
    if (!scan.index_of_.emplace(vp.id, static_cast<VertexId>(v)).second)
      detail::fail(source, "viewpoint " + vp.id, "duplicate viewpoint id");
    scan.ids_.push_back(vp.id);
    scan.included_[v] = vp.included ? 1 : 0;
    scan.positions_[v] = Eigen::Vector3d(vp.pose[3], vp.pose[7], vp.pose[11]);
    scan.positions_f32_[v] = Eigen::Vector3f(static_cast<float>(vp.pose[3]), static_cast<float>(vp.pose[7]),
                                             static_cast<float>(vp.pose[11]));
    scan.heights_[v] = vp.height;
  }

  // Edges by the R2R rule: both endpoints included and unobstructed; the relation must be symmetric.
  scan.offsets_.assign(n + 1, 0);
  for (std::size_t u = 0; u < n; ++u) {
    if (!raw[u].included) continue;
    for (std::size_t v = 0; v < n; ++v) {
      if (!raw[u].unobstructed[v] || !raw[v].included) continue;
      if (u == v) detail::fail(source, "viewpoint " + raw[u].id, "unobstructed to itself");
      if (!raw[v].unobstructed[u])
        detail::fail(source, fmt::format("viewpoints {} -> {}", raw[u].id, raw[v].id),
                     "asymmetric unobstructed (the navigation graph must be undirected)");
      ++scan.offsets_[u + 1];
    }
  }
  for (std::size_t u = 0; u < n; ++u) scan.offsets_[u + 1] += scan.offsets_[u];
  scan.adjacency_.resize(scan.offsets_[n]);
  scan.lengths_.resize(scan.offsets_[n]);
  for (std::size_t u = 0; u < n; ++u) {
    if (!raw[u].included) continue;
    std::size_t slot = scan.offsets_[u];
    for (std::size_t v = 0; v < n; ++v) {
      if (!raw[u].unobstructed[v] || !raw[v].included) continue;
      const double length = u < v ? r2r_edge_length(scan.positions_[u], scan.positions_[v])
                                  : r2r_edge_length(scan.positions_[v], scan.positions_[u]);
      scan.adjacency_[slot] = static_cast<VertexId>(v);
      scan.lengths_[slot] = length;
      ++slot;
    }
  }
  return scan;
}

Scan Scan::load(const std::filesystem::path& file) {
  std::string name = file.filename().string();
  const std::string suffix = "_connectivity.json";
  if (name.size() > suffix.size() && name.ends_with(suffix)) {
    name.resize(name.size() - suffix.size());
  } else {
    name = file.stem().string();
  }
  thread_local std::string text;  // reused from file to file on this thread, like the parser
  read_text_file(file, text);
  return parse(text, name, file.string());
}

std::optional<VertexId> Scan::find(std::string_view viewpoint) const {
  auto it = index_of_.find(std::string(viewpoint));
  if (it == index_of_.end()) return std::nullopt;
  return it->second;
}

VertexId Scan::index(std::string_view viewpoint) const {
  if (auto v = find(viewpoint)) return *v;
  throw Error(name_, "viewpoint " + std::string(viewpoint), "unknown viewpoint");
}

std::span<const VertexId> Scan::neighbors(VertexId v) const {
  return {adjacency_.data() + offsets_.at(v), degree(v)};
}

std::span<const double> Scan::neighbor_lengths(VertexId v) const {
  return {lengths_.data() + offsets_.at(v), degree(v)};
}

bool Scan::adjacent(VertexId u, VertexId v) const {
  if (u >= size() || v >= size()) return false;
  auto nb = neighbors(u);
  return std::binary_search(nb.begin(), nb.end(), v);
}

double Scan::edge_length(VertexId u, VertexId v) const {
  if (u < size()) {
    auto nb = neighbors(u);
    auto it = std::lower_bound(nb.begin(), nb.end(), v);
    if (it != nb.end() && *it == v) return lengths_[offsets_[u] + static_cast<std::size_t>(it - nb.begin())];
  }
  auto label = [&](VertexId x) { return x < size() ? ids_[x] : fmt::format("#{}", x); };
  throw Error(name_, fmt::format("viewpoints {} -> {}", label(u), label(v)), "not neighbours");
}

std::size_t Scan::num_included() const noexcept {
  return static_cast<std::size_t>(std::count(included_.begin(), included_.end(), std::uint8_t{1}));
}

std::size_t Scan::num_nodes() const noexcept {
  std::size_t count = 0;
  for (std::size_t v = 0; v < size(); ++v) count += offsets_[v + 1] > offsets_[v] ? 1 : 0;
  return count;
}

std::vector<VertexId> Scan::isolated_viewpoints() const {
  std::vector<VertexId> out;
  for (std::size_t v = 0; v < size(); ++v)
    if (included_[v] && offsets_[v + 1] == offsets_[v]) out.push_back(static_cast<VertexId>(v));
  return out;
}

}  // namespace avln::graph
