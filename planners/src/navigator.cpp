#include <algorithm>
#include <avln/planners/error.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/planners/teacher.hpp>
#include <avln/planners/trajectory_entry.hpp>
#include <cmath>
#include <string>

#include "navigation_episode.hpp"

namespace avln::planners {
namespace detail {

std::string episode_item(const graph::Episode& episode) { return "episode " + episode.instr_id; }

NavigationEpisode start_episode(const graph::ScanSet& scans, const graph::Episode& episode, bool needs_goal) {
  if (!scans.contains(episode.scan))
    throw Error(scans.directory().string(), episode_item(episode), "unknown scan " + episode.scan);
  const auto& scan = scans.scan(episode.scan);
  if (episode.path.empty()) throw Error(scan.name(), episode_item(episode), "empty path");
  const auto start = scan.find(episode.start());
  if (!start) throw Error(scan.name(), episode_item(episode), "unknown start viewpoint " + episode.start());
  NavigationEpisode run{
      &scan, &scans.paths(episode.scan), graph::DiscreteMotion(scan), graph::kNoVertex, {}, {}, {}, {}, true};
  if (episode.has_goal()) {
    const auto goal = scan.find(episode.goal());
    if (!goal) throw Error(scan.name(), episode_item(episode), "unknown goal viewpoint " + episode.goal());
    run.goal = *goal;
  } else if (needs_goal) {
    throw Error(scan.name(), episode_item(episode), "teacher forcing needs an episode with a goal");
  }
  run.state = run.motion.new_episode(*start, episode.heading, 0.0);
  run.trajectory.push_back(trajectory_entry(scan, run.state));
  run.path.push_back(*start);
  return run;
}

graph::SimState move_episode(NavigationEpisode& run, const graph::Candidate& target) {
  const graph::SimState from = run.state;
  run.state = move_to_candidate(run.motion, run.state, target, run.trajectory);
  run.path.push_back(run.state.viewpoint);
  return from;
}

StepObservation observe(const NavigationEpisode& run, const graph::SimState& state,
                        const std::vector<graph::Candidate>& candidates, std::size_t slot,
                        const graph::Episode& episode, const ObservationSource* features) {
  StepObservation obs;
  obs.slot = slot;
  obs.episode = &episode;
  obs.scan = run.scan;
  obs.viewpoint = state.viewpoint;
  obs.heading = state.heading;
  obs.elevation = state.elevation;
  obs.view_index = state.view_index;
  obs.candidates = &candidates;
  obs.visited = &run.path;
  if (run.goal != graph::kNoVertex) {
    obs.teacher_action = static_cast<int>(
        Teacher(*run.scan, *run.paths).candidate_index(candidates, state.viewpoint, run.goal));
    obs.distance_to_goal = run.paths->distance(state.viewpoint, run.goal);
  }
  if (features) features->fill(obs);
  return obs;
}

void check_logits(std::span<const StepObservation> observations, std::span<const Logits> logits,
                  const std::string& stage, const std::string& who) {
  if (logits.size() != observations.size())
    throw Error("", stage,
                who + " returned " + std::to_string(logits.size()) + " logit vectors for " +
                    std::to_string(observations.size()) + " episodes");
  for (std::size_t j = 0; j < observations.size(); ++j) {
    const auto& obs = observations[j];
    if (logits[j].size() != obs.stop_action() + 1)
      throw Error(obs.scan->name(), episode_item(*obs.episode) + " " + stage,
                  who + " returned " + std::to_string(logits[j].size()) + " logits for " +
                      std::to_string(obs.stop_action() + 1) + " actions");
  }
}

int choose_action(Choice choice, const Logits& logits, int teacher, std::mt19937_64& rng) {
  switch (choice) {
    case Choice::teacher:
      return teacher;
    case Choice::sample:
      return sample_action(logits, rng);
    case Choice::argmax:
      break;
  }
  return argmax_action(logits);
}

}  // namespace detail

graph::SimState move_to_candidate(const graph::DiscreteMotion& motion, graph::SimState state,
                                  const graph::Candidate& target, graph::Trajectory& trajectory) {
  const auto& scan = motion.scan();
  const int row = target.point_id / graph::kHeadingCount;
  while (state.view_index / graph::kHeadingCount < row) {
    state = motion.make_action(state, 0, 0, 1);
    trajectory.push_back(trajectory_entry(scan, state));
  }
  while (state.view_index / graph::kHeadingCount > row) {
    state = motion.make_action(state, 0, 0, -1);
    trajectory.push_back(trajectory_entry(scan, state));
  }
  while (state.view_index != target.point_id) {
    state = motion.make_action(state, 0, 1, 0);
    trajectory.push_back(trajectory_entry(scan, state));
  }
  const auto nav = motion.navigable(state);
  if (target.nav_index <= 0 || static_cast<std::size_t>(target.nav_index) >= nav.size() ||
      nav[target.nav_index].viewpoint != target.viewpoint)
    throw Error(scan.name(), "viewpoint " + scan.viewpoint_id(target.viewpoint),
                "candidate not navigable at index " + std::to_string(target.nav_index) + " of view " +
                    std::to_string(target.point_id));
  state = motion.make_action(state, target.nav_index, 0, 0);
  trajectory.push_back(trajectory_entry(scan, state));
  return state;
}

int argmax_action(const Logits& logits) {
  int best = 0;
  for (int k = 1; k < logits.size(); ++k)
    if (logits[k] > logits[best]) best = k;
  return best;
}

int sample_action(const Logits& logits, std::mt19937_64& rng) {
  const float top = logits.maxCoeff();
  std::vector<double> weights(static_cast<std::size_t>(logits.size()));
  double total = 0;
  for (int k = 0; k < logits.size(); ++k) total += weights[k] = std::exp(double(logits[k]) - double(top));
  double u = uniform01(rng) * total;
  int last = 0;
  for (int k = 0; k < logits.size(); ++k) {
    if (weights[k] <= 0) continue;
    last = k;
    if (u < weights[k]) return k;
    u -= weights[k];
  }
  return last;
}

Navigator::Navigator(const graph::ScanSet& scans, Scorer& scorer, Options options,
                     const ObservationSource* observations)
    : scans_(&scans), scorer_(&scorer), options_(options), observations_(observations), rng_(options.seed) {
  if (scorer.needs_features() && observations == nullptr)
    throw Error("", "navigator", "the scorer needs features but no observation source was given");
}

std::vector<graph::EpisodeResult> Navigator::run(std::span<const graph::Episode> episodes,
                                                 NavigatorVisitor* visitor) {
  std::vector<detail::NavigationEpisode> runs;
  runs.reserve(episodes.size());
  for (const auto& episode : episodes)
    runs.push_back(detail::start_episode(*scans_, episode, options_.choice == Choice::teacher));

  scorer_->begin(episodes);
  const detail::BatchGuard batch([this] { scorer_->end(); });
  const ObservationSource* features = scorer_->needs_features() ? observations_ : nullptr;
  std::vector<StepObservation> observations;
  std::vector<Logits> logits;
  std::vector<int> actions;
  for (int step = 0;; ++step) {
    detail::observe_step(
        runs.size(), [&runs](std::size_t i) -> detail::NavigationEpisode& { return runs[i]; }, step,
        options_.max_steps, episodes, features, visitor, observations);
    if (observations.empty()) break;

    logits.clear();
    scorer_->score(observations, logits);
    detail::check_logits(observations, logits, "step " + std::to_string(step), "scorer");
    actions.resize(observations.size());
    for (std::size_t j = 0; j < observations.size(); ++j)
      actions[j] = detail::choose_action(options_.choice, logits[j], observations[j].teacher_action, rng_);
    if (visitor) visitor->on_step(step, observations, logits, actions);

    for (std::size_t j = 0; j < observations.size(); ++j) {
      auto& run = runs[observations[j].slot];
      if (actions[j] == observations[j].stop_action()) {
        run.running = false;
        if (visitor) visitor->on_end(observations[j].slot, run.state, true);
        continue;
      }
      const graph::SimState from = detail::move_episode(run, run.candidates[actions[j]]);
      if (visitor) visitor->on_move(observations[j].slot, from, run.state);
    }
  }

  std::vector<graph::EpisodeResult> results;
  results.reserve(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i)
    results.push_back({episodes[i].instr_id, std::move(runs[i].trajectory)});
  return results;
}

std::vector<graph::EpisodeResult> Navigator::run_all(std::span<const graph::Episode> episodes,
                                                     std::size_t batch_size, NavigatorVisitor* visitor) {
  return detail::run_in_batches(episodes, batch_size,
                                [&](std::span<const graph::Episode> batch) { return run(batch, visitor); });
}

}  // namespace avln::planners
