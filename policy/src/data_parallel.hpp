// Private to policy/src: what a trainer's step does on one rank of a ProcessGroup (nothing changes
// without one): its shard of the global batch, its sampling seeds and dropout stream, and the
// weighted average of the gradients and losses over the ranks before the optimizer step.
// Usage: const detail::RankStep rank(group, options.seed, progress.iteration);
//        batch = rank.shard(std::move(batch));  ...  loss.backward();
//        rank.average(adam, batch.size(), losses);  clip;  adam.step();
#pragma once

#include <torch/torch.h>

#include <avln/policy/process_group.hpp>
#include <avln/policy/trainer.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace avln::policy::detail {

struct ProcessGroupAccess {
  // All-reduce (sum) of a contiguous CPU tensor, in place.
  static void sum(const ProcessGroup& group, torch::Tensor& tensor, const std::string& what);
};

class RankStep {
 public:
  // `group` may be null (a single process).
  RankStep(const ProcessGroup* group, std::uint64_t seed, long long iteration);

  // This rank's block of the global batch (ProcessGroup::shard); the whole batch without a group.
  // Throws policy::Error when the batch has fewer items than the group has ranks.
  template <class T>
  std::vector<T> shard(std::vector<T> batch) const {
    if (!group_) return batch;
    check_batch(batch.size());
    const auto [first, last] = group_->shard(batch.size());
    return {std::make_move_iterator(batch.begin() + static_cast<std::ptrdiff_t>(first)),
            std::make_move_iterator(batch.begin() + static_cast<std::ptrdiff_t>(last))};
  }
  // The seed of this rank's sampled rollouts: `seed` on rank 0 (and alone), another stream elsewhere.
  std::uint64_t sampling_seed(std::uint64_t seed) const noexcept;
  // The generator stream dropout draws from in this step: the trainer's own (checkpointed) stream on
  // rank 0 and alone; on rank r > 0 a stream of (seed, iteration, r), so that a resumed run repeats it.
  torch::Tensor& dropout_stream(torch::Tensor& trainer_stream);
  // Replaces the gradient of each parameter the optimizer steps by the average over the ranks weighted by
  // each rank's `weight` (what its loss is a mean over: episodes, or words for the speaker), so that the step
  // is that of one process on the global batch; a gradient no rank has stays undefined. The losses become the
  // same weighted averages. Nothing happens without a group.
  void average(const torch::optim::Optimizer& optimizer, double weight, IterationLosses& losses) const;

 private:
  void check_batch(std::size_t size) const;

  const ProcessGroup* group_;
  std::uint64_t seed_;
  long long iteration_;
  torch::Tensor rank_stream_;
};

}  // namespace avln::policy::detail
