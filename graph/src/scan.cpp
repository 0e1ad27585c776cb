#include <algorithm>
#include <avln/detail/json.hpp>
#include <avln/graph/io.hpp>
#include <avln/graph/scan.hpp>
#include <bit>
#include <cmath>
#include <cstring>

#include "connectivity_file.hpp"
#include "padded_text.hpp"

namespace avln::graph {

double r2r_edge_length(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double dx = a.x() - b.x();
  const double dy = a.y() - b.y();
  const double dz = a.z() - b.z();
  return std::pow(dx * dx + dy * dy + dz * dz, 0.5);
}

namespace {

// A 64-bit hash of an id, 8 bytes at a time (multiply and xor-shift), every byte mixed in.
std::uint64_t id_hash(std::string_view id) {
  std::uint64_t h = 0x9e3779b97f4a7c15ull ^ id.size();
  auto mix = [&h](std::uint64_t word) {
    h = (h ^ word) * 0xff51afd7ed558ccdull;
    h ^= h >> 32;
  };
  std::size_t i = 0;
  for (; i + 8 <= id.size(); i += 8) {
    std::uint64_t word;
    std::memcpy(&word, id.data() + i, 8);
    mix(word);
  }
  if (i < id.size()) {
    std::uint64_t word = 0;
    std::memcpy(&word, id.data() + i, id.size() - i);
    mix(word);
  }
  h *= 0xc4ceb9fe1a85ec53ull;
  return h ^ (h >> 29);
}

// The slot of `id` in an id index (scan.hpp): the one that holds it, or the empty one where it would go.
std::size_t probe_ids(const std::vector<std::uint64_t>& slots, const std::vector<std::string>& ids,
                      std::string_view id) {
  const std::uint64_t hash = id_hash(id);
  const std::size_t mask = slots.size() - 1;
  for (std::size_t i = hash & mask;; i = (i + 1) & mask) {
    const std::uint64_t slot = slots[i];
    if (slot == 0 || (slot >> 32 == hash >> 32 && ids[(slot & 0xffffffffu) - 1] == id)) return i;
  }
}

// Error items are built only when an error is thrown.
std::string viewpoint_item(const std::string& id) { return "viewpoint " + id; }

// Checks that `e` is an array of n booleans (`field` of viewpoint `id`); writes them to `row` and
// appends the indices of the true ones to `open` unless those are null.
void read_flags(simdjson::dom::element e, std::size_t n, std::uint8_t* row, std::vector<VertexId>* open,
                const std::string& source, const std::string& id, const char* field) {
  simdjson::dom::array flags;
  if (e.get(flags))
    detail::fail(source, fmt::format("{}: {}", viewpoint_item(id), field), "expected a JSON array");
  if (flags.size() != n)
    detail::fail(source, fmt::format("{}: {}", viewpoint_item(id), field),
                 fmt::format("has {} entries, expected {} (one per viewpoint)", flags.size(), n));
  VertexId k = 0;
  for (auto value : flags) {
    bool flag = false;
    if (value.get(flag))
      detail::fail(source, fmt::format("{}: {}[{}]", viewpoint_item(id), field, k), "expected true or false");
    if (row) row[k] = flag ? 1 : 0;
    if (open && flag) open->push_back(k);
    ++k;
  }
}

simdjson::dom::element field(simdjson::dom::object obj, std::string_view key, const std::string& source,
                             const std::string& id) {
  simdjson::dom::element out;
  if (obj.at_key(key).get(out)) detail::field(obj, key, source, viewpoint_item(id));  // throws
  return out;
}

ConnectivityFile read_dom(simdjson::dom::element root, const std::string& source) {
  auto entries = detail::array(root, source, "top level");
  const std::size_t n = entries.size();
  ConnectivityFile file;
  file.ids.reserve(n);
  file.included.reserve(n);
  file.positions.reserve(n);
  file.heights.reserve(n);
  file.open_offsets.reserve(n + 1);
  file.open_offsets.push_back(0);
  for (auto entry : entries) {
    const std::size_t i = file.ids.size();
    simdjson::dom::object obj;
    if (entry.get(obj)) detail::object(entry, source, fmt::format("viewpoint #{}", i));  // throws
    std::string_view id_text;
    if (obj.at_key("image_id").get(id_text)) {
      const std::string where = fmt::format("viewpoint #{}", i);
      detail::string(detail::field(obj, "image_id", source, where), source, where + ".image_id");  // throws
    }
    if (id_text.empty()) detail::fail(source, fmt::format("viewpoint #{}", i), "empty image_id");
    const std::string& id = file.ids.emplace_back(id_text);

    simdjson::dom::array pose;
    if (field(obj, "pose", source, id).get(pose))
      detail::fail(source, viewpoint_item(id) + ".pose", "expected a JSON array");
    if (pose.size() != 16)
      detail::fail(source, viewpoint_item(id), fmt::format("pose has {} numbers, expected 16", pose.size()));
    double numbers[16];
    std::size_t k = 0;
    for (auto value : pose) {
      if (!value.is_number() || !std::isfinite(numbers[k] = double(value)))
        detail::number(value, source, fmt::format("{}: pose[{}]", viewpoint_item(id), k));  // throws
      ++k;
    }
    file.positions.emplace_back(numbers[3], numbers[7], numbers[11]);

    bool included = false;
    if (field(obj, "included", source, id).get(included))
      detail::fail(source, viewpoint_item(id) + ".included", "expected true or false");
    file.included.push_back(included ? 1 : 0);
    // Grown row by row, so that a file claiming many viewpoints with short rows is refused at its first
    // row instead of allocating n^2 flags up front.
    file.unobstructed.resize((i + 1) * n);
    read_flags(field(obj, "unobstructed", source, id), n, &file.unobstructed[i * n], &file.open, source, id,
               "unobstructed");
    file.open_offsets.push_back(static_cast<std::uint32_t>(file.open.size()));
    simdjson::dom::element optional;
    if (!obj.at_key("visible").get(optional))
      read_flags(optional, n, nullptr, nullptr, source, id, "visible");
    float height = 0;
    if (!obj.at_key("height").get(optional))
      height = static_cast<float>(detail::number(optional, source, viewpoint_item(id) + ".height"));
    file.heights.push_back(height);
  }
  return file;
}

// The document in a buffer with simdjson's padding after it: `text` itself when its capacity leaves
// room for it, else a copy in a buffer kept from call to call on this thread.
simdjson::padded_string_view padded(std::string_view text, std::size_t capacity) {
  if (capacity >= text.size() + simdjson::SIMDJSON_PADDING)
    return simdjson::padded_string_view(text.data(), text.size(), capacity);
  thread_local std::string copy;
  copy.reserve(text.size() + simdjson::SIMDJSON_PADDING);
  copy.assign(text);
  return simdjson::padded_string_view(copy.data(), copy.size(), copy.capacity());
}

}  // namespace

ConnectivityFile read_connectivity_dom(std::string_view json, const std::string& source) {
  thread_local simdjson::dom::parser parser;  // kept from file to file: its buffers are reused
  return read_dom(detail::parse_json(parser, json, source), source);
}

Scan Scan::parse(std::string_view json, std::string name, const std::string& source) {
  return parse_padded(json, 0, std::move(name), source);
}

Scan Scan::parse_padded(std::string_view json, std::size_t capacity, std::string name,
                        const std::string& source) {
  thread_local simdjson::ondemand::parser on_demand;  // kept from file to file: its buffers are reused
  const simdjson::padded_string_view text = padded(json, capacity);
  std::optional<ConnectivityFile> fast = read_connectivity_on_demand(on_demand, text);
  if (!fast) fast = read_connectivity_dom(text, source);  // not the plain format, or not valid
  ConnectivityFile& file = *fast;
  const std::size_t n = file.ids.size();

  Scan scan;
  scan.name_ = std::move(name);
  scan.ids_ = std::move(file.ids);
  scan.id_slots_.assign(std::bit_ceil(2 * n + 1), 0);
  for (std::size_t v = 0; v < n; ++v)
    if (!scan.index_id(static_cast<VertexId>(v)))
      detail::fail(source, viewpoint_item(scan.ids_[v]), "duplicate viewpoint id");
  scan.included_ = std::move(file.included);
  scan.positions_ = std::move(file.positions);
  scan.positions_f32_.resize(n);
  for (std::size_t v = 0; v < n; ++v) scan.positions_f32_[v] = scan.positions_[v].cast<float>();
  scan.heights_ = std::move(file.heights);

  // Edges by the R2R rule: both endpoints included and unobstructed; the relation must be symmetric.
  scan.offsets_.assign(n + 1, 0);
  scan.adjacency_.reserve(file.open.size());
  scan.lengths_.reserve(file.open.size());
  for (std::size_t u = 0; u < n; ++u) {
    if (scan.included_[u]) {
      for (std::uint32_t k = file.open_offsets[u]; k < file.open_offsets[u + 1]; ++k) {
        const VertexId v = file.open[k];
        if (!scan.included_[v]) continue;
        if (u == v) detail::fail(source, viewpoint_item(scan.ids_[u]), "unobstructed to itself");
        if (!file.unobstructed[v * n + u])
          detail::fail(source, fmt::format("viewpoints {} -> {}", scan.ids_[u], scan.ids_[v]),
                       "asymmetric unobstructed (the navigation graph must be undirected)");
        scan.adjacency_.push_back(v);
        scan.lengths_.push_back(u < v ? r2r_edge_length(scan.positions_[u], scan.positions_[v])
                                      : r2r_edge_length(scan.positions_[v], scan.positions_[u]));
      }
    }
    scan.offsets_[u + 1] = static_cast<std::uint32_t>(scan.adjacency_.size());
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
  const PaddedText text(file);
  return parse_padded(text.view(), text.capacity(), std::move(name), file.string());
}

std::optional<VertexId> Scan::find(std::string_view viewpoint) const {
  const std::uint64_t slot = id_slots_[probe_ids(id_slots_, ids_, viewpoint)];
  if (slot == 0) return std::nullopt;
  return static_cast<VertexId>((slot & 0xffffffffu) - 1);
}

bool Scan::index_id(VertexId v) {
  std::uint64_t& slot = id_slots_[probe_ids(id_slots_, ids_, ids_[v])];
  if (slot != 0) return false;
  slot = (id_hash(ids_[v]) >> 32) << 32 | (std::uint64_t{v} + 1);
  return true;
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
