#include "losses.hpp"

#include <avln/policy/error.hpp>

namespace avln::policy::detail {

void RolloutTargets::on_step(int, std::span<const planners::StepObservation> observations,
                             std::span<const planners::Logits>, std::span<const int> actions) {
  StepTargets data;
  for (std::size_t j = 0; j < observations.size(); ++j) {
    data.actions.push_back(actions[j]);
    data.teachers.push_back(observations[j].teacher_action);
    data.rewards.push_back(navigation_reward(scans_, options_, observations[j], actions[j]));
  }
  steps.push_back(std::move(data));
}

double distance_after(const graph::ScanSet& scans, const planners::StepObservation& obs, int action) {
  if (action == obs.stop_action()) return obs.distance_to_goal;
  return scans.paths(obs.scan->name())
      .distance((*obs.candidates)[static_cast<std::size_t>(action)].viewpoint,
                obs.scan->index(obs.episode->goal()));
}

double navigation_reward(const graph::ScanSet& scans, const TrainOptions& options,
                         const planners::StepObservation& obs, int action) {
  const bool paper = options.reward == RewardKind::paper;
  if (action == obs.stop_action()) {
    const double bonus = paper ? 3.0 : 2.0;
    return obs.distance_to_goal < options.success_distance ? bonus : -bonus;
  }
  const double change = obs.distance_to_goal - distance_after(scans, obs, action);
  if (paper) return change;
  return change > 0 ? 1.0 : change < 0 ? -1.0 : 0.0;
}

namespace {

void check_aligned(const std::vector<StepRecord>& records, const std::vector<StepTargets>& steps) {
  if (records.size() != steps.size())
    throw Error("", "rollout",
                std::to_string(records.size()) + " recorded steps for " + std::to_string(steps.size()) +
                    " navigator steps");
}

torch::Tensor long_tensor(const std::vector<int>& values) {
  return torch::tensor(std::vector<std::int64_t>(values.begin(), values.end()));
}

}  // namespace

torch::Tensor imitation_loss(const std::vector<StepRecord>& records, const std::vector<StepTargets>& steps,
                             std::size_t batch_size) {
  check_aligned(records, steps);
  torch::Tensor loss = torch::zeros({});
  for (std::size_t t = 0; t < steps.size(); ++t)
    loss = loss + torch::nn::functional::cross_entropy(
                      records[t].logits, long_tensor(steps[t].teachers),
                      torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kSum));
  return loss / static_cast<double>(batch_size);
}

torch::Tensor a2c_loss(const std::vector<StepRecord>& records, const std::vector<StepTargets>& steps,
                       std::size_t batch_size,
                       const std::function<torch::Tensor(const torch::Tensor&)>& value, double gamma,
                       double entropy_weight) {
  check_aligned(records, steps);
  // Discounted returns per slot, backwards; an episode cut by the step limit bootstraps with 0.
  std::vector<std::vector<double>> returns(steps.size());
  std::vector<double> running(batch_size, 0.0);
  for (std::size_t t = steps.size(); t-- > 0;) {
    const auto slots = records[t].slots.accessor<std::int64_t, 1>();
    returns[t].resize(steps[t].rewards.size());
    for (std::size_t j = 0; j < steps[t].rewards.size(); ++j) {
      auto& r = running[static_cast<std::size_t>(slots[static_cast<std::int64_t>(j)])];
      r = steps[t].rewards[j] + gamma * r;
      returns[t][j] = r;
    }
  }
  torch::Tensor loss = torch::zeros({});
  double total = 0;
  for (std::size_t t = 0; t < steps.size(); ++t) {
    const auto& rec = records[t];
    const auto log_probs = torch::log_softmax(rec.logits, 1);
    const auto chosen = log_probs.gather(1, long_tensor(steps[t].actions).unsqueeze(1)).squeeze(1);
    const auto finite = log_probs.masked_fill(torch::isinf(log_probs), 0.0);
    const auto entropy = -(finite.exp() * finite).sum(1);
    const auto v = value(rec.h);
    const auto ret = torch::tensor(returns[t], torch::kFloat);
    const auto advantage = (ret - v).detach();
    loss = loss + (-chosen * advantage).sum() + 0.5 * (ret - v).pow(2).sum() - entropy_weight * entropy.sum();
    total += static_cast<double>(steps[t].actions.size());
  }
  return loss / std::max(total, 1.0);
}

}  // namespace avln::policy::detail
