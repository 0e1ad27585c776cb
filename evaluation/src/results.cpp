#include <fmt/format.h>

#include <avln/detail/json.hpp>
#include <avln/evaluation/error.hpp>
#include <avln/evaluation/results.hpp>
#include <avln/graph/io.hpp>

namespace avln::evaluation {
namespace {

graph::Trajectory parse_trajectory(simdjson::dom::element element, const std::string& source,
                                   const std::string& item) {
  const auto list = detail::array<Error>(element, source, item + ".trajectory");
  graph::Trajectory trajectory;
  std::size_t k = 0;
  for (auto entry : list) {
    const std::string at = fmt::format("{}.trajectory[{}]", item, k++);
    const auto pose = detail::array<Error>(entry, source, at);
    if (pose.size() != 3) detail::fail<Error>(source, at, "expected [viewpoint, heading, elevation]");
    graph::TrajectoryEntry out;
    out.viewpoint = detail::string<Error>(pose.at(0), source, at + "[0]");
    out.heading = detail::number<Error>(pose.at(1), source, at + "[1]");
    out.elevation = detail::number<Error>(pose.at(2), source, at + "[2]");
    trajectory.push_back(std::move(out));
  }
  return trajectory;
}

graph::EpisodeResult parse_list_entry(simdjson::dom::element element, std::size_t position,
                                      const std::string& source) {
  const std::string at = fmt::format("entry {}", position);
  const auto obj = detail::object<Error>(element, source, at);
  graph::EpisodeResult result;
  result.instr_id =
      detail::string<Error>(detail::field<Error>(obj, "instr_id", source, at), source, at + ".instr_id");
  const std::string item = "instr_id " + result.instr_id;
  result.trajectory = parse_trajectory(detail::field<Error>(obj, "trajectory", source, item), source, item);
  return result;
}

graph::EpisodeResult parse_dict_entry(std::string_view key, simdjson::dom::element value,
                                      const std::string& source) {
  graph::EpisodeResult result;
  result.instr_id = std::string(key);
  const std::string item = "instr_id " + result.instr_id;
  if (value.is_array()) {
    result.trajectory = parse_trajectory(value, source, item);
    return result;
  }
  const auto obj = detail::object<Error>(value, source, item);
  if (detail::has_field(obj, "instr_id")) {
    const auto inner = detail::string<Error>(detail::field<Error>(obj, "instr_id", source, item), source,
                                             item + ".instr_id");
    if (inner != result.instr_id) {
      detail::fail<Error>(source, item, fmt::format("key and instr_id '{}' differ", inner));
    }
  }
  result.trajectory = parse_trajectory(detail::field<Error>(obj, "trajectory", source, item), source, item);
  return result;
}

}  // namespace

std::vector<graph::EpisodeResult> parse_results(const std::string& json, const std::string& source) {
  simdjson::dom::parser parser;
  const auto root = detail::parse_json<Error>(parser, json, source);
  std::vector<graph::EpisodeResult> results;
  if (root.is_array()) {
    std::size_t position = 0;
    for (auto element : simdjson::dom::array(root))
      results.push_back(parse_list_entry(element, position++, source));
  } else if (root.is_object()) {
    for (auto [key, value] : simdjson::dom::object(root))
      results.push_back(parse_dict_entry(key, value, source));
  } else {
    detail::fail<Error>(source, "top level", "expected a list of results or a dict keyed by instr_id");
  }
  return results;
}

std::vector<graph::EpisodeResult> read_results(const std::filesystem::path& file) {
  return parse_results(graph::read_text_file(file), file.string());
}

std::string results_to_json(const std::vector<graph::EpisodeResult>& results) {
  detail::JsonWriter w;
  w.raw("[");
  for (std::size_t i = 0; i < results.size(); ++i) {
    w.raw(i ? ",\n" : "\n")
        .raw("{")
        .key("instr_id")
        .str(results[i].instr_id)
        .raw(", ")
        .key("trajectory")
        .raw("[");
    const auto& trajectory = results[i].trajectory;
    for (std::size_t k = 0; k < trajectory.size(); ++k) {
      w.raw(k ? ", [" : "[").str(trajectory[k].viewpoint).raw(", ");
      w.num(trajectory[k].heading).raw(", ").num(trajectory[k].elevation).raw("]");
    }
    w.raw("]}");
  }
  w.raw("\n]\n");
  return w.take();
}

void write_results(const std::filesystem::path& file, const std::vector<graph::EpisodeResult>& results) {
  graph::write_text_file_atomic(file, results_to_json(results));
}

}  // namespace avln::evaluation
