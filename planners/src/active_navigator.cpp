// ActiveNavigator: navigation steps with exploration rounds, all episodes of a batch in lock-step.
#include <algorithm>
#include <avln/graph/memory_graph.hpp>
#include <avln/planners/active_navigator.hpp>
#include <avln/planners/error.hpp>
#include <cmath>
#include <string>

#include "navigation_episode.hpp"

namespace avln::planners {
namespace {

// An episode's direction in progress: the explorer's body, away from the navigation viewpoint.
struct Exploration {
  int direction = -1;
  int step = 0;  // exploration viewpoints reached
  graph::SimState state;
  std::vector<graph::Candidate> candidates;
  Walk walk;
  bool on_teacher_path = false;
};

struct ActiveRun {
  detail::NavigationEpisode nav;
  ExplorationPlan plan;
  std::vector<NavigationStepRecord> records;
  bool stopped = false;
  // This navigation step.
  Logits logits;
  std::vector<bool> explored;
  bool deciding = false;
  Exploration exploration;
};

// The best unexplored direction by `logits` (STOP excluded), or K when every direction is explored.
int best_unexplored(const Logits& logits, const std::vector<bool>& explored) {
  const int k = static_cast<int>(explored.size());
  int best = k;
  for (int d = 0; d < k; ++d)
    if (!explored[d] && (best == k || logits[d] > logits[best])) best = d;
  return best;
}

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
    ActiveRun run{detail::start_episode(*scans_, episode, teacher_needed), {}, {}, false, {}, {}, false, {}};
    run.plan.start = run.nav.state.viewpoint;
    runs.push_back(std::move(run));
  }

  scorer_->begin(episodes);
  const detail::BatchGuard scorer_batch([this] { scorer_->end(); });
  explorer_->begin_exploration(episodes);
  const detail::BatchGuard explorer_batch([this] { explorer_->end_exploration(); });
  const ObservationSource* nav_features = scorer_->needs_features() ? observations_ : nullptr;
  const ObservationSource* explore_features = explorer_->needs_features() ? observations_ : nullptr;
  const int max_s = options_.max_exploration_steps;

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
    std::vector<std::size_t> position(runs.size(), 0);  // slot -> index in observations
    for (std::size_t j = 0; j < observations.size(); ++j) {
      auto& run = runs[observations[j].slot];
      position[observations[j].slot] = j;
      run.logits = logits[j];
      const int k = observations[j].stop_action();
      run.explored.assign(static_cast<std::size_t>(k), false);
      run.deciding = gate != ExplorationGate::never && k > 0;
      NavigationStepRecord record;
      record.viewpoint = run.nav.state.viewpoint;
      record.candidates = k;
      record.best_before = argmax_action(run.logits);
      record.teacher = observations[j].teacher_action;
      run.records.push_back(std::move(record));
      run.plan.steps.emplace_back();
    }

    // Exploration rounds.
    for (int round = 0;; ++round) {
      // 1. Where to explore.
      std::vector<std::size_t> deciding;
      for (const auto& obs : observations)
        if (runs[obs.slot].deciding) deciding.push_back(obs.slot);
      if (deciding.empty()) break;
      std::vector<int> choices(deciding.size(), 0);
      if (gate == ExplorationGate::learned) {
        std::vector<DirectionQuery> queries;
        for (const std::size_t slot : deciding) {
          const auto& run = runs[slot];
          const auto& obs = observations[position[slot]];
          DirectionQuery q;
          q.navigation = &obs;
          q.navigation_logits = &run.logits;
          q.explored = &run.explored;
          q.step = step;
          q.round = round;
          if (obs.teacher_action >= 0)
            q.teacher_action = obs.teacher_action < obs.stop_action() && !run.explored[obs.teacher_action]
                                   ? obs.teacher_action
                                   : obs.stop_action();
          queries.push_back(q);
        }
        std::vector<Logits> where;
        explorer_->where(queries, where);
        if (where.size() != queries.size())
          throw Error("", stage + " round " + std::to_string(round) + " explorer",
                      "where() returned " + std::to_string(where.size()) + " logit vectors for " +
                          std::to_string(queries.size()) + " episodes");
        for (std::size_t j = 0; j < queries.size(); ++j) {
          const auto& run = runs[deciding[j]];
          const int k = static_cast<int>(run.explored.size());
          if (where[j].size() != k + 1)
            throw Error(run.nav.scan->name(),
                        detail::episode_item(episodes[deciding[j]]) + " " + stage + " explorer where()",
                        "returned " + std::to_string(where[j].size()) + " logits for " +
                            std::to_string(k + 1) + " choices");
          for (int d = 0; d < k; ++d)
            if (run.explored[d]) where[j][d] = kMaskedLogit;
          choices[j] = detail::choose_action(options_.exploration_choice, where[j], queries[j].teacher_action,
                                             exploration_rng_);
        }
        if (visitor) visitor->on_where(queries, where, choices);
      } else {
        for (std::size_t j = 0; j < deciding.size(); ++j) {
          const auto& run = runs[deciding[j]];
          const auto& obs = observations[position[deciding[j]]];
          const int k = static_cast<int>(run.explored.size());
          switch (gate) {
            case ExplorationGate::all:
              choices[j] = best_unexplored(run.logits, run.explored);
              break;
            case ExplorationGate::entropy:
              choices[j] = softmax_entropy(run.logits) > options_.thresholds.at(step)
                               ? best_unexplored(run.logits, run.explored)
                               : k;
              break;
            case ExplorationGate::teacher:
              choices[j] = round == 0 ? obs.teacher_action : k;
              break;
            case ExplorationGate::learned:
            case ExplorationGate::never:
              choices[j] = k;
              break;
          }
        }
      }

      // 2. Start the chosen directions: the explorer moves through candidate k.
      std::vector<std::size_t> exploring;
      for (std::size_t j = 0; j < deciding.size(); ++j) {
        auto& run = runs[deciding[j]];
        const int k = static_cast<int>(run.explored.size());
        if (choices[j] < 0 || choices[j] >= k) {
          run.deciding = false;
          continue;
        }
        const int direction = choices[j];
        run.explored[direction] = true;
        auto& e = run.exploration;
        e = Exploration{};
        e.direction = direction;
        e.step = 1;
        graph::Trajectory scratch;
        e.state = move_to_candidate(run.nav.motion, run.nav.state, run.nav.candidates[direction], scratch);
        e.walk.push_back(e.state.viewpoint);
        e.on_teacher_path = direction == observations[position[deciding[j]]].teacher_action;
        exploring.push_back(deciding[j]);
      }
      if (exploring.empty()) continue;  // every decider chose STOP: the next round finds none

      // 3. Lock-step exploration walks.
      std::vector<DirectionEnd> ends;
      std::vector<std::size_t> walking = exploring;
      while (!walking.empty()) {
        std::vector<ExplorationQuery> queries;
        for (const std::size_t slot : walking) {
          auto& run = runs[slot];
          auto& e = run.exploration;
          e.candidates = graph::panorama_candidates(*run.nav.scan, e.state.viewpoint, e.state.view_index);
          ExplorationQuery q;
          q.observation =
              detail::observe(run.nav, e.state, e.candidates, slot, episodes[slot], explore_features);
          q.direction = e.direction;
          q.step = e.step;
          q.last = e.step == max_s;
          q.on_teacher_path = e.on_teacher_path;
          queries.push_back(std::move(q));
        }
        std::vector<Logits> explore;
        explorer_->explore(queries, explore);
        if (explore.size() != queries.size())
          throw Error("", stage + " explorer explore()",
                      "returned " + std::to_string(explore.size()) + " logit vectors for " +
                          std::to_string(queries.size()) + " episodes");
        for (std::size_t j = 0; j < queries.size(); ++j)
          detail::check_logits({&queries[j].observation, 1}, {&explore[j], 1}, stage, "explorer explore()");
        std::vector<int> moves(queries.size());
        for (std::size_t j = 0; j < queries.size(); ++j) {
          const auto& obs = queries[j].observation;
          const Choice choice =
              gate == ExplorationGate::teacher ? Choice::teacher : options_.exploration_choice;
          moves[j] = detail::choose_action(choice, explore[j], obs.teacher_action, exploration_rng_);
        }
        if (visitor) visitor->on_explore(queries, explore, moves);
        std::vector<std::size_t> still;
        for (std::size_t j = 0; j < queries.size(); ++j) {
          const std::size_t slot = walking[j];
          auto& run = runs[slot];
          auto& e = run.exploration;
          const auto& obs = queries[j].observation;
          if (queries[j].last || moves[j] < 0 || moves[j] >= obs.stop_action()) {
            ends.push_back({slot, e.direction, e.step});
            continue;
          }
          e.on_teacher_path = e.on_teacher_path && moves[j] == obs.teacher_action;
          graph::Trajectory scratch;
          e.state = move_to_candidate(run.nav.motion, e.state, e.candidates[moves[j]], scratch);
          e.walk.push_back(e.state.viewpoint);
          ++e.step;
          still.push_back(slot);
        }
        walking = std::move(still);
      }

      // 4. Fold what was gathered into the navigation logits.
      std::sort(ends.begin(), ends.end(),
                [](const DirectionEnd& a, const DirectionEnd& b) { return a.slot < b.slot; });
      std::vector<Logits> before;
      std::vector<Logits*> targets;
      for (const auto& end : ends) {
        before.push_back(runs[end.slot].logits);
        targets.push_back(&runs[end.slot].logits);
      }
      explorer_->fold(ends, targets);
      std::vector<Logits> after;
      for (std::size_t j = 0; j < ends.size(); ++j) {
        auto& run = runs[ends[j].slot];
        if (run.logits.size() != before[j].size())
          throw Error(run.nav.scan->name(),
                      detail::episode_item(episodes[ends[j].slot]) + " " + stage + " explorer fold()",
                      "changed the number of navigation logits from " + std::to_string(before[j].size()) +
                          " to " + std::to_string(run.logits.size()));
        after.push_back(run.logits);
        auto& record = run.records.back();
        record.directions.push_back(ends[j].direction);
        record.lengths.push_back(ends[j].steps);
        record.walks.push_back(run.exploration.walk);
        run.plan.steps.back().explorations.push_back(run.exploration.walk);
        if (std::all_of(run.explored.begin(), run.explored.end(), [](bool x) { return x; }))
          run.deciding = false;
      }
      if (visitor) visitor->on_fold(ends, before, after);
    }

    // The navigation decision on the logits the exploration left.
    logits.resize(observations.size());
    actions.resize(observations.size());
    for (std::size_t j = 0; j < observations.size(); ++j) {
      auto& run = runs[observations[j].slot];
      logits[j] = run.logits;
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
