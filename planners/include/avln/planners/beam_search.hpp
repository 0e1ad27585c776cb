// Beam search as EnvDrop's route collection (`_dijkstra`, docs/agent.md 7.3): a best-first search that
// collects, per episode, the first few routes ending with STOP in the order of the listener's
// cumulative log-probability, and the walk the agent physically makes while searching. Policy-agnostic:
// any Scorer that can fork its slots (Scorer::reorder) drives it.
// Usage: avln::planners::BeamSearch beam(scans, follower, {.candidates = 5}, &observations);
//        std::vector<avln::planners::BeamResult> found = beam.run_all(episodes, 64);
//        auto pick = avln::planners::choose(found[i], 0.0);                  // route_ranking.hpp
//        auto trajectory = avln::planners::submitted_trajectory(found[i], pick, scan);  // honest TL
//
// The search, per episode:
// - A state is keyed by (source viewpoint, action index) (the start by a key of its own); its score is
//   the sum of the listener's log-softmax log-probabilities of the route's actions, STOP included.
// - Each iteration pops the unvisited state of the highest score (the earliest created on a tie). A
//   popped STOP state is a finished candidate. Any other popped state is expanded: the agent walks to
//   its viewpoint, the scorer scores it there (one score() call per iteration for the whole batch, on a
//   slot forked from the parent's post-step slot with reorder()), and every candidate and STOP gets a
//   child state, created or improved when the new score is strictly better. A state already popped is
//   never overwritten. Actions the scorer rules out (-infinity) get no child. A state reached after
//   `max_steps` moves offers STOP only.
// - The episode ends after `candidates` finished candidates, after `max_expansions` iterations, or when
//   no unvisited state is left.
// - The search walk: the agent starts at the start; before each expansion it walks to the expanded
//   viewpoint along the shortest path in metres of what it knows so far (the viewpoints it expanded and
//   their candidates, with an edge from each expanded viewpoint to each of its candidates:
//   graph::MemoryGraph); at the end it walks back to the start the same way. Popping a STOP state
//   makes no move. EnvDrop relaxes its Floyd paths through expanded viewpoints only; here a path may
//   also pass through a candidate seen from two expanded viewpoints (a real edge each way).
//
// - With an ExplorationPolicy (the active agent), every expansion explores before its children are
//   offered: after the scorer's logits, the exploration rounds of ActiveNavigator (gate, explorer walks
//   of up to S steps, knowledge folded into the logits) run at the expanded viewpoint, and the children
//   get the log-probabilities of the folded logits. The agent really walks each explored direction: the
//   search walk goes out along it and, for the next direction or the next expansion, on through what it
//   knows (the exploration viewpoints and their candidates join the memory graph). A state at
//   `max_steps` moves, which offers STOP only, is not explored. Gate `never` gives exactly the search
//   without an explorer. The explorer keeps its per-slot state through Scorer::reorder, as
//   policy::ActiveAgent (both the scorer and the explorer) does; LookaheadExplorer does not and is
//   refused.
//
// Lifetimes and threads: a BeamSearch refers to its scans, scorer, explorer and observation source,
// which must outlive it (a temporary ScanSet is refused). run() drives the scorer: one search, with its
// own scorer, per thread.
#pragma once

#include <avln/graph/data/trajectory.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/active_navigator.hpp>
#include <avln/planners/exploration.hpp>
#include <avln/planners/observation_source.hpp>
#include <avln/planners/scorer.hpp>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace avln::planners {

struct BeamOptions {
  int candidates = 5;        // finished routes per episode (EnvDrop's --candidates; its author used 5)
  int max_expansions = 300;  // search iterations per episode (EnvDrop's loop bound)
  int max_steps = 35;        // moves per route; a state at this depth offers only STOP (EnvDrop's maxAction)
};

// Exploration at each expansion (an active agent's beam search). The gate and the choices of
// ActiveOptions; the teacher gate and teacher choices are refused (the search uses no goal).
struct BeamExploration {
  ExplorationGate gate = ExplorationGate::learned;
  Choice choice = Choice::argmax;     // the learned gate's and the exploration steps' choices
  int max_exploration_steps = 4;      // S >= 1
  EntropyThresholds thresholds = {};  // the entropy gate's: one per depth below max_steps
  std::uint64_t seed = 0;             // for Choice::sample
};

// One finished route.
struct BeamCandidate {
  std::vector<graph::VertexId> path;       // navigation viewpoints, the start first, the stop viewpoint last
  graph::Trajectory trajectory;            // what Navigator records walking `path` from the start pose
  std::vector<double> listener_log_probs;  // one per action (path.size() - 1 moves, then STOP)
  double score = 0;                        // sum of listener_log_probs, the search's key
  std::optional<double> speaker_mean;      // mean speaker log-probability per token (rescore())

  double listener_mean() const;  // score / number of actions
  graph::VertexId end() const { return path.back(); }
};

struct BeamResult {
  std::string instr_id;
  std::string scan;
  std::vector<BeamCandidate> candidates;  // in the order the search finished them
  // The viewpoints the agent walked during the search, one entry per arrival (consecutive entries are
  // graph neighbours), from the start and back to it.
  std::vector<graph::VertexId> search_walk;
  int iterations = 0;           // states popped
  int expansions = 0;           // states scored (popped states other than STOP)
  int explored_directions = 0;  // directions explored, over all expansions
};

class BeamSearch {
 public:
  // `observations` may be null when the scorer needs no features. Throws planners::Error("", "beam
  // options", ...) for candidates or max_expansions below 1 or max_steps below 0, and when the scorer
  // needs features and none are given.
  BeamSearch(const graph::ScanSet& scans, Scorer& scorer, BeamOptions options,
             const ObservationSource* observations = nullptr);
  BeamSearch(const graph::ScanSet&& scans, Scorer& scorer, BeamOptions options,
             const ObservationSource* observations = nullptr) = delete;
  // The search with exploration at each expansion (above). Throws planners::Error ("", "beam
  // exploration", ...) besides: max_exploration_steps below 1, a teacher gate or choice, an entropy gate
  // whose thresholds do not cover max_steps depths, a LookaheadExplorer, and missing features.
  BeamSearch(const graph::ScanSet& scans, Scorer& scorer, ExplorationPolicy& explorer,
             BeamExploration exploration, BeamOptions options, const ObservationSource* observations);
  BeamSearch(const graph::ScanSet&& scans, Scorer&, ExplorationPolicy&, BeamExploration, BeamOptions,
             const ObservationSource*) = delete;

  // Searches the episodes as one lock-step batch; results in episode order. Calls scorer.begin(episodes),
  // reorder() and score() once per iteration, and end() once after a begin() that returned, also when
  // an iteration throws (with an explorer: its begin_exploration() after the scorer's begin() and its
  // end_exploration() before the scorer's end()). Throws planners::Error as Navigator::run does (unknown scan
  // or viewpoint, empty path, logits of the wrong size).
  std::vector<BeamResult> run(std::span<const graph::Episode> episodes);
  // Searches all episodes in consecutive batches of `batch_size` (> 0).
  std::vector<BeamResult> run_all(std::span<const graph::Episode> episodes, std::size_t batch_size);

  const BeamOptions& options() const noexcept { return options_; }

 private:
  const graph::ScanSet* scans_;
  Scorer* scorer_;
  BeamOptions options_;
  const ObservationSource* observations_;
  ExplorationPolicy* explorer_ = nullptr;
  BeamExploration exploration_;
  std::mt19937_64 exploration_rng_;
};

// The honest trajectory to submit for `result` with candidate `chosen`: the search walk, one entry per
// arrival (heading and elevation 0, as EnvDrop writes them; no metric reads them), then the chosen
// route's own trajectory, which starts again at the start where the walk ended. Every move is between
// graph neighbours, so the strict evaluator accepts it, and its TL is the search walk's length plus the
// route's (docs/agent.md 7.3). With no candidate (nullopt: the search finished none) the agent stops at
// the start after its walk. Throws planners::Error when `chosen` is out of range.
graph::Trajectory submitted_trajectory(const BeamResult& result, std::optional<std::size_t> chosen,
                                       const graph::Scan& scan);

// Every candidate of every result as JSON, for choosing the ranking later (route_ranking.hpp):
// [{"instr_id", "scan", "search_walk": [ids], "candidates": [{"path": [ids], "end": id,
// "listener_mean", "listener_log_probs": [...], "speaker_mean" (when rescored)}]}], one episode a line.
// Throws graph::Error for a result whose scan is not in `scans`.
std::string beam_candidates_json(std::span<const BeamResult> results, const graph::ScanSet& scans);

}  // namespace avln::planners
