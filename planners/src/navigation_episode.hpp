// Private to planners/src: what planners::Navigator and planners::ActiveNavigator share about one
// episode of a lock-step batch: its start, the observation at a viewpoint, the action choice, and the
// guard that closes a scorer's (or explorer's) batch.
#pragma once

#include <algorithm>
#include <avln/graph/discrete_motion.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/planners/observation_source.hpp>
#include <exception>
#include <string>
#include <vector>

namespace avln::planners::detail {

struct NavigationEpisode {
  const graph::Scan* scan = nullptr;
  const graph::ShortestPaths* paths = nullptr;
  graph::DiscreteMotion motion;
  graph::VertexId goal = graph::kNoVertex;
  graph::SimState state;
  graph::Trajectory trajectory;       // EnvDrop primitives, start entry first
  std::vector<graph::VertexId> path;  // the navigation viewpoints so far, start first
  std::vector<graph::Candidate> candidates;
  bool running = true;
};

std::string episode_item(const graph::Episode& episode);

// Checks the scan, path, start and goal (a goal is required when `needs_goal`) and places the agent
// at the start. Throws planners::Error as Navigator::run documents.
NavigationEpisode start_episode(const graph::ScanSet& scans, const graph::Episode& episode, bool needs_goal);

// Moves the agent to `target` (one of its current candidates): the primitives go to the trajectory,
// the viewpoint reached to the path. Returns the state before the move.
graph::SimState move_episode(NavigationEpisode& run, const graph::Candidate& target);

// What the agent observes in `state` of `episode`'s scan: the candidates are panorama_candidates for
// the state's view (written to `candidates`, which the observation points to), the teacher's action
// and the distance toward `goal`, the episode's path as the visited viewpoints, and the features when
// `features` is not null.
StepObservation observe(const NavigationEpisode& run, const graph::SimState& state,
                        const std::vector<graph::Candidate>& candidates, std::size_t slot,
                        const graph::Episode& episode, const ObservationSource* features);

// Fills `observations` for one lock-step step: each running episode (episode_of(i) for the slots
// 0 .. count - 1) observed at its navigation viewpoint, its candidates refreshed; an episode at the
// step limit ends instead (visitor->on_end(slot, state, false)). Empty when every episode has ended.
template <class EpisodeOf>
void observe_step(std::size_t count, EpisodeOf episode_of, int step, int max_steps,
                  std::span<const graph::Episode> episodes, const ObservationSource* features,
                  NavigatorVisitor* visitor, std::vector<StepObservation>& observations) {
  observations.clear();
  for (std::size_t i = 0; i < count; ++i) {
    NavigationEpisode& run = episode_of(i);
    if (!run.running) continue;
    if (step == max_steps) {
      run.running = false;
      if (visitor) visitor->on_end(i, run.state, false);
      continue;
    }
    run.candidates = graph::panorama_candidates(*run.scan, run.state.viewpoint, run.state.view_index);
    observations.push_back(observe(run, run.state, run.candidates, i, episodes[i], features));
  }
}

// Throws planners::Error (item: the episode and `stage`) unless `who` returned one logit vector per
// observation, each of K + 1 entries.
void check_logits(std::span<const StepObservation> observations, std::span<const Logits> logits,
                  const std::string& stage, const std::string& who);

// The action `choice` picks: the teacher's, a sample of softmax(logits), or the argmax.
int choose_action(Choice choice, const Logits& logits, int teacher, std::mt19937_64& rng);

// Runs `run_batch` on consecutive batches of `batch_size` episodes and concatenates what it returns.
// Throws planners::Error for a batch size of 0.
template <class RunBatch>
auto run_in_batches(std::span<const graph::Episode> episodes, std::size_t batch_size, RunBatch run_batch) {
  if (batch_size == 0) throw Error("", "batch size", "must be positive");
  decltype(run_batch(episodes)) out;
  out.reserve(episodes.size());
  for (std::size_t begin = 0; begin < episodes.size(); begin += batch_size) {
    auto batch = run_batch(episodes.subspan(begin, std::min(batch_size, episodes.size() - begin)));
    for (auto& e : batch) out.push_back(std::move(e));
  }
  return out;
}

// Closes a batch however a run leaves it: close() once after an open that returned. When an exception
// is already on its way out, an exception of close() is dropped so that the first one reaches the
// caller.
template <class Close>
class BatchGuard {
 public:
  explicit BatchGuard(Close close) : close_(std::move(close)) {}
  BatchGuard(const BatchGuard&) = delete;
  BatchGuard& operator=(const BatchGuard&) = delete;
  ~BatchGuard() noexcept(false) {
    if (std::uncaught_exceptions() == exceptions_) {
      close_();
      return;
    }
    try {
      close_();
    } catch (...) {  // the exception in flight is the one to report
    }
  }

 private:
  Close close_;
  int exceptions_ = std::uncaught_exceptions();
};

}  // namespace avln::planners::detail
