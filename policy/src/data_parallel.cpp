// RankStep: shards, per-rank random streams and the weighted gradient average of data-parallel training.
#include "data_parallel.hpp"

#include <avln/planners/scorer.hpp>
#include <avln/policy/error.hpp>

#include "torch_modules.hpp"

namespace avln::policy::detail {

RankStep::RankStep(const ProcessGroup* group, std::uint64_t seed, long long iteration)
    : group_(group && group->size() > 1 ? group : nullptr), seed_(seed), iteration_(iteration) {}

void RankStep::check_batch(std::size_t size) const {
  if (size < static_cast<std::size_t>(group_->size()))
    throw Error("", "batch",
                std::to_string(size) + " episodes cannot be shared by " + std::to_string(group_->size()) +
                    " ranks (each needs at least one)");
}

std::uint64_t RankStep::sampling_seed(std::uint64_t seed) const noexcept {
  if (!group_ || group_->rank() == 0) return seed;
  return planners::keyed_seed(seed, "rank " + std::to_string(group_->rank()));
}

torch::Tensor& RankStep::dropout_stream(torch::Tensor& trainer_stream) {
  if (!group_ || group_->rank() == 0) return trainer_stream;
  rank_stream_ = seeded_generator_state(planners::keyed_seed(
      seed_, "dropout of rank " + std::to_string(group_->rank()) + " at " + std::to_string(iteration_)));
  return rank_stream_;
}

void RankStep::average(const torch::optim::Optimizer& optimizer, double weight,
                       IterationLosses& losses) const {
  if (!group_) return;
  std::vector<torch::Tensor> parameters;
  for (const auto& group : optimizer.param_groups())
    parameters.insert(parameters.end(), group.params().begin(), group.params().end());
  // One buffer: weight * gradient of each parameter (0 where it has none), one "has a gradient" flag
  // per parameter, weight * each loss, the weight.
  double* loss_fields[] = {&losses.imitation, &losses.a2c, &losses.total, &losses.exploration_imitation,
                           &losses.exploration_a2c};
  std::int64_t elements = 0;
  for (const auto& p : parameters) elements += p.numel();
  const auto count = static_cast<std::int64_t>(parameters.size());
  auto buffer = torch::zeros({elements + count + 5 + 1}, torch::kFloat);
  std::int64_t at = 0;
  for (std::int64_t i = 0; i < count; ++i) {
    const auto& p = parameters[static_cast<std::size_t>(i)];
    if (p.grad().defined()) {
      buffer.narrow(0, at, p.numel()).copy_(p.grad().reshape(-1)).mul_(weight);
      buffer[elements + i] = 1.0;
    }
    at += p.numel();
  }
  for (std::size_t k = 0; k < 5; ++k)
    buffer[elements + count + static_cast<std::int64_t>(k)] = *loss_fields[k] * weight;
  buffer[elements + count + 5] = weight;
  ProcessGroupAccess::sum(*group_, buffer,
                          "the gradient all-reduce of iteration " + std::to_string(iteration_ + 1));
  const auto* sums = buffer.data_ptr<float>();
  const double total = sums[elements + count + 5];
  if (!(total > 0))
    throw Error("", "gradient all-reduce", "the ranks' weights sum to " + std::to_string(total));
  at = 0;
  for (std::int64_t i = 0; i < count; ++i) {
    auto p = parameters[static_cast<std::size_t>(i)];
    if (sums[elements + i] > 0) {
      auto average = buffer.narrow(0, at, p.numel()).view(p.sizes()).div(total);
      if (p.grad().defined())
        p.mutable_grad().copy_(average);
      else
        p.mutable_grad() = average.to(p.scalar_type());
    }
    at += p.numel();
  }
  for (std::size_t k = 0; k < 5; ++k)
    *loss_fields[k] = sums[elements + count + static_cast<std::int64_t>(k)] / total;
}

}  // namespace avln::policy::detail
