// Private to policy/src: what a training rollout collects per step besides the model's tensors (the
// chosen and teacher actions, the rewards), and the follower's losses over it: imitation
// (cross-entropy on the teacher action) and A2C (policy gradient with a critic and an entropy bonus).
// Usage: RolloutTargets targets(scans, options);  nav.run(batch, &targets);
//        auto loss = imitation_loss(recorder.steps, targets.steps, batch.size());
#pragma once

#include <avln/graph/scan_set.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/policy/trainer.hpp>
#include <functional>
#include <vector>

#include "follower_internal.hpp"

namespace avln::policy::detail {

// One step of a rollout, aligned with the StepRecord of the same step.
struct StepTargets {
  std::vector<int> actions, teachers;
  std::vector<double> rewards;
};

// The distance to the goal (metres) after `action` at the observation (STOP: where it is).
double distance_after(const graph::ScanSet& scans, const planners::StepObservation& obs, int action);
// The navigation reward of `action` at the observation, by options.reward (see trainer.hpp).
double navigation_reward(const graph::ScanSet& scans, const TrainOptions& options,
                         const planners::StepObservation& obs, int action);

// Navigator visitor collecting StepTargets; rewards by options.reward (see trainer.hpp).
class RolloutTargets final : public planners::NavigatorVisitor {
 public:
  RolloutTargets(const graph::ScanSet& scans, const TrainOptions& options)
      : scans_(scans), options_(options) {}
  std::vector<StepTargets> steps;

  void on_step(int step, std::span<const planners::StepObservation> observations,
               std::span<const planners::Logits> logits, std::span<const int> actions) override;

 private:
  const graph::ScanSet& scans_;
  const TrainOptions& options_;
};

// sum_t CE(logits_t, teacher_t) / batch_size.
torch::Tensor imitation_loss(const std::vector<StepRecord>& records, const std::vector<StepTargets>& steps,
                             std::size_t batch_size);

// sum_t [-log pi(a_t) A_t + 0.5 (R_t - V(h_t))^2 - entropy_weight H(pi_t)] / (number of steps), with
// R_t = r_t + gamma R_{t+1} per slot (0 after the last step) and A_t = R_t - V(h_t) detached.
torch::Tensor a2c_loss(const std::vector<StepRecord>& records, const std::vector<StepTargets>& steps,
                       std::size_t batch_size,
                       const std::function<torch::Tensor(const torch::Tensor&)>& value, double gamma,
                       double entropy_weight);

}  // namespace avln::policy::detail
