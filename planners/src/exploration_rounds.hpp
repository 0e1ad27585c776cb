// Private to planners/src: the exploration rounds of one navigation step for the episodes of a
// lock-step batch (exploration.hpp, steps 2-5), shared by ActiveNavigator (at each navigation step) and
// BeamSearch (at each expansion). The caller scores the step; the rounds ask the gate where to explore,
// walk each chosen direction with the explorer, fold what it gathered into the navigation logits, and
// record every direction's walk. Choosing the navigation action afterwards is the caller's.
#pragma once

#include <avln/planners/active_navigator.hpp>
#include <avln/planners/exploration.hpp>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "navigation_episode.hpp"

namespace avln::planners::detail {

struct ExplorationSettings {
  ExplorationGate gate = ExplorationGate::learned;
  Choice choice = Choice::argmax;                 // the learned gate's and the exploration steps' choices
  int max_steps = 4;                              // S
  const EntropyThresholds* thresholds = nullptr;  // the entropy gate's
};

// One direction explored at the step.
struct ExploredDirection {
  int direction = 0;
  Walk walk;  // the exploration viewpoints, the neighbour of the navigation viewpoint first
  // The viewpoints of each walk entry's candidates, as the explorer saw them (its memory of the scan).
  std::vector<std::vector<graph::VertexId>> seen;
};

// One episode at its navigation viewpoint.
struct StepExploration {
  const NavigationEpisode* nav = nullptr;        // scan, motion and the path the observations report
  const StepObservation* observation = nullptr;  // this step's navigation observation (its slot)
  graph::SimState state;                         // the agent at the navigation viewpoint
  const graph::Episode* episode = nullptr;
  int step = 0;             // navigation step t (the entropy gate's threshold index)
  bool may_explore = true;  // false: no round for this episode (its logits are left as they are)
  Logits logits;            // in: the scorer's; out: after every fold
  std::vector<ExploredDirection> explored;  // out: in the order the directions ended
};

// Runs the rounds for `entries` (ascending slots). `stage` names the step in errors. Throws
// planners::Error for explorer answers of the wrong count or size, as ActiveNavigator::run documents.
void run_exploration_rounds(std::span<StepExploration> entries, ExplorationPolicy& explorer,
                            const ExplorationSettings& settings, std::mt19937_64& rng,
                            const ObservationSource* features, ActiveNavigatorVisitor* visitor,
                            const std::string& stage);

}  // namespace avln::planners::detail
