// ActiveNavigator: navigation steps with exploration rounds, all episodes of a batch in lock-step.
#include <algorithm>
#include <avln/graph/memory_graph.hpp>
#include <avln/planners/active_navigator.hpp>
#include <avln/planners/error.hpp>
#include <cmath>
#include <string>

#include "exploration_rounds.hpp"
#include "navigation_episode.hpp"

namespace avln::planners {
namespace {

struct ActiveRun {
  detail::NavigationEpisode nav;
  ExplorationPlan plan;
  std::vector<NavigationStepRecord> records;
  bool stopped = false;
};

Walk mover_walk(Mover mover, const graph::Scan& scan, const ExplorationPlan& plan) {
  switch (mover) {
    case Mover::go_back:
      return go_back_walk(scan, plan);
    case Mover::released: {
      plan.validate(scan);
      graph::MemoryGraph memory(scan);
      for (const graph::VertexId v : plan.observations()) memory.observe(v);
      return released_lazy_rewrite(plan.raw_sequence(), memory);
    }
    case Mover::lazy:
      break;
  }
  plan.validate(scan);
  const Walk observed = plan.observations();
  return lazy_walk(scan, observed, plan.stop());
}

}  // namespace

double softmax_entropy(const Logits& logits) {
  const float top = logits.maxCoeff();
  if (!std::isfinite(top)) return 0;
  double total = 0, weighted = 0;
  for (int k = 0; k < logits.size(); ++k) {
    if (!std::isfinite(logits[k])) continue;
    const double x = double(logits[k]) - double(top);
    const double w = std::exp(x);
    total += w;
    weighted += w * x;
  }
  return std::log(total) - weighted / total;
}

EntropyThresholds EntropyThresholds::parse(const std::string& text, const std::string& option) {
  EntropyThresholds out;
  std::string list = text;
  if (list.size() >= 3 && list.ends_with("...")) {
    out.repeat_last = true;
    list.resize(list.size() - 3);
  }
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t comma = std::min(list.find(',', begin), list.size());
    const std::string item = list.substr(begin, comma - begin);
    std::size_t used = 0;
    double value = 0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = std::string::npos;
    }
    if (item.empty() || used != item.size() || !std::isfinite(value))
      throw Error(
          "", option,
          "entry " + std::to_string(out.values.size() + 1) + " \"" + item + "\" is not a finite number");
    out.values.push_back(value);
    begin = comma + 1;
  }
  return out;
}

void EntropyThresholds::require_steps(int steps, const std::string& option) const {
  if (values.empty()) throw Error("", option, "no thresholds");
  if (!repeat_last && static_cast<int>(values.size()) < steps)
    throw Error("", option,
                "no threshold for navigation step " + std::to_string(values.size()) + ": give " +
                    std::to_string(steps) +
                    " values (one per step up to the step limit), or end the list "
                    "with \"...\" to repeat the last");
}

double EntropyThresholds::at(int step) const {
  return values[std::min(static_cast<std::size_t>(step), values.size() - 1)];
}

ActiveNavigator::ActiveNavigator(const graph::ScanSet& scans, Scorer& scorer, ExplorationPolicy& explorer,
                                 ActiveOptions options, const ObservationSource* observations)
    : scans_(&scans),
      scorer_(&scorer),
      explorer_(&explorer),
      options_(std::move(options)),
      observations_(observations),
      rng_(options_.navigation.seed),
      exploration_rng_(options_.exploration_seed) {
  if ((scorer.needs_features() || explorer.needs_features()) && observations == nullptr)
    throw Error("", "active navigator",
                "the scorer or explorer needs features but no observation source was given");
  if (options_.max_exploration_steps < 1)
    throw Error("", "max exploration steps",
                std::to_string(options_.max_exploration_steps) + ": must be at least 1");
  if (options_.gate == ExplorationGate::entropy)
    options_.thresholds.require_steps(options_.navigation.max_steps, "entropy thresholds");
}

std::vector<ActiveEpisode> ActiveNavigator::run(std::span<const graph::Episode> episodes,
                                                ActiveNavigatorVisitor* visitor) {
  const ExplorationGate gate = options_.gate;
  const bool teacher_needed =
      options_.navigation.choice == Choice::teacher || gate == ExplorationGate::teacher ||
      (gate == ExplorationGate::learned && options_.exploration_choice == Choice::teacher);
  std::vector<ActiveRun> runs;
  runs.reserve(episodes.size());
  for (const auto& episode : episodes) {
    ActiveRun run{detail::start_episode(*scans_, episode, teacher_needed), {}, {}, false};
    run.plan.start = run.nav.state.viewpoint;
    runs.push_back(std::move(run));
  }

  scorer_->begin(episodes);
  const detail::BatchGuard scorer_batch([this] { scorer_->end(); });
  explorer_->begin_exploration(episodes);
  const detail::BatchGuard explorer_batch([this] { explorer_->end_exploration(); });
  const ObservationSource* nav_features = scorer_->needs_features() ? observations_ : nullptr;
  const ObservationSource* explore_features = explorer_->needs_features() ? observations_ : nullptr;
  const detail::ExplorationSettings settings{gate, options_.exploration_choice,
                                             options_.max_exploration_steps, &options_.thresholds};

  std::vector<StepObservation> observations;
  std::vector<Logits> logits;
  std::vector<int> actions;
  for (int step = 0;; ++step) {
    detail::observe_step(
        runs.size(), [&runs](std::size_t i) -> detail::NavigationEpisode& { return runs[i].nav; }, step,
        options_.navigation.max_steps, episodes, nav_features, visitor, observations);
    if (observations.empty()) break;

    logits.clear();
    scorer_->score(observations, logits);
    const std::string stage = "step " + std::to_string(step);
    detail::check_logits(observations, logits, stage, "scorer");
    std::vector<detail::StepExploration> entries(observations.size());
    for (std::size_t j = 0; j < observations.size(); ++j) {
      auto& run = runs[observations[j].slot];
      auto& entry = entries[j];
      entry.nav = &run.nav;
      entry.observation = &observations[j];
      entry.state = run.nav.state;
      entry.episode = &episodes[observations[j].slot];
      entry.step = step;
      entry.logits = logits[j];
      NavigationStepRecord record;
      record.viewpoint = run.nav.state.viewpoint;
      record.candidates = observations[j].stop_action();
      record.best_before = argmax_action(entry.logits);
      record.teacher = observations[j].teacher_action;
      run.records.push_back(std::move(record));
      run.plan.steps.emplace_back();
    }
    detail::run_exploration_rounds(entries, *explorer_, settings, exploration_rng_, explore_features, visitor,
                                   stage);

    // The navigation decision on the logits the exploration left.
    logits.resize(observations.size());
    actions.resize(observations.size());
    for (std::size_t j = 0; j < observations.size(); ++j) {
      auto& run = runs[observations[j].slot];
      logits[j] = std::move(entries[j].logits);
      for (auto& direction : entries[j].explored) {
        run.records.back().directions.push_back(direction.direction);
        run.records.back().lengths.push_back(static_cast<int>(direction.walk.size()));
        run.records.back().walks.push_back(direction.walk);
        run.plan.steps.back().explorations.push_back(std::move(direction.walk));
      }
      actions[j] =
          detail::choose_action(options_.navigation.choice, logits[j], observations[j].teacher_action, rng_);
      run.records.back().best_after = argmax_action(logits[j]);
      run.records.back().action = actions[j];
    }
    if (visitor) visitor->on_step(step, observations, logits, actions);

    for (std::size_t j = 0; j < observations.size(); ++j) {
      const std::size_t slot = observations[j].slot;
      auto& run = runs[slot];
      if (actions[j] == observations[j].stop_action()) {
        run.nav.running = false;
        run.stopped = true;
        if (visitor) visitor->on_end(slot, run.nav.state, true);
        continue;
      }
      const graph::SimState from = detail::move_episode(run.nav, run.nav.candidates[actions[j]]);
      run.plan.steps.back().next = run.nav.state.viewpoint;
      if (visitor) visitor->on_move(slot, from, run.nav.state);
    }
  }

  std::vector<ActiveEpisode> out;
  out.reserve(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    auto& run = runs[i];
    ActiveEpisode episode;
    if (!options_.count_stop_step_exploration && run.stopped && !run.plan.steps.empty())
      run.plan.steps.back().explorations.clear();
    const bool explored = std::any_of(run.plan.steps.begin(), run.plan.steps.end(),
                                      [](const NavigationStep& s) { return !s.explorations.empty(); });
    episode.walk = explored ? mover_walk(options_.mover, *run.nav.scan, run.plan) : run.nav.path;
    episode.result.instr_id = episodes[i].instr_id;
    episode.result.trajectory =
        explored ? walk_trajectory(run.nav.motion, *run.nav.paths, episode.walk, episodes[i].heading)
                 : std::move(run.nav.trajectory);
    episode.plan = std::move(run.plan);
    episode.navigation_path = std::move(run.nav.path);
    episode.steps = std::move(run.records);
    episode.stopped = run.stopped;
    out.push_back(std::move(episode));
  }
  return out;
}

std::vector<ActiveEpisode> ActiveNavigator::run_all(std::span<const graph::Episode> episodes,
                                                    std::size_t batch_size, ActiveNavigatorVisitor* visitor) {
  return detail::run_in_batches(episodes, batch_size,
                                [&](std::span<const graph::Episode> batch) { return run(batch, visitor); });
}

}  // namespace avln::planners
