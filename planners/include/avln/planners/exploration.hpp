// What an exploring navigator (planners::ActiveNavigator) asks of an exploration policy: where to
// explore at a navigation step, what to do at each exploration viewpoint, and how what it gathered
// changes the navigation logits. Plain C++/Eigen types: the learned explorer of policy/ implements it
// without exposing libtorch, and scripted policies (tests, baselines) implement it in a few lines.
// Usage: class MyExplorer : public avln::planners::ExplorationPolicy { ... };
//        avln::planners::ActiveNavigator nav(scans, scorer, my_explorer, options, &observations);
//
// One navigation step t of an episode (docs/agent.md 3.1):
//   1. the navigation Scorer scores the K candidates plus STOP (the logits "before");
//   2. round r = 0, 1, ...: the gate picks a direction among the unexplored ones, or STOP ("explore no
//      more"). With the learned gate that is where() (K + 1 logits; the navigator masks explored
//      directions); the scripted gates (all, entropy, teacher, never) decide without asking;
//   3. the direction k is walked for at most S steps: step s = 1 observes candidate k's viewpoint, and
//      each later step the viewpoint chosen at the previous one. explore() gets every exploration
//      observation and returns logits over that viewpoint's candidates plus STOP (= end the
//      direction); at s = S (ExplorationQuery::last) the direction ends whatever they say;
//   4. fold() receives the directions that ended in the round and may rewrite the episode's navigation
//      logits with what was learnt (the knowledge update);
//   5. back to 2 until STOP or every direction is explored; then the navigation action is chosen from
//      the current navigation logits (the logits "after").
// All episodes of a batch advance in lock-step: one where() call per round, one explore() call per
// exploration step, for the episodes still at that stage (ascending slots).
//
// Slots are those of Scorer::begin(): `slot` in every query is the episode's position in the batch.
// An ExplorationPolicy that is also the navigation Scorer (the learned agent) keeps the navigation
// state of the current step between score() and fold(). One that forks the navigation Scorer
// (LookaheadExplorer) must leave the scorer's slots as begin() made them when fold() returns.
#pragma once

#include <avln/planners/scorer.hpp>
#include <cstddef>
#include <span>
#include <vector>

namespace avln::planners {

// Where to explore, at round `round` of a navigation step.
struct DirectionQuery {
  const StepObservation* navigation = nullptr;  // this step's navigation observation
  const Logits* navigation_logits = nullptr;    // the current navigation logits (K + 1)
  const std::vector<bool>* explored = nullptr;  // K flags: directions already explored at this step
  int step = 0;                                 // navigation step t
  int round = 0;
  // Imitation target: the teacher's direction while it is unexplored, else K (STOP); -1 without a goal.
  int teacher_action = -1;
};

// One exploration viewpoint: `observation` is what the explorer sees there (its slot is the episode's,
// its candidates those of the viewpoint for the heading the explorer arrived with, its teacher_action
// the shortest-path teacher's action toward the goal from there).
struct ExplorationQuery {
  StepObservation observation;
  int direction = 0;  // k: the navigation candidate the exploration left through
  int step = 1;       // s, 1 .. S
  bool last = false;  // s == S: the direction ends after this observation; the logits are not used
  // Every move of this direction so far followed the teacher's shortest path to the goal (the
  // paper's imitation targets, the teacher's navigation actions t + s, are defined only then).
  bool on_teacher_path = false;
};

// A direction that ended: after `steps` exploration viewpoints (1 .. S).
struct DirectionEnd {
  std::size_t slot = 0;
  int direction = 0;
  int steps = 0;
};

class ExplorationPolicy {
 public:
  virtual ~ExplorationPolicy() = default;

  // Whether exploration observations need panorama / candidate features (ObservationSource::fill).
  virtual bool needs_features() const { return false; }
  // Opens a batch; called after the navigation scorer's begin() with the same episodes. (Distinct names
  // from Scorer::begin / end, so that one object can be both the scorer and the explorer.)
  virtual void begin_exploration(std::span<const graph::Episode> /*episodes*/) {}
  // The learned gate: logits over the K directions plus STOP (last) for each query. Only called by the
  // learned gate; a policy used with scripted gates only may throw.
  virtual void where(std::span<const DirectionQuery> queries, std::vector<Logits>& logits) = 0;
  // Logits over each query's candidates plus STOP (size K' + 1). -infinity rules an action out.
  virtual void explore(std::span<const ExplorationQuery> queries, std::vector<Logits>& logits) = 0;
  // The directions that ended in this round (ascending slots, one per episode); navigation_logits[j]
  // is the navigation logits of ends[j]'s episode, which the policy may rewrite (same size).
  virtual void fold(std::span<const DirectionEnd> /*ends*/, std::span<Logits* const> /*navigation_logits*/) {}
  // Closes the batch (called before the scorer's end()).
  virtual void end_exploration() {}
};

// The navigation policy's own greedy look-ahead: each exploration step scores the exploration
// viewpoint with the navigation Scorer on a fork of the episode's slot (Scorer::reorder), as the
// released code does at inference (its explorer carries the decoder's weights). It gathers no
// knowledge: fold() leaves the navigation logits as they were, so the navigation decisions are those
// of the scorer alone and only the walk (TL) changes. The scorer must be the navigator's.
class LookaheadExplorer final : public ExplorationPolicy {
 public:
  explicit LookaheadExplorer(Scorer& navigation) : navigation_(&navigation) {}

  bool needs_features() const override { return navigation_->needs_features(); }
  void begin_exploration(std::span<const graph::Episode> episodes) override;
  // The navigation logits with STOP ruled out: the best unexplored direction by the scorer.
  void where(std::span<const DirectionQuery> queries, std::vector<Logits>& logits) override;
  void explore(std::span<const ExplorationQuery> queries, std::vector<Logits>& logits) override;
  // Drops the forks: the scorer's slots are begin()'s again.
  void fold(std::span<const DirectionEnd> ends, std::span<Logits* const> navigation_logits) override;

 private:
  Scorer* navigation_;
  std::size_t slots_ = 0;            // begin()'s slots
  std::vector<std::size_t> forked_;  // the begin() slots forked in this round; fork i is slot slots_ + i
};

}  // namespace avln::planners
