#include <avln/detail/json.hpp>
#include <avln/evaluation/report.hpp>
#include <avln/graph/io.hpp>

namespace avln::evaluation {

std::string per_item_to_json(const std::vector<EpisodeMetrics>& episodes) {
  detail::JsonWriter w;
  w.raw("[");
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    const auto& e = episodes[i];
    w.raw(i ? ",\n{\n" : "\n{\n").key("instr_id").str(e.instr_id);
    w.raw(",\n").key("ne").num(e.ne).raw(",\n").key("oe").num(e.oe);
    w.raw(",\n").key("tl").num(e.tl).raw(",\n").key("sp").num(e.sp);
    w.raw(",\n").key("steps").num(e.steps).raw(",\n").key("ndtw").num(e.ndtw);
    w.raw(",\n").key("cls").num(e.cls).raw("\n}");
  }
  w.raw("\n]");
  return w.take();
}

namespace {

constexpr SummaryField kSummaryFields[] = {
    {"success_rate", "success rate (SR)", &Summary::success_rate},
    {"oracle_success_rate", "oracle success rate (OSR)", &Summary::oracle_success_rate},
    {"nav_error", "navigation error (NE, m)", &Summary::nav_error},
    {"oracle_error", "oracle error (m)", &Summary::oracle_error},
    {"length", "trajectory length (TL, m)", &Summary::length},
    {"steps", "steps", &Summary::steps},
    {"spl", "SPL", &Summary::spl},
    {"ndtw", "nDTW", &Summary::ndtw},
    {"sdtw", "SDTW", &Summary::sdtw},
    {"cls", "CLS", &Summary::cls},
    {"shortest_path_length_mean", "shortest path length (m)", &Summary::shortest_path_length_mean},
};

}  // namespace

std::span<const SummaryField> summary_fields() { return kSummaryFields; }

std::vector<std::pair<std::string_view, double>> summary_means(const Summary& s) {
  std::vector<std::pair<std::string_view, double>> means;
  for (const auto& field : summary_fields()) means.emplace_back(field.name, s.*field.value);
  return means;
}

std::string summary_to_json(const Summary& s) {
  detail::JsonWriter w;
  w.raw("{\n ").key("num_scored").num(s.num_scored);
  for (const auto& [name, value] : summary_means(s)) w.raw(",\n ").key(name).num(value);
  w.raw("\n}");
  return w.take();
}

void write_per_item(const std::filesystem::path& file, const std::vector<EpisodeMetrics>& episodes) {
  graph::write_text_file_atomic(file, per_item_to_json(episodes));
}

void write_summary(const std::filesystem::path& file, const Summary& summary) {
  graph::write_text_file_atomic(file, summary_to_json(summary));
}

}  // namespace avln::evaluation
