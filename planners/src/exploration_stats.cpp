#include <avln/detail/json.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/exploration_stats.hpp>

namespace avln::planners {
namespace {

double ratio(double a, double b) { return b > 0 ? a / b : 0.0; }
double ratio(std::size_t a, std::size_t b) { return ratio(static_cast<double>(a), static_cast<double>(b)); }

}  // namespace

double ExplorationStats::exploration_rate() const { return ratio(exploring_steps, navigation_steps); }
double ExplorationStats::direction_rate() const { return ratio(directions, offered_directions); }
double ExplorationStats::directions_per_exploring_step() const { return ratio(directions, exploring_steps); }
double ExplorationStats::steps_per_direction() const { return ratio(exploration_viewpoints, directions); }
double ExplorationStats::changed_rate() const { return ratio(changed, exploring_steps); }
double ExplorationStats::corrected_rate() const { return ratio(corrected, wrong_before); }
double ExplorationStats::broken_rate() const { return ratio(broken, right_before); }

std::string ExplorationStats::to_json() const {
  detail::JsonWriter w;
  w.raw("{").key("episodes").num(static_cast<double>(episodes));
  auto count = [&w](const char* key, std::size_t v) { w.raw(", ").key(key).num(static_cast<double>(v)); };
  auto value = [&w](const char* key, double v) { w.raw(", ").key(key).num(v); };
  count("navigation_steps", navigation_steps);
  count("exploring_steps", exploring_steps);
  count("offered_directions", offered_directions);
  count("directions", directions);
  count("exploration_viewpoints", exploration_viewpoints);
  w.raw(", ").key("length_histogram").raw("[");
  for (std::size_t s = 0; s < length_histogram.size(); ++s) {
    if (s) w.raw(", ");
    w.num(static_cast<double>(length_histogram[s]));
  }
  w.raw("]");
  count("changed", changed);
  count("wrong_before", wrong_before);
  count("corrected", corrected);
  count("right_before", right_before);
  count("broken", broken);
  value("exploration_rate", exploration_rate());
  value("direction_rate", direction_rate());
  value("directions_per_exploring_step", directions_per_exploring_step());
  value("steps_per_direction", steps_per_direction());
  value("changed_rate", changed_rate());
  value("corrected_rate", corrected_rate());
  value("broken_rate", broken_rate());
  value("tl", tl);
  value("navigation_tl", navigation_tl);
  value("exploration_tl", exploration_tl());
  count("successes", successes);
  value("tl_successes", tl_successes);
  value("tl_failures", tl_failures);
  w.raw("}");
  return w.take();
}

void ExplorationStats::print(std::FILE* out) const {
  std::fprintf(out, "exploration over %zu episodes, %zu navigation steps\n", episodes, navigation_steps);
  std::fprintf(out, "  %-40s %8.3f\n", "exploration rate (per step)", exploration_rate());
  std::fprintf(out, "  %-40s %8.3f\n", "exploration rate (per direction)", direction_rate());
  std::fprintf(out, "  %-40s %8.3f\n", "directions per exploring step", directions_per_exploring_step());
  std::fprintf(out, "  %-40s %8.3f\n", "steps per direction", steps_per_direction());
  std::fprintf(out, "  %-40s", "exploration lengths (1, 2, ...)");
  for (const std::size_t n : length_histogram) std::fprintf(out, " %zu", n);
  std::fprintf(out, "\n  %-40s %8.3f\n", "changed rate", changed_rate());
  std::fprintf(out, "  %-40s %8.3f\n", "P(right after | wrong before)", corrected_rate());
  std::fprintf(out, "  %-40s %8.3f\n", "P(wrong after | right before)", broken_rate());
  std::fprintf(out, "  %-40s %8.3f\n", "TL", tl);
  std::fprintf(out, "  %-40s %8.3f\n", "navigation TL", navigation_tl);
  std::fprintf(out, "  %-40s %8.3f\n", "exploration TL", exploration_tl());
  std::fprintf(out, "  %-40s %8.3f (%zu episodes)\n", "TL of successes", tl_successes, successes);
  std::fprintf(out, "  %-40s %8.3f (%zu episodes)\n", "TL of failures", tl_failures, episodes - successes);
}

ExplorationStats exploration_stats(std::span<const ActiveEpisode> runs,
                                   std::span<const graph::Episode> episodes, const graph::ScanSet& scans,
                                   double success_distance) {
  if (runs.size() != episodes.size())
    throw Error("", "exploration statistics",
                std::to_string(runs.size()) + " runs for " + std::to_string(episodes.size()) + " episodes");
  ExplorationStats s;
  s.episodes = runs.size();
  double tl_success = 0, tl_failure = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& run = runs[i];
    const auto& episode = episodes[i];
    if (!scans.contains(episode.scan))
      throw Error(scans.directory().string(), "episode " + episode.instr_id, "unknown scan " + episode.scan);
    const auto& scan = scans.scan(episode.scan);
    const auto& paths = scans.paths(episode.scan);
    for (const auto& step : run.steps) {
      ++s.navigation_steps;
      s.offered_directions += static_cast<std::size_t>(step.candidates);
      if (step.directions.empty()) continue;
      ++s.exploring_steps;
      s.directions += step.directions.size();
      for (const int length : step.lengths) {
        s.exploration_viewpoints += static_cast<std::size_t>(length);
        if (s.length_histogram.size() < static_cast<std::size_t>(length))
          s.length_histogram.resize(length, 0);
        ++s.length_histogram[length - 1];
      }
      if (step.best_after != step.best_before) ++s.changed;
      if (step.teacher < 0) continue;
      if (step.best_before == step.teacher) {
        ++s.right_before;
        if (step.best_after != step.teacher) ++s.broken;
      } else {
        ++s.wrong_before;
        if (step.best_after == step.teacher) ++s.corrected;
      }
    }
    const double tl = graph::geodesic_length(paths, run.walk);
    s.tl += tl;
    s.navigation_tl += graph::geodesic_length(paths, run.navigation_path);
    if (!episode.has_goal() || run.walk.empty()) continue;
    const auto goal = scan.find(episode.goal());
    if (!goal)
      throw Error(scan.name(), "episode " + episode.instr_id, "unknown goal viewpoint " + episode.goal());
    if (paths.distance(run.walk.back(), *goal) < success_distance) {
      ++s.successes;
      tl_success += tl;
    } else {
      tl_failure += tl;
    }
  }
  const double n = static_cast<double>(s.episodes);
  s.tl = ratio(s.tl, n);
  s.navigation_tl = ratio(s.navigation_tl, n);
  s.tl_successes = ratio(tl_success, static_cast<double>(s.successes));
  s.tl_failures = ratio(tl_failure, n - static_cast<double>(s.successes));
  return s;
}

}  // namespace avln::planners
