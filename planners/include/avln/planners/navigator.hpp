// Runs a batch of episodes in lock-step: observe, score (any Scorer), choose an action (teacher
// forcing, seeded sampling or argmax), move through graph::DiscreteMotion by EnvDrop's rule, until
// STOP or the step limit. Ended episodes are masked out of later steps.
// Usage: using avln::planners::Choice;
//        avln::planners::Navigator nav(scans, scorer, {.choice = Choice::argmax});
//        std::vector<avln::graph::EpisodeResult> results = nav.run(episodes);
//
// Moving to candidate k (EnvDrop, docs/agent.md 1.5): tilt until the elevation row is
// pointId / 12, turn right until view_index == pointId, then make_action(nav_index, 0, 0); the
// trajectory gets an entry after every primitive. Visitor hooks (Boost style) let training collect
// per-step data without forking the loop.
//
// Lifetimes and threads: a Navigator refers to its scans, scorer and observation source, which must
// outlive it (a temporary ScanSet is refused). run() changes the navigator's generator and drives the
// scorer: one navigator, with its own scorer, per thread.
#pragma once

#include <avln/graph/data/trajectory.hpp>
#include <avln/graph/discrete_motion.hpp>
#include <avln/graph/enum_names.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/observation_source.hpp>
#include <avln/planners/scorer.hpp>
#include <cstdint>
#include <span>
#include <vector>

namespace avln::planners {

// How the navigator picks each action: the teacher's, a sample of softmax(logits), or their argmax.
enum class Choice { teacher, sample, argmax };

}  // namespace avln::planners

template <>
struct avln::EnumNames<avln::planners::Choice> {
  using Choice = avln::planners::Choice;
  static constexpr std::array<std::pair<Choice, std::string_view>, 3> table{
      {{Choice::teacher, "teacher"}, {Choice::sample, "sample"}, {Choice::argmax, "argmax"}}};
};

namespace avln::planners {

// Hooks called by Navigator::run; override what you need. `slot` is the episode's batch position.
class NavigatorVisitor {
 public:
  virtual ~NavigatorVisitor() = default;
  // After scoring one step, before moving: the observations, logits and chosen actions of the
  // running episodes (same order; action == observation.stop_action() means STOP).
  virtual void on_step(int /*step*/, std::span<const StepObservation> /*observations*/,
                       std::span<const Logits> /*logits*/, std::span<const int> /*actions*/) {}
  // After an episode moved from one viewpoint to another.
  virtual void on_move(std::size_t /*slot*/, const graph::SimState& /*from*/, const graph::SimState& /*to*/) {
  }
  // When an episode ends: by STOP (stopped == true) or at the step limit.
  virtual void on_end(std::size_t /*slot*/, const graph::SimState& /*last*/, bool /*stopped*/) {}
};

class Navigator {
 public:
  struct Options {
    Choice choice = Choice::argmax;
    int max_steps = 35;      // EnvDrop's maxAction: moves before a forced end
    std::uint64_t seed = 0;  // for Choice::sample
  };

  // `observations` may be null when the scorer needs no features. The referenced objects must
  // outlive the navigator.
  Navigator(const graph::ScanSet& scans, Scorer& scorer, Options options,
            const ObservationSource* observations = nullptr);
  Navigator(const graph::ScanSet&& scans, Scorer& scorer, Options options,
            const ObservationSource* observations = nullptr) = delete;

  // Runs the episodes as one lock-step batch; results in episode order. Calls scorer.begin(episodes),
  // then score() per step, and scorer.end() exactly once after a begin() that returned, also when a
  // step throws. Throws planners::Error (file: the scan, item: "episode <instr_id>") for an unknown
  // scan or viewpoint, an empty path, a teacher choice without a goal, or logits of the wrong size.
  std::vector<graph::EpisodeResult> run(std::span<const graph::Episode> episodes,
                                        NavigatorVisitor* visitor = nullptr);
  // Runs all episodes in consecutive batches of `batch_size`.
  std::vector<graph::EpisodeResult> run_all(std::span<const graph::Episode> episodes, std::size_t batch_size,
                                            NavigatorVisitor* visitor = nullptr);

  const Options& options() const noexcept { return options_; }

 private:
  const graph::ScanSet* scans_;
  Scorer* scorer_;
  Options options_;
  const ObservationSource* observations_;
  std::mt19937_64 rng_;
};

// The moves of EnvDrop's rule from `state` to candidate `target` (an entry per primitive), applied to
// `trajectory`; returns the final state. Throws planners::Error if the move does not reach target.
graph::SimState move_to_candidate(const graph::DiscreteMotion& motion, graph::SimState state,
                                  const graph::Candidate& target, graph::Trajectory& trajectory);

// Index of the action chosen by argmax (first maximum) or by sampling softmax(logits) with `rng`.
int argmax_action(const Logits& logits);
int sample_action(const Logits& logits, std::mt19937_64& rng);

}  // namespace avln::planners
