// Training of the follower: imitation (teacher forcing, cross-entropy on the teacher action), A2C on
// sampled rollouts (discount 0.9, critic, entropy 0.01), or their mixture, with Adam and gradient
// clipping; checkpoints that resume bit-exactly (model, optimizer, RNG states, data order, iteration).
// Usage: avln::policy::FollowerTrainer t(follower, scans, observations, train_episodes, options);
//        for (int i = 0; i < 100; ++i) t.step();
//        t.save_checkpoint("run/checkpoint.pt");
//
// Per iteration (docs/agent.md 5.2, 5.3, 5.9): 'teacher' = one teacher-forced rollout, loss =
// sum_t CE(logits_t, teacher_t) / B; 'sample' = one sampled rollout, A2C loss
// sum_t [-log pi(a_t) A_t + 0.5 (R_t - V(h_t))^2 - 0.01 H(pi_t)] / (number of steps), R_t = r_t + 0.9
// R_{t+1}, A_t = R_t - V(h_t) detached, critic on the LSTM output h_t; 'mix' = ml_weight * IL + A2C on the
// same batch, one Adam step. Rewards: paper = d_t - d_{t+1} per move, +-3 at STOP within / outside the
// success distance; envdrop = sign(d_t - d_{t+1}) (0 for an unchanged distance, where EnvDrop raises), +-2.
// Deviation: an episode cut by the step limit bootstraps its return with 0, not with the critic's
// value of one extra decoder step.
//
// Randomness: the data order, the sampled actions and dropout follow options.seed only. Dropout runs
// on the trainer's own generator stream: during step() it is swapped into libtorch's global generator
// and swapped out afterwards, so the global stream is left as it was (do not draw from libtorch's
// global generator on other threads during step()).
// Lifetimes and threads: the trainer keeps references to the follower, the scans and the observations
// (temporaries are refused at compile time); they must outlive it. One thread at a time per trainer.
#pragma once

#include <array>
#include <avln/graph/data/trajectory.hpp>
#include <avln/graph/enum_names.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/observation_source.hpp>
#include <avln/policy/back_translation.hpp>
#include <avln/policy/follower.hpp>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace avln::policy {

// IL only | A2C only | ml_weight * IL + A2C (EnvDrop's "sample").
enum class Feedback { teacher, sample, mix };
// Distance change, +-3 at STOP | sign of it, +-2 at STOP.
enum class RewardKind { paper, envdrop };

}  // namespace avln::policy

template <>
struct avln::EnumNames<avln::policy::Feedback> {
  static constexpr std::array<std::pair<avln::policy::Feedback, std::string_view>, 3> table{
      {{avln::policy::Feedback::teacher, "teacher"},
       {avln::policy::Feedback::sample, "sample"},
       {avln::policy::Feedback::mix, "mix"}}};
};
template <>
struct avln::EnumNames<avln::policy::RewardKind> {
  static constexpr std::array<std::pair<avln::policy::RewardKind, std::string_view>, 2> table{
      {{avln::policy::RewardKind::paper, "paper"}, {avln::policy::RewardKind::envdrop, "envdrop"}}};
};

namespace avln::policy {

class ProcessGroup;

// Default learning rate of the library and of `avln train follower --lr`: 1e-3, what the small
// followers trained on CPUs here use (EnvDrop's 1e-4 suits its 512-unit GPU models and long runs).
inline constexpr double kDefaultLearningRate = 3e-4;  // 1e-3 until the observation ablation (docs/results.md)

struct TrainOptions {
  int batch = 16;
  std::uint64_t seed = 1;
  Feedback feedback = Feedback::mix;
  double ml_weight = 0.2;
  RewardKind reward = RewardKind::paper;
  double learning_rate = kDefaultLearningRate;
  double gradient_clip = 40;  // max gradient norm, per module (encoder, decoder, critic)
  double gamma = 0.9;
  double entropy_weight = 0.01;
  double success_distance = 3.0;
  int max_steps = 35;

  bool operator==(const TrainOptions&) const = default;
  // One-line JSON of every field (the seed as an unsigned integer), and its inverse (throws
  // policy::Error naming `source` for a missing or bad field).
  std::string to_json() const;
  static TrainOptions from_json(const std::string& json, const std::string& source);
};

struct IterationLosses {
  double imitation = 0;  // sum over steps of the cross-entropy, per episode (before ml_weight)
  double a2c = 0;        // policy + critic + entropy terms, per step
  double total = 0;      // what was minimised
  // Exploring agents only (ActiveTrainer): the exploration terms, per episode and per decision.
  double exploration_imitation = 0;
  double exploration_a2c = 0;
};

// What policy::run_training drives: the iterations of one model's training and its checkpoints.
class Trainer {
 public:
  virtual ~Trainer() = default;
  virtual IterationLosses step() = 0;
  virtual long long iteration() const noexcept = 0;
  // Whether the losses have exploration terms (logged only then).
  virtual bool explores() const noexcept { return false; }
  // Whether the losses are a policy's imitation and A2C terms (logged as such); otherwise only the
  // total is (the speaker's cross-entropy).
  virtual bool navigates() const noexcept { return true; }
  virtual void save_checkpoint(const std::filesystem::path& file) const = 0;
  virtual void load_checkpoint(const std::filesystem::path& file) = 0;
  // The model alone, as its own load() reads it (a run's best.pt).
  virtual void save_model(const std::filesystem::path& file) const = 0;

  // Data-parallel training (process_group.hpp): each step trains this rank's shard of the batch and
  // averages the gradients over the group before the optimizer step; null (the default) trains alone.
  // run_training sets it from RunOptions::group. The group must outlive the trainer's steps.
  void set_process_group(const ProcessGroup* group) noexcept { group_ = group; }
  const ProcessGroup* process_group() const noexcept { return group_; }

 private:
  const ProcessGroup* group_ = nullptr;
};

// A trainer of a navigating model, validated by the argmax trajectories it walks.
class NavigationTrainer : public Trainer {
 public:
  // The model's argmax trajectories on `episodes` in evaluation mode (its mode restored afterwards).
  virtual std::vector<graph::EpisodeResult> validate(std::span<const graph::Episode> episodes,
                                                     std::size_t batch) = 0;
};

// Throws policy::Error(source, "instr_id <id>", ...) for an episode whose scan or start is unknown or
// has no observations.
void check_observations(const graph::ScanSet& scans, const planners::ObservationSource& observations,
                        std::span<const graph::Episode> episodes, const std::string& source);

// Back-translated (speaker-written) training data, EnvDrop style: the trainer alternates a batch of the
// training set (even iterations) and a batch of these episodes (odd iterations), each with its own
// shuffled order; in mix feedback the augmented batches weigh imitation by ml_weight (EnvDrop 0.6,
// the ground-truth batches keep TrainOptions::ml_weight, 0.2).
// With a speaker (on the fly, FollowerTrainer only): the episodes' instructions are ignored; each
// augmented batch draws one environmental-dropout mask (p = the follower's feature_dropout, from the
// trainer's dropout stream), the speaker writes the batch's instructions under it (back_translate) and
// the follower's rollouts of that iteration see the same mask instead of feature dropout.
struct Augmentation {
  std::vector<graph::Episode> episodes;
  double ml_weight = 0.6;
  BackTranslation speaker = {};
};

class FollowerTrainer final : public NavigationTrainer {
 public:
  // The referenced objects must outlive the trainer. Throws policy::Error for an empty training set,
  // an episode without a goal (in either set), observations whose size differs from the follower's,
  // or an augmentation speaker without routes or observations, or that check_back_translation refuses.
  FollowerTrainer(Follower& follower, const graph::ScanSet& scans,
                  const planners::ObservationSource& observations, std::vector<graph::Episode> train,
                  TrainOptions options, Augmentation augment = {});
  FollowerTrainer(Follower&, const graph::ScanSet&&, const planners::ObservationSource&,
                  std::vector<graph::Episode>, TrainOptions, Augmentation = {}) = delete;
  FollowerTrainer(Follower&, const graph::ScanSet&, const planners::ObservationSource&&,
                  std::vector<graph::Episode>, TrainOptions, Augmentation = {}) = delete;
  ~FollowerTrainer() override;

  // One iteration: the rollouts of options.feedback on the next batch, one optimizer step. On an
  // exception (e.g. a bad observation) nothing changes: the follower is back in its previous mode,
  // no records are kept, the data order and iteration are as before.
  IterationLosses step() override;
  // Imitation loss of a batch under teacher forcing, in evaluation mode, without training.
  double imitation_loss(std::span<const graph::Episode> episodes);
  long long iteration() const noexcept override;
  const TrainOptions& options() const noexcept;
  Follower& follower() noexcept;
  const graph::ScanSet& scans() const noexcept;
  const planners::ObservationSource& observations() const noexcept;

  // Everything needed to continue bit-exactly, written atomically (temporary file + rename).
  void save_checkpoint(const std::filesystem::path& file) const override;
  // Restores a checkpoint of this trainer's model and options. Throws policy::Error naming the file
  // for a corrupt file, a model of another size or vocabulary, other training options, or another
  // augmentation (its speaker compared by a hash of its parameters).
  void load_checkpoint(const std::filesystem::path& file) override;
  void save_model(const std::filesystem::path& file) const override;
  std::vector<graph::EpisodeResult> validate(std::span<const graph::Episode> episodes,
                                             std::size_t batch) override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace avln::policy
