// What a navigator asks of a policy at one step of a batch: logits over each episode's candidates
// plus STOP (STOP last, index = candidate count), given what the episode observes there.
// Usage: class MyScorer : public avln::planners::Scorer { ... };
//        avln::planners::Navigator nav(scans, my_scorer, options);  // drives any scorer
//
// A scorer may keep recurrent state per episode (e.g. an instruction encoding): begin() opens a
// batch, score() is called once per lock-step step with the episodes still running, end() closes it.
// reorder() copies, forks and drops that state between steps (beam search: several hypotheses of one
// episode grow from one recurrent state). Plain C++/Eigen types only: learned scorers (policy/)
// implement this without exposing libtorch.
//
// Slots. begin(episodes) opens slots 0..N-1, slot i = episodes[i] at its start. reorder(parents) then
// replaces the slots with M = parents.size() new ones: new slot i holds a copy of what old slot
// parents[i] held (parents may repeat a slot: a fork; may leave slots out: they are dropped; M may be
// smaller or larger than the current count, 0 included). After it, score() takes observations whose
// `slot` is a new slot (0..M-1, each at most once per call, any subset) and whose `episode` is the
// episode of the slot's origin; the scorer carries on each slot exactly as the parent would have, so
// a forked slot that sees the observations of a path gives the logits a fresh run along that path
// would give (same batch at begin()). Navigator::run never calls reorder(): its slots are begin()'s.
#pragma once

#include <Eigen/Core>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/panorama.hpp>
#include <avln/graph/scan.hpp>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <string_view>
#include <vector>

namespace avln::planners {

using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Logits = Eigen::VectorXf;

inline constexpr float kMaskedLogit = -std::numeric_limits<float>::infinity();

// What one episode observes at one step. `panorama` (36 x F) and `candidate_features` ((K + 1) x F,
// row K = STOP, all zeros) are filled only when the scorer asks for features (Scorer::needs_features()).
struct StepObservation {
  std::size_t slot = 0;  // position of the episode in the batch given to begin()
  const graph::Episode* episode = nullptr;
  const graph::Scan* scan = nullptr;
  graph::VertexId viewpoint = graph::kNoVertex;
  double heading = 0;    // agent's snapped absolute heading
  double elevation = 0;  // agent's snapped elevation
  int view_index = 12;
  const std::vector<graph::Candidate>* candidates = nullptr;  // K navigable candidates, EnvDrop order
  const std::vector<graph::VertexId>* visited = nullptr;      // the navigation path so far, or null
  int teacher_action = -1;      // teacher's index in 0..K (K = STOP); -1 without a goal
  double distance_to_goal = 0;  // metres; 0 without a goal
  FeatureMatrix panorama;
  FeatureMatrix candidate_features;

  int stop_action() const { return static_cast<int>(candidates->size()); }
};

class Scorer {
 public:
  virtual ~Scorer() = default;

  // Whether StepObservation::panorama / candidate_features must be filled (costly for big features).
  virtual bool needs_features() const { return false; }
  // Opens a batch. `episodes[i]` is slot i of every later call.
  virtual void begin(std::span<const graph::Episode> episodes) = 0;
  // One lock-step step for the episodes still running (ascending slots). Writes logits[j] (size K_j+1,
  // STOP last) for observations[j]; -infinity marks an action the scorer rules out.
  virtual void score(std::span<const StepObservation> observations, std::vector<Logits>& logits) = 0;
  // Replaces the slots by copies of parents[i] (see "Slots" above); the next score() uses the new
  // slots. Throws planners::Error ("scorer", "parent <p>") for a parent that is not a current slot.
  virtual void reorder(std::span<const std::size_t> parents) = 0;
  // Closes the batch.
  virtual void end() {}

 protected:
  // Throws unless every parent is below `slots` (the number of current slots).
  static void check_parents(std::span<const std::size_t> parents, std::size_t slots);
};

// Logit 0 for the teacher action, -infinity elsewhere. Needs episodes with goals.
class TeacherScorer final : public Scorer {
 public:
  void begin(std::span<const graph::Episode> episodes) override;
  void score(std::span<const StepObservation> observations, std::vector<Logits>& logits) override;
  void reorder(std::span<const std::size_t> parents) override;

 private:
  std::size_t slots_ = 0;
};

// Equal logits for every candidate and STOP.
class UniformScorer final : public Scorer {
 public:
  void begin(std::span<const graph::Episode> episodes) override { slots_ = episodes.size(); }
  void score(std::span<const StepObservation> observations, std::vector<Logits>& logits) override;
  void reorder(std::span<const std::size_t> parents) override;

 private:
  std::size_t slots_ = 0;
};

// Independent uniform [0, 1) logits. Each slot draws from its own std::mt19937_64, seeded at begin()
// from the seed and the episode's instr_id: an episode gets the same logits for the same seed
// whatever its batch and position, and a forked slot continues its parent's stream.
class RandomScorer final : public Scorer {
 public:
  explicit RandomScorer(std::uint64_t seed) : seed_(seed) {}
  void begin(std::span<const graph::Episode> episodes) override;
  void score(std::span<const StepObservation> observations, std::vector<Logits>& logits) override;
  void reorder(std::span<const std::size_t> parents) override;

 private:
  std::uint64_t seed_;
  std::vector<std::mt19937_64> rngs_;  // per slot
};

// The seed of a stream keyed by text (an instr_id, a route's key) under `seed`: the same key and seed
// give the same stream whatever else is drawn (RandomScorer's episodes, the speaker's sampled routes).
std::uint64_t keyed_seed(std::uint64_t seed, std::string_view key);

// Uniform double in [0, 1) from the top 53 bits (the same on every standard library).
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace avln::planners
