// LookaheadExplorer: the navigation scorer's greedy look-ahead on forked slots.
#include <algorithm>
#include <avln/planners/exploration.hpp>
#include <numeric>

namespace avln::planners {

void LookaheadExplorer::begin_exploration(std::span<const graph::Episode> episodes) {
  slots_ = episodes.size();
  forked_.clear();
}

void LookaheadExplorer::where(std::span<const DirectionQuery> queries, std::vector<Logits>& logits) {
  logits.clear();
  for (const auto& q : queries) {
    Logits l = *q.navigation_logits;
    l[l.size() - 1] = kMaskedLogit;  // STOP: explore every direction the gate lets through
    logits.push_back(std::move(l));
  }
}

void LookaheadExplorer::explore(std::span<const ExplorationQuery> queries, std::vector<Logits>& logits) {
  // The first exploration step of a round forks the slots that start a direction: new slot
  // slots_ + i holds a copy of forked_[i], whose state is the navigation step's.
  bool forked = false;
  for (const auto& q : queries)
    if (q.step == 1) {
      forked_.push_back(q.observation.slot);
      forked = true;
    }
  if (forked) {
    std::vector<std::size_t> parents(slots_);
    std::iota(parents.begin(), parents.end(), std::size_t{0});
    parents.insert(parents.end(), forked_.begin(), forked_.end());
    navigation_->reorder(parents);
  }
  std::vector<StepObservation> at_forks;
  at_forks.reserve(queries.size());
  for (const auto& q : queries) {
    StepObservation obs = q.observation;
    const auto fork = std::find(forked_.begin(), forked_.end(), obs.slot);
    obs.slot = slots_ + static_cast<std::size_t>(fork - forked_.begin());
    at_forks.push_back(std::move(obs));
  }
  navigation_->score(at_forks, logits);
}

void LookaheadExplorer::fold(std::span<const DirectionEnd> /*ends*/,
                             std::span<Logits* const> /*navigation*/) {
  if (forked_.empty()) return;
  std::vector<std::size_t> parents(slots_);
  std::iota(parents.begin(), parents.end(), std::size_t{0});
  navigation_->reorder(parents);
  forked_.clear();
}

}  // namespace avln::planners
