// A training run's JSON-lines log (`avln train ... --out RUN` writes RUN/log.jsonl): one object per
// logged iteration with at least "iteration" and "loss", and every validation interval
// "val": {NAME: {"success_rate", "spl"}}. Other fields (imitation, a2c, it_per_s, ...) are ignored.
// Usage: auto log = avln::pictures::read_training_log("runs/follower/log.jsonl");
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace avln::pictures {

struct Validation {
  double success_rate = 0, spl = 0;
};

struct LogEntry {
  long long iteration = 0;
  double loss = 0;
  std::map<std::string, Validation> val;  // empty between validation intervals
};

struct TrainingLog {
  std::string name;  // the run folder's name (the folder holding log.jsonl)
  std::filesystem::path file;
  std::vector<LogEntry> entries;  // in file order

  // Validation set names, sorted.
  std::vector<std::string> validation_sets() const;
};

// `path` is the log file, or a run folder holding log.jsonl. Blank lines are skipped. Throws
// avln::Error(file, "line N", ...) for a line that is not a JSON object, or lacks an integer
// "iteration" or a number "loss", or whose "val" entries lack success_rate / spl; and
// avln::Error(file, "", ...) for an unreadable or empty log.
TrainingLog read_training_log(const std::filesystem::path& path);

}  // namespace avln::pictures
