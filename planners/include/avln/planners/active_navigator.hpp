// A navigator that explores before it moves (the paper's agent, docs/agent.md 3): at each navigation
// step it scores the candidates (any Scorer), lets a gate and an ExplorationPolicy explore some
// directions for up to S steps each (planners/exploration.hpp), then chooses the navigation action on
// the logits the exploration left. The physical walk is made by a mover (planners/movers.hpp) from the
// episode's ExplorationPlan, so the trajectory is a valid walk on the graph and every metre counts.
// Usage: avln::planners::LookaheadExplorer look(scorer);
//        avln::planners::ActiveNavigator nav(scans, scorer, look,
//            {.gate = avln::planners::ExplorationGate::all, .max_exploration_steps = 1}, &features);
//        auto runs = nav.run(episodes);  // runs[i].result: instr_id + trajectory, runs[i].plan, .steps
//
// Gates (who decides where to explore):
//   learned  ExplorationPolicy::where() (the paper; its choices follow `exploration_choice`);
//   all      every direction, best first by the current navigation logits (the naive model with S = 1);
//   entropy  while the entropy of softmax(navigation logits) exceeds thresholds[t], the best unexplored
//            direction by those logits (the released code's inference gate);
//   teacher  the teacher's direction, explored along the teacher's path (an upper-bound reference);
//   never    no exploration: the same trajectories as planners::Navigator with the same scorer.
// The exploration steps follow the policy's explore() logits (by `exploration_choice`), except under
// the teacher gate, where they follow the teacher; explore() is called in every case.
//
// Trajectory: an episode that explored nothing gets the navigator's own EnvDrop primitives (so `never`
// is identical to planners::Navigator); one that explored gets walk_trajectory() of the mover's walk.
// Lifetimes and threads: as planners::Navigator (the scans, scorer, explorer and observation source
// must outlive it; one navigator per thread).
#pragma once

#include <avln/graph/data/trajectory.hpp>
#include <avln/graph/enum_names.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/exploration.hpp>
#include <avln/planners/movers.hpp>
#include <avln/planners/navigator.hpp>
#include <string>
#include <vector>

namespace avln::planners {

enum class ExplorationGate { learned, all, entropy, teacher, never };
// go_back_walk | lazy_walk (metres, visited viewpoints only) | released_lazy_rewrite.
enum class Mover { lazy, go_back, released };

}  // namespace avln::planners

template <>
struct avln::EnumNames<avln::planners::ExplorationGate> {
  using G = avln::planners::ExplorationGate;
  static constexpr std::array<std::pair<G, std::string_view>, 5> table{{{G::learned, "learned"},
                                                                        {G::all, "all"},
                                                                        {G::entropy, "entropy"},
                                                                        {G::teacher, "teacher"},
                                                                        {G::never, "never"}}};
};
template <>
struct avln::EnumNames<avln::planners::Mover> {
  using M = avln::planners::Mover;
  static constexpr std::array<std::pair<M, std::string_view>, 3> table{
      {{M::lazy, "lazy"}, {M::go_back, "go-back"}, {M::released, "released"}}};
};

namespace avln::planners {

// Entropy gate thresholds per navigation step: values[t] for step t; with `repeat_last`, the last
// value also covers every later step (the released notebook: seven values, then 3.0).
struct EntropyThresholds {
  std::vector<double> values;
  bool repeat_last = false;

  // Parses "0.456,0.485,...,3.0" with an optional trailing "..." (repeat the last value). Throws
  // planners::Error naming `option` for an empty list or an entry that is not a finite number.
  static EntropyThresholds parse(const std::string& text, const std::string& option);
  // Throws planners::Error naming `option` and the first navigation step below `steps` with no value.
  void require_steps(int steps, const std::string& option) const;
  double at(int step) const;
};

struct ActiveOptions {
  Navigator::Options navigation = {};  // navigation choice, step limit, sampling seed
  ExplorationGate gate = ExplorationGate::learned;
  Choice exploration_choice = Choice::argmax;  // the learned gate's and the exploration steps' choices
  int max_exploration_steps = 4;               // S >= 1
  EntropyThresholds thresholds = {};           // the entropy gate's
  Mover mover = Mover::lazy;
  // The paper counts the exploration made at the step where the agent stops; the released code drops
  // it from the trajectory (false).
  bool count_stop_step_exploration = true;
  std::uint64_t exploration_seed = 0;  // for exploration_choice == sample
};

// What happened at one navigation step of an episode.
struct NavigationStepRecord {
  graph::VertexId viewpoint = graph::kNoVertex;
  int candidates = 0;           // K
  std::vector<int> directions;  // explored, in order
  std::vector<int> lengths;     // exploration viewpoints per direction (1 .. S)
  std::vector<Walk> walks;      // per direction, the viewpoints it visited
  int best_before = 0;          // argmax of the navigation logits before exploration
  int best_after = 0;           // argmax after (== best_before without exploration)
  int action = 0;               // the action taken (K = STOP)
  int teacher = -1;             // teacher's action; -1 without a goal
};

struct ActiveEpisode {
  graph::EpisodeResult result;  // instr_id + trajectory (what a results file holds)
  ExplorationPlan plan;         // explorations and navigation moves, for the movers
  Walk walk;                    // the mover's walk (viewpoints), whose geodesic length is the TL
  Walk navigation_path;         // the navigation viewpoints only (start .. stop)
  std::vector<NavigationStepRecord> steps;
  bool stopped = false;  // by STOP (false: the step limit)
};

// Hooks for training (Boost style); override what you need. Slots are the batch positions.
class ActiveNavigatorVisitor : public NavigatorVisitor {
 public:
  // After where(): the queries, their logits (masked) and the chosen directions (K = STOP).
  virtual void on_where(std::span<const DirectionQuery> /*queries*/, std::span<const Logits> /*logits*/,
                        std::span<const int> /*choices*/) {}
  // After explore(): the queries, logits and chosen actions (K' = STOP; ignored when query.last).
  virtual void on_explore(std::span<const ExplorationQuery> /*queries*/, std::span<const Logits> /*logits*/,
                          std::span<const int> /*choices*/) {}
  // After fold(): the ended directions and the navigation logits before and after the fold.
  virtual void on_fold(std::span<const DirectionEnd> /*ends*/, std::span<const Logits> /*before*/,
                       std::span<const Logits> /*after*/) {}
};

class ActiveNavigator {
 public:
  // `observations` may be null when neither the scorer nor the explorer needs features. Throws
  // planners::Error for max_exploration_steps < 1, or an entropy gate whose thresholds do not cover
  // navigation.max_steps steps.
  ActiveNavigator(const graph::ScanSet& scans, Scorer& scorer, ExplorationPolicy& explorer,
                  ActiveOptions options, const ObservationSource* observations = nullptr);
  ActiveNavigator(const graph::ScanSet&& scans, Scorer&, ExplorationPolicy&, ActiveOptions,
                  const ObservationSource* = nullptr) = delete;

  // Runs the episodes as one lock-step batch (errors as Navigator::run). Calls scorer.begin(),
  // explorer.begin_exploration(), ..., explorer.end_exploration(), scorer.end().
  std::vector<ActiveEpisode> run(std::span<const graph::Episode> episodes,
                                 ActiveNavigatorVisitor* visitor = nullptr);
  std::vector<ActiveEpisode> run_all(std::span<const graph::Episode> episodes, std::size_t batch_size,
                                     ActiveNavigatorVisitor* visitor = nullptr);

  const ActiveOptions& options() const noexcept { return options_; }

 private:
  const graph::ScanSet* scans_;
  Scorer* scorer_;
  ExplorationPolicy* explorer_;
  ActiveOptions options_;
  const ObservationSource* observations_;
  std::mt19937_64 rng_;
  std::mt19937_64 exploration_rng_;
};

// The entropy (nats) of softmax(logits), -infinity entries excluded.
double softmax_entropy(const Logits& logits);

}  // namespace avln::planners
