// Private to policy/src: what every trainer carries from one iteration to the next besides the model
// and its optimizer (the data order, the generator streams, the iteration) and its checkpoint
// entries, so that a resumed run continues bit for bit (docs/agent.md 5.9); the check that a
// checkpoint holds the trainer's follower.
// Usage: TrainingProgress p(seed);  auto batch = p.next_batch(train, 16);
//        p.write(writer);  auto q = TrainingProgress::read(reader, train.size());  // checked
#pragma once

#include <torch/torch.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/policy/follower.hpp>
#include <cstdint>
#include <random>
#include <vector>

namespace avln::policy::detail {

class CheckpointWriter;
class CheckpointReader;

struct TrainingProgress {
  explicit TrainingProgress(std::uint64_t seed);

  std::mt19937_64 data_rng;
  std::vector<std::int64_t> order;  // shuffled episode indices of the current pass
  std::size_t position = 0;
  long long iteration = 0;
  torch::Tensor dropout_rng;  // the trainer's generator stream (GeneratorStreamScope)

  // The next `size` episodes of the shuffled passes over `train` (a new pass: Fisher-Yates with our
  // own bounded draw).
  std::vector<graph::Episode> next_batch(const std::vector<graph::Episode>& train, int size);
  // "trainer/iteration", "trainer/data_rng", "trainer/order", "trainer/position", "trainer/dropout_rng".
  void write(CheckpointWriter& writer) const;
  // Reads and checks those entries against a training set of `train_size` episodes; throws
  // policy::Error naming the file and the entry.
  static TrainingProgress read(CheckpointReader& reader, std::size_t train_size);
};

// Throws policy::Error naming `file` unless the stored follower config equals `mine` (vocabulary,
// sizes, observations).
void check_same_follower(const std::string& file, const FollowerConfig& stored, const FollowerConfig& mine);

// The A2C sampling seed of an iteration (the navigator's; the exploration's is derived from it).
std::uint64_t sampling_seed(std::uint64_t seed, long long iteration);

}  // namespace avln::policy::detail
