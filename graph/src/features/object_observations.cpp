#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <avln/detail/json.hpp>
#include <avln/detail/parallel_for.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/features/object_observations.hpp>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "row_key.hpp"

namespace avln::graph {
namespace {

// Entry positions (view * dim + dimension) are 32-bit.
constexpr std::size_t kMaxDim = std::numeric_limits<std::uint32_t>::max() / kViewCount;

using ObjectEntry = ObjectObservations::Entry;

// One object of one viewpoint file: its distinct words and the area fraction of its box in each view.
struct RawObject {
  std::vector<std::string> words;
  std::vector<std::pair<int, double>> views;  // (view, w*h / image area)
};

std::vector<std::string> split_words(std::string_view name) {
  std::vector<std::string> words;
  while (!name.empty()) {
    const std::size_t cut = std::min(name.find('#'), name.size());
    std::string word(name.substr(0, cut));
    if (!word.empty() && std::find(words.begin(), words.end(), word) == words.end()) words.push_back(word);
    name.remove_prefix(std::min(cut + 1, name.size()));
  }
  return words;
}

RawObject parse_object(simdjson::dom::element value, const std::string& file, const std::string& item) {
  const auto obj = detail::object(value, file, item);
  RawObject out;
  const std::string name = detail::string(detail::field(obj, "name", file, item), file, item + ".name");
  out.words = split_words(name);
  if (out.words.empty()) detail::fail(file, item + ".name", "empty object name");
  const auto views =
      detail::array(detail::field(obj, "visible_pos", file, item), file, item + ".visible_pos");
  const auto boxes = detail::array(detail::field(obj, "bbox2d", file, item), file, item + ".bbox2d");
  if (views.size() != boxes.size())
    detail::fail(file, item,
                 fmt::format("visible_pos has {} views but bbox2d {} boxes", views.size(), boxes.size()));
  std::size_t k = 0;
  std::int64_t previous = -1;
  auto box_it = boxes.begin();
  for (simdjson::dom::element view_e : views) {
    // Item names are formatted only on failure: this loop runs ~140,000 times over the real folder.
    auto view_item = [&] { return fmt::format("{}.visible_pos[{}]", item, k); };
    auto box_item = [&] { return fmt::format("{}.bbox2d[{}]", item, k); };
    std::int64_t view = 0;
    if (view_e.get(view)) detail::fail(file, view_item(), "expected an integer");
    if (view < 0 || view >= kViewCount)
      detail::fail(file, view_item(), fmt::format("view {} outside 0..35", view));
    if (view <= previous) detail::fail(file, view_item(), "views not strictly ascending");
    previous = view;
    simdjson::dom::array box;
    if ((*box_it).get(box)) detail::fail(file, box_item(), "expected a JSON array");
    if (box.size() != 4)
      detail::fail(file, box_item(), fmt::format("box has {} numbers, expected 4", box.size()));
    std::int64_t xywh[4];
    std::size_t i = 0;
    for (simdjson::dom::element n : box) {
      if (n.get(xywh[i++])) detail::fail(file, box_item(), "expected integers");
    }
    const auto [x, y, w, h] = xywh;
    if (w <= 0 || h <= 0 || x < 0 || y < 0 || x + w > kBoxImageWidth || y + h > kBoxImageHeight)
      detail::fail(file, box_item(),
                   fmt::format("box [{}, {}, {}, {}] outside the {}x{} image", x, y, w, h, kBoxImageWidth,
                               kBoxImageHeight));
    out.views.emplace_back(static_cast<int>(view),
                           static_cast<double>(w * h) / (double(kBoxImageWidth) * double(kBoxImageHeight)));
    ++box_it;
    ++k;
  }
  return out;
}

// Reads a whole file into `buffer` (reused across files, with simdjson's padding): open, fstat, read,
// close, the fewest system calls for 10,567 small files. Returns the file size.
std::size_t read_padded(const std::string& file, std::vector<char>& buffer) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) detail::fail(file, "", fmt::format("cannot open file ({})", std::strerror(errno)));
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    ::close(fd);
    detail::fail(file, "", "cannot stat file");
  }
  const auto size = static_cast<std::size_t>(info.st_size);
  if (buffer.size() < size + simdjson::SIMDJSON_PADDING) buffer.resize(size + simdjson::SIMDJSON_PADDING);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t got = ::read(fd, buffer.data() + done, size - done);
    if (got <= 0) {
      ::close(fd);
      detail::fail(file, "", "read error");
    }
    done += static_cast<std::size_t>(got);
  }
  ::close(fd);
  return size;
}

std::vector<RawObject> parse_file(simdjson::dom::parser& parser, std::vector<char>& buffer,
                                  const std::filesystem::path& path, const std::string& viewpoint) {
  const std::string file = path.string();
  const std::size_t size = read_padded(file, buffer);
  simdjson::dom::element root;
  if (auto error = parser.parse(buffer.data(), size, false).get(root))
    detail::fail(file, "", std::string("not valid JSON (") + simdjson::error_message(error) + ")");
  const auto top = detail::object(root, file, "");
  if (top.size() != 1)
    detail::fail(file, "", fmt::format("{} top-level keys, expected 1 (the viewpoint id)", top.size()));
  const auto [key, objects] = *top.begin();
  if (key != viewpoint)
    detail::fail(file, fmt::format("viewpoint {}", key),
                 fmt::format("top-level key does not match the file's viewpoint {}", viewpoint));
  std::vector<RawObject> out;
  const std::string where = "viewpoint " + viewpoint;
  for (auto [id, value] : detail::object(objects, file, where))
    out.push_back(parse_object(value, file, fmt::format("{} object {}", where, std::string_view(id))));
  return out;
}

std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 1469598103934665603ull;
  for (char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

std::vector<std::string> count_vocabulary(const std::vector<std::vector<RawObject>>& parsed,
                                          std::size_t min_count) {
  std::map<std::string, std::size_t, std::less<>> counts;
  for (const auto& objects : parsed)
    for (const RawObject& object : objects)
      for (const std::string& word : object.words) ++counts[word];
  std::vector<std::pair<std::string, std::size_t>> kept;
  for (auto& [word, count] : counts)
    if (count >= min_count) kept.emplace_back(word, count);
  std::stable_sort(kept.begin(), kept.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  std::vector<std::string> out;
  out.reserve(kept.size());
  for (auto& entry : kept) out.push_back(std::move(entry.first));
  return out;
}

// Appends the non-zero (position, value) entries of one viewpoint, position = view * dim + dimension.
template <class Dimension>
void encode_row(const std::vector<RawObject>& objects, const Dimension& dimension,
                const ObjectEncoding& encoding, std::size_t dim, std::vector<ObjectEntry>& entries) {
  std::map<std::uint32_t, double> values;  // sorted by position, so each view's entries are contiguous
  for (const RawObject& object : objects) {
    for (const std::string& word : object.words) {
      const std::int64_t d = dimension(word);
      if (d < 0) continue;
      for (const auto& [view, area] : object.views) {
        double& value = values[static_cast<std::uint32_t>(static_cast<std::size_t>(view) * dim + d)];
        value = encoding.weight == ObjectWeight::binary ? 1.0 : value + area;
      }
    }
  }
  auto it = values.begin();
  while (it != values.end()) {
    const std::size_t view = it->first / dim;
    auto end = it;
    double l1 = 0, l2 = 0;
    for (; end != values.end() && end->first / dim == view; ++end) {
      l1 += std::fabs(end->second);
      l2 += end->second * end->second;
    }
    const double scale = encoding.normalisation == Normalisation::l1   ? 1.0 / l1
                         : encoding.normalisation == Normalisation::l2 ? 1.0 / std::sqrt(l2)
                                                                       : 1.0;
    for (; it != end; ++it) entries.push_back({it->first, static_cast<float>(it->second * scale)});
  }
}

}  // namespace

ObjectObservations ObjectObservations::load(const std::filesystem::path& dir, const ScanSet& scans,
                                            const ObjectEncoding& encoding) {
  ObjectObservations out;
  out.dir_ = dir;
  const std::string dir_name = dir.string();
  struct Row {
    const Scan* scan;
    VertexId vertex;
  };
  std::vector<Row> rows;
  for (std::size_t s = 0; s < scans.size(); ++s) {
    const Scan& scan = scans.scan_at(s);
    for (VertexId v = 0; v < scan.size(); ++v) {
      if (!scan.included(v)) continue;
      out.rows_.emplace(feature_row_key(scan.name(), scan.viewpoint_id(v)), rows.size());
      rows.push_back({&scan, v});
    }
  }

  std::error_code ec;
  std::filesystem::directory_iterator listing(dir, ec);
  if (ec) throw Error(dir_name, "", "cannot list folder (" + ec.message() + ")");
  std::vector<std::filesystem::path> files(rows.size());
  for (const auto& entry : listing) {
    const std::filesystem::path& path = entry.path();
    if (path.extension() != ".json") continue;
    const std::string stem = path.stem().string();
    const std::size_t cut = stem.find('_');
    if (cut == std::string::npos || !scans.contains(stem.substr(0, cut))) continue;
    const auto found = out.rows_.find(feature_row_key(stem.substr(0, cut), stem.substr(cut + 1)));
    if (found == out.rows_.end())
      throw Error(path.string(), "viewpoint " + stem.substr(cut + 1),
                  "not an included viewpoint of scan " + stem.substr(0, cut));
    files[found->second] = path;
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (!files[r].empty()) continue;
    if (!encoding.allow_missing)
      throw Error(dir_name,
                  fmt::format("scan {} viewpoint {}", rows[r].scan->name(),
                              rows[r].scan->viewpoint_id(rows[r].vertex)),
                  "no object annotation file");
    ++out.missing_;
  }

  std::vector<std::vector<RawObject>> parsed(rows.size());
  detail::parallel_for<simdjson::dom::parser, std::vector<char>>(
      rows.size(), encoding.threads,
      [&](simdjson::dom::parser& parser, std::vector<char>& buffer, std::size_t r) {
        if (!files[r].empty())
          parsed[r] = parse_file(parser, buffer, files[r], rows[r].scan->viewpoint_id(rows[r].vertex));
      });

  std::unordered_map<std::string_view, std::uint32_t> dimension_of;
  if (encoding.hash_dims > 0) {
    if (encoding.hash_dims > kMaxDim)
      throw Error("ObjectEncoding.hash_dims", "",
                  fmt::format("{} exceeds the maximum {}", encoding.hash_dims, kMaxDim));
    out.dim_ = encoding.hash_dims;
  } else {
    out.vocabulary_ =
        encoding.vocabulary.empty() ? count_vocabulary(parsed, encoding.min_count) : encoding.vocabulary;
    for (std::size_t d = 0; d < out.vocabulary_.size(); ++d) {
      if (!dimension_of.emplace(out.vocabulary_[d], static_cast<std::uint32_t>(d)).second)
        throw Error("ObjectEncoding.vocabulary", "word '" + out.vocabulary_[d] + "'", "appears twice");
    }
    out.dim_ = out.vocabulary_.size();
    if (out.dim_ > kMaxDim)
      throw Error("ObjectEncoding.vocabulary", "",
                  fmt::format("{} words exceed the maximum {}", out.dim_, kMaxDim));
  }
  auto dimension = [&](const std::string& word) -> std::int64_t {
    if (encoding.hash_dims > 0) return static_cast<std::int64_t>(fnv1a(word) % encoding.hash_dims);
    const auto found = dimension_of.find(word);
    return found == dimension_of.end() ? std::int64_t{-1} : std::int64_t{found->second};
  };

  for (const auto& objects : parsed) {
    encode_row(objects, dimension, encoding, out.dim_, out.entries_);
    out.row_offsets_.push_back(out.entries_.size());
  }
  return out;
}

std::size_t ObjectObservations::row(std::string_view scan, std::string_view viewpoint) const {
  const auto found = rows_.find(feature_row_key(scan, viewpoint));
  if (found == rows_.end())
    throw Error(dir_.string(), fmt::format("scan {} viewpoint {}", scan, viewpoint),
                "no object observations");
  return found->second;
}

bool ObjectObservations::has(std::string_view scan, std::string_view viewpoint) const {
  return rows_.contains(feature_row_key(scan, viewpoint));
}

void ObjectObservations::copy_views(std::string_view scan, std::string_view viewpoint,
                                    std::span<float> out) const {
  const std::size_t r = row(scan, viewpoint);
  if (out.size() != kViewCount * dim_)
    throw Error(dir_.string(), fmt::format("scan {} viewpoint {}", scan, viewpoint),
                fmt::format("output buffer has {} floats, expected {}", out.size(), kViewCount * dim_));
  std::fill(out.begin(), out.end(), 0.0f);
  for (std::size_t e = row_offsets_[r]; e < row_offsets_[r + 1]; ++e)
    out[entries_[e].position] = entries_[e].value;
}

}  // namespace avln::graph
