#include <fmt/format.h>

#include <avln/detail/json.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/io.hpp>
#include <unordered_set>

namespace avln::graph {
namespace {

PathRecord parse_record(simdjson::dom::element element, std::size_t position, const std::string& source) {
  const std::string at = fmt::format("record {}", position);
  const auto obj = detail::object(element, source, at);
  PathRecord record;
  record.path_id = detail::integer(detail::field(obj, "path_id", source, at), source, at + ".path_id");
  const std::string item = fmt::format("path_id {}", record.path_id);
  record.scan = detail::string(detail::field(obj, "scan", source, item), source, item + ".scan");
  if (record.scan.empty()) detail::fail(source, item + ".scan", "empty scan name");
  const auto path = detail::array(detail::field(obj, "path", source, item), source, item + ".path");
  std::size_t k = 0;
  for (auto vp : path) {
    record.path.push_back(detail::string(vp, source, fmt::format("{}.path[{}]", item, k++)));
  }
  if (record.path.empty()) detail::fail(source, item + ".path", "empty path");
  record.heading = detail::number(detail::field(obj, "heading", source, item), source, item + ".heading");
  if (detail::has_field(obj, "distance")) {
    record.distance =
        detail::number(detail::field(obj, "distance", source, item), source, item + ".distance");
  }
  if (detail::has_field(obj, "instructions")) {
    const auto list =
        detail::array(detail::field(obj, "instructions", source, item), source, item + ".instructions");
    k = 0;
    for (auto text : list) {
      record.instructions.push_back(
          detail::string(text, source, fmt::format("{}.instructions[{}]", item, k++)));
    }
  }
  return record;
}

void expand(const PathRecord& record, std::vector<Episode>& out) {
  const std::size_t count = std::max<std::size_t>(record.instructions.size(), 1);
  for (std::size_t j = 0; j < count; ++j) {
    Episode ep;
    ep.instr_id = fmt::format("{}_{}", record.path_id, j);
    ep.path_id = record.path_id;
    ep.instruction_index = static_cast<int>(j);
    ep.scan = record.scan;
    ep.path = record.path;
    ep.heading = record.heading;
    if (j < record.instructions.size()) ep.instruction = record.instructions[j];
    out.push_back(std::move(ep));
  }
}

}  // namespace

Dataset Dataset::load(const std::filesystem::path& file) {
  return parse(read_text_file(file), file.string());
}

Dataset Dataset::parse(const std::string& json, const std::string& source) {
  simdjson::dom::parser parser;
  const auto root = detail::parse_json(parser, json, source);
  const auto list = detail::array(root, source, "top level");
  Dataset data;
  data.source_ = source;
  std::size_t position = 0;
  for (auto element : list) data.paths_.push_back(parse_record(element, position++, source));
  for (const auto& record : data.paths_) expand(record, data.episodes_);
  return data;
}

void Dataset::validate(const ScanSet& scans) const {
  for (const auto& record : paths_) {
    const std::string item = fmt::format("path_id {}", record.path_id);
    if (!scans.contains(record.scan)) throw Error(source_, item, fmt::format("unknown scan {}", record.scan));
    const Scan& scan = scans.scan(record.scan);
    std::vector<VertexId> vertices;
    for (const auto& vp : record.path) {
      const auto v = scan.find(vp);
      if (!v) throw Error(source_, item, fmt::format("unknown viewpoint {} in scan {}", vp, record.scan));
      if (!scan.is_node(*v)) {
        throw Error(source_, item, fmt::format("viewpoint {} is not a navigation graph node", vp));
      }
      vertices.push_back(*v);
    }
    for (std::size_t k = 1; k < vertices.size(); ++k) {
      if (vertices[k] != vertices[k - 1] && !scan.adjacent(vertices[k - 1], vertices[k])) {
        throw Error(
            source_, item,
            fmt::format("path viewpoints {} -> {} are not neighbours", record.path[k - 1], record.path[k]));
      }
    }
  }
}

std::vector<std::string> Dataset::scans() const {
  std::vector<std::string> names;
  std::unordered_set<std::string> seen;
  for (const auto& record : paths_) {
    if (seen.insert(record.scan).second) names.push_back(record.scan);
  }
  return names;
}

}  // namespace avln::graph
