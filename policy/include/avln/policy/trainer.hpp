// Training of the follower: imitation (teacher forcing, cross-entropy on the teacher action), A2C on
// sampled rollouts (discount 0.9, critic, entropy 0.01), or their mixture, with Adam and gradient
// clipping; checkpoints that resume bit-exactly (model, optimizer, RNG states, data order, iteration).
// Usage: avln::policy::FollowerTrainer t(follower, scans, observations, train_episodes, options);
//        for (int i = 0; i < 100; ++i) auto losses = t.step();
//        t.save_checkpoint("run/checkpoint.pt");
//
// Per iteration (active-vln-reference 5.2, 5.3, 5.9): 'teacher' = one teacher-forced rollout, loss =
// sum_t CE(logits_t, teacher_t) / B; 'sample' = one sampled rollout, A2C loss
// sum_t [-log pi(a_t) A_t + 0.5 (R_t - V(h_t))^2 - 0.01 H(pi_t)] / (number of steps), R_t = r_t + 0.9 R_{t+1},
// A_t = R_t - V(h_t) detached, critic on the LSTM output h_t; 'mix' = ml_weight * IL + A2C on the same
// batch, one Adam step. Rewards: paper = d_t - d_{t+1} per move, +-3 at STOP within / outside the success
// distance; envdrop = sign(d_t - d_{t+1}) (0 for an unchanged distance, where EnvDrop raises), +-2.
// Deviation: an episode cut by the step limit bootstraps its return with 0, not with the critic's
// value of one extra decoder step. Dropout draws from torch's global generator, seeded by options.seed.
#pragma once

#include <avln/graph/scan_set.hpp>
#include <avln/planners/observation_source.hpp>
#include <avln/policy/follower.hpp>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace avln::policy {

enum class Feedback {
  teacher,
  sample,
  mix
};                                         // IL only | A2C only | ml_weight * IL + A2C (EnvDrop's "sample")
enum class RewardKind { paper, envdrop };  // distance change, +-3 at STOP | sign of it, +-2 at STOP

struct TrainOptions {
  int batch = 16;
  std::uint64_t seed = 1;
  Feedback feedback = Feedback::mix;
  double ml_weight = 0.2;
  RewardKind reward = RewardKind::paper;
  double learning_rate = 1e-4;
  double gradient_clip = 40;  // max gradient norm, per module (encoder, decoder, critic)
  double gamma = 0.9;
  double entropy_weight = 0.01;
  double success_distance = 3.0;
  int max_steps = 35;

  bool operator==(const TrainOptions&) const = default;
  std::string to_json() const;
  static TrainOptions from_json(const std::string& json, const std::string& source);
};

struct IterationLosses {
  double imitation = 0;  // sum over steps of the cross-entropy, per episode (before ml_weight)
  double a2c = 0;        // policy + critic + entropy terms, per step
  double total = 0;      // what was minimised
};

// Throws policy::Error("<source>", instr_id, ...) for an episode whose scan or start is unknown or has
// no observations.
void check_observations(const graph::ScanSet& scans, const planners::ObservationSource& observations,
                        std::span<const graph::Episode> episodes, const std::string& source);

class FollowerTrainer {
 public:
  // The referenced objects must outlive the trainer. Throws policy::Error for an empty training set,
  // an episode without a goal, or observations whose size differs from the follower's.
  FollowerTrainer(Follower& follower, const graph::ScanSet& scans,
                  const planners::ObservationSource& observations, std::vector<graph::Episode> train,
                  TrainOptions options);
  ~FollowerTrainer();

  // One iteration: the rollouts of options.feedback on the next batch, one optimizer step.
  IterationLosses step();
  // Imitation loss of a batch under teacher forcing, in evaluation mode, without training.
  double imitation_loss(std::span<const graph::Episode> episodes);
  long long iteration() const noexcept;
  const TrainOptions& options() const noexcept;
  Follower& follower() noexcept;
  const graph::ScanSet& scans() const noexcept;
  const planners::ObservationSource& observations() const noexcept;

  // Everything needed to continue bit-exactly, written atomically (temporary file + rename).
  void save_checkpoint(const std::filesystem::path& file) const;
  // Restores a checkpoint of this trainer's model and options. Throws policy::Error naming the file
  // for a corrupt file, a model of another size or vocabulary, or other training options.
  void load_checkpoint(const std::filesystem::path& file);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace avln::policy
