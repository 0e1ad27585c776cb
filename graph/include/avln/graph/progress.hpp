// The one progress display of avln's long commands (training, route sampling, feature caches, reports):
// on a terminal a single line rewritten in place ("routes 12/90  3.1/s  left 0m25s  ..."), plain lines
// when the output is not a terminal (a log), nothing when quiet.
// Usage: avln::graph::Progress p(std::cerr, avln::graph::progress_style(stderr, quiet), "scans", 90);
//        for (...) p.update(++done);          // throttled: at most ~10 redraws / one log line per interval
//        p.note("validation SR 0.31");         // a line that stays
//        p.finish();
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <ostream>
#include <string>
#include <utility>

namespace avln::graph {

enum class ProgressStyle { line, log, quiet };

// quiet -> quiet; a terminal -> line; otherwise log.
ProgressStyle progress_style(std::FILE* stream, bool quiet);

// "0m07s", "12m40s", "2h05m".
std::string format_duration(double seconds);

class Progress {
 public:
  // `total` 0: unknown (no "left"). `log_interval_s`: the least time between two log lines (0: a line
  // for every update, for callers that throttle themselves). `first`: where a resumed count starts
  // (the rate counts from there).
  Progress(std::ostream& out, ProgressStyle style, std::string label, std::size_t total,
           double log_interval_s = 10.0, std::size_t first = 0);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // `done` of `total`, with `detail` after the counters; the rate is over the whole run.
  void update(std::size_t done, const std::string& detail = {});
  // A line that stays (printed above the updating line on a terminal); nothing when quiet.
  void note(const std::string& text);
  // The last state (with `detail` when given) unless a log line showed it already, and the end of the
  // updating line. Called by the destructor when not called before.
  void finish(const std::string& detail = {});

  // The text of the current state ("label done/total  rate/s  left ...  detail").
  std::string status(std::size_t done, const std::string& detail) const;

 private:
  void draw(const std::string& text);

  std::ostream& out_;
  ProgressStyle style_;
  std::string label_;
  std::size_t total_;
  double log_interval_s_;
  std::size_t first_;
  std::chrono::steady_clock::time_point start_, last_;
  std::size_t done_;
  std::string detail_;
  std::pair<std::size_t, std::string> printed_{static_cast<std::size_t>(-1), {}};
  bool drawn_ = false, finished_ = false, updated_ = false;
};

}  // namespace avln::graph
