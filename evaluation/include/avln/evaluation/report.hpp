// JSON outputs of an evaluation: the per-episode list (like per_item_*.json.gz) and the aggregate
// object (like metrics_*.json), with shortest round-trip doubles.
// Usage: avln::evaluation::write_per_item("per_item.json.gz", evaluation.episodes);
//        std::string text = avln::evaluation::summary_to_json(evaluation.summary);
#pragma once

#include <avln/evaluation/evaluator.hpp>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace avln::evaluation {

// [{"instr_id", "ne", "oe", "tl", "sp", "steps", "ndtw", "cls"}, ...] in the given order.
std::string per_item_to_json(const std::vector<EpisodeMetrics>& episodes);
// {"num_scored", "success_rate", "oracle_success_rate", "nav_error", "oracle_error", "length", "steps",
//  "spl", "ndtw", "sdtw", "cls", "shortest_path_length_mean"}.
std::string summary_to_json(const Summary& summary);
// The one list of a Summary's means (every field but num_scored), in metrics-file order: the name in
// the metrics file and a label for tables (avln eval prints both from it).
struct SummaryField {
  std::string_view name;
  std::string_view label;
  double Summary::*value;
};
std::span<const SummaryField> summary_fields();
// The summary's means under their metrics-file names, in file order.
std::vector<std::pair<std::string_view, double>> summary_means(const Summary& summary);

// Atomic writes; a ".gz" path is gzip-compressed.
void write_per_item(const std::filesystem::path& file, const std::vector<EpisodeMetrics>& episodes);
void write_summary(const std::filesystem::path& file, const Summary& summary);

}  // namespace avln::evaluation
