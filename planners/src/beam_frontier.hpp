// Private to planners/src (tested directly by tests/planners): the best-first frontier of one episode's
// beam search, EnvDrop's `_dijkstra` bookkeeping without the model. States are keyed by (source
// viewpoint, action index), the start by its own key; each holds its score (the sum of the listener's
// log-probabilities of its actions), its back-pointer and whether it was popped (visited).
// - offer() creates the state of a key, or improves an unvisited one when the new score is strictly
//   better (parent and action log-probability replaced with it). A visited state is never changed
//   (docs/agent.md 7.3: EnvDrop's code may overwrite one, which can cut a finished route's path).
// - pop() takes the unvisited state of the highest score, the earliest created one on a tie (Python's
//   max over EnvDrop's insertion-ordered dict), and marks it visited.
#pragma once

#include <avln/graph/scan.hpp>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <queue>
#include <unordered_map>
#include <vector>

namespace avln::planners::detail {

struct BeamKey {
  graph::VertexId source = graph::kNoVertex;  // the viewpoint the action is taken at
  int action = -1;                            // candidate index, K = STOP; kStartAction for the start

  static constexpr int kStartAction = -1;
  bool operator==(const BeamKey&) const = default;
};

struct BeamState {
  static constexpr std::size_t kNoParent = static_cast<std::size_t>(-1);

  BeamKey key;
  double score = 0;
  std::size_t parent = kNoParent;  // index of the state the action is taken from
  double log_prob = 0;             // of the action, under the parent's logits
  bool stop = false;               // a STOP action: popping it finishes a route
  bool visited = false;
  std::uint64_t order = 0;  // creation counter (ties)
};

class BeamFrontier {
 public:
  enum class Offer { created, improved, kept };
  struct Offered {
    std::size_t state = 0;
    Offer what = Offer::kept;
    std::size_t previous_parent = BeamState::kNoParent;  // the parent an improvement replaced
  };

  // Forgets everything and creates the start state (score 0, key {start, kStartAction}).
  std::size_t reset(graph::VertexId start) {
    states_.clear();
    index_.clear();
    queue_ = {};
    return offer({start, BeamKey::kStartAction}, 0.0, BeamState::kNoParent, 0.0, false).state;
  }

  // The state of `key` and what happened to it (see the header comment).
  Offered offer(BeamKey key, double score, std::size_t parent, double log_prob, bool stop) {
    const auto [it, inserted] = index_.try_emplace(key, states_.size());
    if (inserted) {
      states_.push_back(
          {key, score, parent, log_prob, stop, false, static_cast<std::uint64_t>(states_.size())});
      queue_.push({score, states_.back().order, it->second});
      return {it->second, Offer::created};
    }
    BeamState& s = states_[it->second];
    if (s.visited || !(score > s.score)) return {it->second, Offer::kept};
    const std::size_t previous = s.parent;
    s.score = score;
    s.parent = parent;
    s.log_prob = log_prob;
    queue_.push({score, s.order, it->second});
    return {it->second, Offer::improved, previous};
  }

  // The best unvisited state, now visited; nullopt when none is left.
  std::optional<std::size_t> pop() {
    while (!queue_.empty()) {
      const Entry top = queue_.top();
      queue_.pop();
      BeamState& s = states_[top.state];
      if (s.visited || s.score != top.score) continue;  // stale: popped, or improved since
      s.visited = true;
      return top.state;
    }
    return std::nullopt;
  }

  const BeamState& operator[](std::size_t i) const { return states_[i]; }
  std::size_t size() const noexcept { return states_.size(); }

 private:
  struct Entry {
    double score;
    std::uint64_t order;
    std::size_t state;
    // Max-heap on score, then the earliest created.
    bool operator<(const Entry& o) const { return score != o.score ? score < o.score : order > o.order; }
  };
  struct KeyHash {
    std::size_t operator()(const BeamKey& k) const noexcept {
      return std::hash<std::uint64_t>{}((static_cast<std::uint64_t>(k.source) << 32) ^
                                        static_cast<std::uint32_t>(k.action));
    }
  };

  std::vector<BeamState> states_;
  std::unordered_map<BeamKey, std::size_t, KeyHash> index_;
  std::priority_queue<Entry> queue_;
};

}  // namespace avln::planners::detail
