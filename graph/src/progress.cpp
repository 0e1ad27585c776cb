#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <avln/graph/progress.hpp>
#include <utility>

namespace avln::graph {

ProgressStyle progress_style(std::FILE* stream, bool quiet) {
  if (quiet) return ProgressStyle::quiet;
  return ::isatty(::fileno(stream)) ? ProgressStyle::line : ProgressStyle::log;
}

std::string format_duration(double seconds) {
  const auto s = static_cast<long long>(std::max(seconds, 0.0) + 0.5);
  return s >= 3600 ? fmt::format("{}h{:02}m", s / 3600, s / 60 % 60)
                   : fmt::format("{}m{:02}s", s / 60, s % 60);
}

Progress::Progress(std::ostream& out, ProgressStyle style, std::string label, std::size_t total,
                   double log_interval_s, std::size_t first)
    : out_(out),
      style_(style),
      label_(std::move(label)),
      total_(total),
      log_interval_s_(log_interval_s),
      first_(first),
      start_(std::chrono::steady_clock::now()),
      last_(start_),
      done_(first) {}

Progress::~Progress() {
  try {
    if (!finished_ && updated_) finish(detail_);
  } catch (...) {  // a destructor reports nothing
  }
}

std::string Progress::status(std::size_t done, const std::string& detail) const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = static_cast<double>(done - std::min(done, first_)) / std::max(elapsed, 1e-9);
  std::string text =
      total_ ? fmt::format("{} {}/{}", label_, done, total_) : fmt::format("{} {}", label_, done);
  text += fmt::format("  {:.2f}/s", rate);
  if (total_ && rate > 0)
    text += "  left " + format_duration(static_cast<double>(total_ - std::min(done, total_)) / rate);
  if (!detail.empty()) text += "  " + detail;
  return text;
}

void Progress::draw(const std::string& text) {
  if (style_ == ProgressStyle::line) {
    out_ << "\r\033[2K" << text << std::flush;
    drawn_ = true;
  } else {
    out_ << text << '\n' << std::flush;
    printed_ = {done_, detail_};
  }
}

void Progress::update(std::size_t done, const std::string& detail) {
  done_ = done;
  detail_ = detail;
  updated_ = true;
  if (style_ == ProgressStyle::quiet) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  const double interval = style_ == ProgressStyle::line ? 0.1 : log_interval_s_;
  if (since < interval && !(total_ && done >= total_)) return;
  last_ = now;
  draw(status(done, detail));
}

void Progress::note(const std::string& text) {
  if (style_ == ProgressStyle::quiet) return;
  if (style_ == ProgressStyle::line && drawn_) {
    out_ << "\r\033[2K" << text << '\n';
    draw(status(done_, detail_));
    return;
  }
  out_ << text << '\n' << std::flush;
}

void Progress::finish(const std::string& detail) {
  if (finished_) return;
  finished_ = true;
  if (style_ == ProgressStyle::quiet || !updated_) return;
  if (!detail.empty()) detail_ = detail;
  if (style_ == ProgressStyle::line) {
    out_ << "\r\033[2K" << status(done_, detail_) << '\n' << std::flush;
  } else if (printed_ != std::pair{done_, detail_}) {
    draw(status(done_, detail_));
  }
}

}  // namespace avln::graph
