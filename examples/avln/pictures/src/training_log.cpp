// Reading training logs (training_log.hpp).
#include <avln/detail/json.hpp>
#include <avln/graph/io.hpp>
#include <avln/pictures/training_log.hpp>
#include <set>
#include <sstream>

namespace avln::pictures {

std::vector<std::string> TrainingLog::validation_sets() const {
  std::set<std::string> names;
  for (const auto& e : entries)
    for (const auto& [set, v] : e.val) names.insert(set);
  return {names.begin(), names.end()};
}

TrainingLog read_training_log(const std::filesystem::path& path) {
  TrainingLog log;
  log.file = std::filesystem::is_directory(path) ? path / "log.jsonl" : path;
  const std::string file = log.file.string();
  auto folder = log.file.parent_path();
  log.name =
      folder.empty() ? std::filesystem::current_path().filename().string() : folder.filename().string();
  if (!std::filesystem::exists(log.file)) throw avln::Error(file, "", "log file not found");
  std::istringstream lines(graph::read_text_file(log.file));
  simdjson::dom::parser parser;
  std::string text;
  for (std::size_t number = 1; std::getline(lines, text); ++number) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string item = "line " + std::to_string(number);
    const auto root = detail::object<avln::Error>(
        detail::parse_json<avln::Error>(parser, text, file + ": " + item), file, item);
    LogEntry entry;
    entry.iteration = detail::integer<avln::Error>(detail::field<avln::Error>(root, "iteration", file, item),
                                                   file, item + ": iteration");
    entry.loss = detail::number<avln::Error>(detail::field<avln::Error>(root, "loss", file, item), file,
                                             item + ": loss");
    if (detail::has_field(root, "val")) {
      const auto val = detail::object<avln::Error>(root["val"], file, item + ": val");
      for (auto [name, value] : val) {
        const std::string where = item + ": val." + std::string(name);
        const auto set = detail::object<avln::Error>(value, file, where);
        entry.val[std::string(name)] = {
            detail::number<avln::Error>(detail::field<avln::Error>(set, "success_rate", file, where), file,
                                        where + ".success_rate"),
            detail::number<avln::Error>(detail::field<avln::Error>(set, "spl", file, where), file,
                                        where + ".spl")};
      }
    }
    log.entries.push_back(std::move(entry));
  }
  if (log.entries.empty()) throw avln::Error(file, "", "no log lines");
  return log;
}

}  // namespace avln::pictures
