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
#include <avln/policy/trainer.hpp>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

namespace avln::policy::detail {

class CheckpointWriter;
class CheckpointReader;

// Shuffled passes over a set of episodes.
struct DataOrder {
  explicit DataOrder(std::uint64_t seed) : rng(seed) {}

  std::mt19937_64 rng;
  std::vector<std::int64_t> order;  // shuffled episode indices of the current pass
  std::size_t position = 0;

  // The next `size` episodes of the shuffled passes over `episodes` (a new pass: Fisher-Yates with our
  // own bounded draw).
  std::vector<graph::Episode> next_batch(const std::vector<graph::Episode>& episodes, int size);
  // "<prefix>data_rng", "<prefix>order", "<prefix>position".
  void write(CheckpointWriter& writer, const std::string& prefix) const;
  // Reads and checks those entries against a set of `size` episodes.
  static DataOrder read(CheckpointReader& reader, const std::string& prefix, std::size_t size);
};

struct TrainingProgress {
  explicit TrainingProgress(std::uint64_t seed);

  DataOrder data;
  std::optional<DataOrder> augment;  // the augmentation set's order, when a trainer has one
  long long iteration = 0;
  torch::Tensor dropout_rng;  // the trainer's generator stream (GeneratorStreamScope)

  // The next `size` training episodes.
  std::vector<graph::Episode> next_batch(const std::vector<graph::Episode>& train, int size) {
    return data.next_batch(train, size);
  }
  // "trainer/iteration", "trainer/dropout_rng", the training order under "trainer/" and the
  // augmentation order under "trainer/augment/".
  void write(CheckpointWriter& writer) const;
  // Reads and checks those entries against a training set of `train_size` episodes (and an
  // augmentation set of `augment_size`, 0: none); throws policy::Error naming the file and the entry.
  static TrainingProgress read(CheckpointReader& reader, std::size_t train_size,
                               std::size_t augment_size = 0);
};

// The seed of an augmentation set's data order.
std::uint64_t augment_seed(std::uint64_t seed);

// What a trainer with an augmentation set (Augmentation) shares with the others: the progress it starts
// from, the batch of each iteration (odd iterations draw from the augmentation set, with its imitation
// weight) and the checkpoint entry "trainer/augment" that a resume compares (with a speaker, a hash of
// its parameters too).
TrainingProgress augmented_progress(std::uint64_t seed, const Augmentation& augment);
struct IterationBatch {
  std::vector<graph::Episode> episodes;
  double ml_weight = 0;
  bool augmented = false;  // drawn from the augmentation set
};
IterationBatch next_iteration_batch(TrainingProgress& progress, const std::vector<graph::Episode>& train,
                                    const Augmentation& augment, int size, double ml_weight);
void write_augmentation(CheckpointWriter& writer, const Augmentation& augment);
// Throws policy::Error naming the file when the checkpoint holds another augmentation.
void check_augmentation(CheckpointReader& reader, const Augmentation& augment);

// Throws policy::Error naming `file` unless the stored follower config equals `mine` (vocabulary,
// sizes, observations).
void check_same_follower(const std::string& file, const FollowerConfig& stored, const FollowerConfig& mine);

// The A2C sampling seed of an iteration (the navigator's; the exploration's is derived from it).
std::uint64_t sampling_seed(std::uint64_t seed, long long iteration);

}  // namespace avln::policy::detail
