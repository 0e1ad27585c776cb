// The exploration rounds of one navigation step, all episodes of a batch in lock-step.
#include "exploration_rounds.hpp"

#include <algorithm>
#include <avln/planners/error.hpp>

namespace avln::planners::detail {
namespace {

// An episode's direction in progress: the explorer's body, away from the navigation viewpoint.
struct Exploration {
  int direction = -1;
  int step = 0;  // exploration viewpoints reached
  graph::SimState state;
  std::vector<graph::Candidate> candidates;
  ExploredDirection record;
  bool on_teacher_path = false;
};

// What the rounds keep of an episode besides its entry.
struct RoundState {
  std::vector<bool> explored;  // K flags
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

std::string item(const StepExploration& entry) { return episode_item(*entry.episode); }

// The gate's choices (K = STOP) for the deciding entries.
std::vector<int> gate_choices(std::span<StepExploration> entries, std::span<RoundState> states,
                              std::span<const std::size_t> deciding, int round, ExplorationPolicy& explorer,
                              const ExplorationSettings& settings, std::mt19937_64& rng,
                              ActiveNavigatorVisitor* visitor, const std::string& stage) {
  std::vector<int> choices(deciding.size(), 0);
  if (settings.gate != ExplorationGate::learned) {
    for (std::size_t j = 0; j < deciding.size(); ++j) {
      const auto& entry = entries[deciding[j]];
      const auto& state = states[deciding[j]];
      const int k = static_cast<int>(state.explored.size());
      switch (settings.gate) {
        case ExplorationGate::all:
          choices[j] = best_unexplored(entry.logits, state.explored);
          break;
        case ExplorationGate::entropy:
          choices[j] = softmax_entropy(entry.logits) > settings.thresholds->at(entry.step)
                           ? best_unexplored(entry.logits, state.explored)
                           : k;
          break;
        case ExplorationGate::teacher:
          choices[j] = round == 0 ? entry.observation->teacher_action : k;
          break;
        case ExplorationGate::learned:
        case ExplorationGate::never:
          choices[j] = k;
          break;
      }
    }
    return choices;
  }
  std::vector<DirectionQuery> queries;
  for (const std::size_t e : deciding) {
    const auto& entry = entries[e];
    const auto& state = states[e];
    const auto& obs = *entry.observation;
    DirectionQuery q;
    q.navigation = &obs;
    q.navigation_logits = &entry.logits;
    q.explored = &state.explored;
    q.step = entry.step;
    q.round = round;
    if (obs.teacher_action >= 0)
      q.teacher_action = obs.teacher_action < obs.stop_action() && !state.explored[obs.teacher_action]
                             ? obs.teacher_action
                             : obs.stop_action();
    queries.push_back(q);
  }
  std::vector<Logits> where;
  explorer.where(queries, where);
  if (where.size() != queries.size())
    throw Error("", stage + " round " + std::to_string(round) + " explorer",
                "where() returned " + std::to_string(where.size()) + " logit vectors for " +
                    std::to_string(queries.size()) + " episodes");
  for (std::size_t j = 0; j < queries.size(); ++j) {
    const auto& entry = entries[deciding[j]];
    const auto& explored = states[deciding[j]].explored;
    const int k = static_cast<int>(explored.size());
    if (where[j].size() != k + 1)
      throw Error(entry.nav->scan->name(), item(entry) + " " + stage + " explorer where()",
                  "returned " + std::to_string(where[j].size()) + " logits for " + std::to_string(k + 1) +
                      " choices");
    for (int d = 0; d < k; ++d)
      if (explored[d]) where[j][d] = kMaskedLogit;
    choices[j] = choose_action(settings.choice, where[j], queries[j].teacher_action, rng);
  }
  if (visitor) visitor->on_where(queries, where, choices);
  return choices;
}

// Walks the started directions in lock-step until each ends; returns the ends (in ending order).
std::vector<DirectionEnd> walk_directions(std::span<StepExploration> entries, std::span<RoundState> states,
                                          std::vector<std::size_t> walking, ExplorationPolicy& explorer,
                                          const ExplorationSettings& settings, std::mt19937_64& rng,
                                          const ObservationSource* features, ActiveNavigatorVisitor* visitor,
                                          const std::string& stage) {
  std::vector<DirectionEnd> ends;
  while (!walking.empty()) {
    std::vector<ExplorationQuery> queries;
    for (const std::size_t i : walking) {
      auto& entry = entries[i];
      auto& e = states[i].exploration;
      e.candidates = graph::panorama_candidates(*entry.nav->scan, e.state.viewpoint, e.state.view_index);
      auto& seen = e.record.seen.emplace_back();
      for (const auto& c : e.candidates) seen.push_back(c.viewpoint);
      ExplorationQuery q;
      q.observation =
          observe(*entry.nav, e.state, e.candidates, entry.observation->slot, *entry.episode, features);
      q.direction = e.direction;
      q.step = e.step;
      q.last = e.step == settings.max_steps;
      q.on_teacher_path = e.on_teacher_path;
      queries.push_back(std::move(q));
    }
    std::vector<Logits> explore;
    explorer.explore(queries, explore);
    if (explore.size() != queries.size())
      throw Error("", stage + " explorer explore()",
                  "returned " + std::to_string(explore.size()) + " logit vectors for " +
                      std::to_string(queries.size()) + " episodes");
    for (std::size_t j = 0; j < queries.size(); ++j)
      check_logits({&queries[j].observation, 1}, {&explore[j], 1}, stage, "explorer explore()");
    std::vector<int> moves(queries.size());
    const Choice choice = settings.gate == ExplorationGate::teacher ? Choice::teacher : settings.choice;
    for (std::size_t j = 0; j < queries.size(); ++j)
      moves[j] = choose_action(choice, explore[j], queries[j].observation.teacher_action, rng);
    if (visitor) visitor->on_explore(queries, explore, moves);
    std::vector<std::size_t> still;
    for (std::size_t j = 0; j < queries.size(); ++j) {
      const std::size_t i = walking[j];
      auto& e = states[i].exploration;
      const auto& obs = queries[j].observation;
      if (queries[j].last || moves[j] < 0 || moves[j] >= obs.stop_action()) {
        ends.push_back({entries[i].observation->slot, e.direction, e.step});
        continue;
      }
      e.on_teacher_path = e.on_teacher_path && moves[j] == obs.teacher_action;
      graph::Trajectory scratch;
      e.state = move_to_candidate(entries[i].nav->motion, e.state, e.candidates[moves[j]], scratch);
      e.record.walk.push_back(e.state.viewpoint);
      ++e.step;
      still.push_back(i);
    }
    walking = std::move(still);
  }
  return ends;
}

}  // namespace

void run_exploration_rounds(std::span<StepExploration> entries, ExplorationPolicy& explorer,
                            const ExplorationSettings& settings, std::mt19937_64& rng,
                            const ObservationSource* features, ActiveNavigatorVisitor* visitor,
                            const std::string& stage) {
  std::vector<RoundState> states(entries.size());
  std::vector<std::size_t> entry_of_slot;  // slot -> entry index
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int k = entries[i].observation->stop_action();
    states[i].explored.assign(static_cast<std::size_t>(k), false);
    states[i].deciding = entries[i].may_explore && settings.gate != ExplorationGate::never && k > 0;
    const std::size_t slot = entries[i].observation->slot;
    if (slot >= entry_of_slot.size()) entry_of_slot.resize(slot + 1, entries.size());
    entry_of_slot[slot] = i;
  }
  for (int round = 0;; ++round) {
    std::vector<std::size_t> deciding;
    for (std::size_t i = 0; i < entries.size(); ++i)
      if (states[i].deciding) deciding.push_back(i);
    if (deciding.empty()) break;
    const auto choices =
        gate_choices(entries, states, deciding, round, explorer, settings, rng, visitor, stage);

    // Start the chosen directions: the explorer moves through candidate k.
    std::vector<std::size_t> exploring;
    for (std::size_t j = 0; j < deciding.size(); ++j) {
      const std::size_t i = deciding[j];
      auto& state = states[i];
      const int k = static_cast<int>(state.explored.size());
      if (choices[j] < 0 || choices[j] >= k) {
        state.deciding = false;
        continue;
      }
      const int direction = choices[j];
      state.explored[direction] = true;
      auto& e = state.exploration;
      e = Exploration{};
      e.direction = direction;
      e.step = 1;
      e.record.direction = direction;
      graph::Trajectory scratch;
      e.state = move_to_candidate(entries[i].nav->motion, entries[i].state,
                                  (*entries[i].observation->candidates)[direction], scratch);
      e.record.walk.push_back(e.state.viewpoint);
      e.on_teacher_path = direction == entries[i].observation->teacher_action;
      exploring.push_back(i);
    }
    if (exploring.empty()) continue;  // every decider chose STOP: the next round finds none

    auto ends = walk_directions(entries, states, std::move(exploring), explorer, settings, rng, features,
                                visitor, stage);

    // Fold what was gathered into the navigation logits.
    std::sort(ends.begin(), ends.end(),
              [](const DirectionEnd& a, const DirectionEnd& b) { return a.slot < b.slot; });
    std::vector<Logits> before;
    std::vector<Logits*> targets;
    for (const auto& end : ends) {
      auto& entry = entries[entry_of_slot[end.slot]];
      before.push_back(entry.logits);
      targets.push_back(&entry.logits);
    }
    explorer.fold(ends, targets);
    std::vector<Logits> after;
    for (std::size_t j = 0; j < ends.size(); ++j) {
      const std::size_t i = entry_of_slot[ends[j].slot];
      auto& entry = entries[i];
      auto& state = states[i];
      if (entry.logits.size() != before[j].size())
        throw Error(entry.nav->scan->name(), item(entry) + " " + stage + " explorer fold()",
                    "changed the number of navigation logits from " + std::to_string(before[j].size()) +
                        " to " + std::to_string(entry.logits.size()));
      after.push_back(entry.logits);
      entry.explored.push_back(std::move(state.exploration.record));
      if (std::all_of(state.explored.begin(), state.explored.end(), [](bool x) { return x; }))
        state.deciding = false;
    }
    if (visitor) visitor->on_fold(ends, before, after);
  }
}

}  // namespace avln::planners::detail
