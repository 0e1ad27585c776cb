// Training of the speaker (EnvDrop, docs/agent.md 6.2): teacher-forced cross-entropy of each R2R
// instruction given the observations along its reference path, mean over the non-padding tokens,
// Adam, gradient clipping; checkpoints resume bit-exactly (model, optimizer, data order, dropout
// stream, iteration). Validation is corpus BLEU-4 of the greedy instructions (speaker_bleu).
// Usage: avln::policy::SpeakerTrainer t(speaker, scans, *obs.features, train_episodes, {});
//        for (int i = 0; i < 100; ++i) t.step();
//        auto bleu = avln::policy::speaker_bleu(speaker, scans, *obs.features, val_episodes, 64);
//
// Lifetimes and threads: the trainer keeps references to the speaker, the scans and the observations
// (temporaries are refused at compile time); one thread at a time. Dropout runs on the trainer's own
// generator stream, swapped into libtorch's global generator during step().
#pragma once

#include <avln/evaluation/bleu.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/observation_source.hpp>
#include <avln/policy/speaker.hpp>
#include <avln/policy/trainer.hpp>
#include <memory>

namespace avln::policy {

struct SpeakerTrainOptions {
  int batch = 16;
  std::uint64_t seed = 1;
  double learning_rate = 1e-3;  // EnvDrop 1e-4 at batch 64 over 80k iterations on a GPU
  double gradient_clip = 40;    // max gradient norm of all parameters

  bool operator==(const SpeakerTrainOptions&) const = default;
  std::string to_json() const;
  static SpeakerTrainOptions from_json(const std::string& json, const std::string& source);
};

class SpeakerTrainer final : public Trainer {
 public:
  // Throws policy::Error for an empty training set, an episode without a goal or an instruction,
  // or observations whose size differs from the speaker's.
  SpeakerTrainer(Speaker& speaker, const graph::ScanSet& scans,
                 const planners::ObservationSource& observations, std::vector<graph::Episode> train,
                 SpeakerTrainOptions options);
  SpeakerTrainer(Speaker&, const graph::ScanSet&&, const planners::ObservationSource&,
                 std::vector<graph::Episode>, SpeakerTrainOptions) = delete;
  ~SpeakerTrainer() override;

  // One batch, one Adam step. IterationLosses::imitation = total = the cross-entropy per token.
  IterationLosses step() override;
  long long iteration() const noexcept override;
  bool navigates() const noexcept override { return false; }
  void save_checkpoint(const std::filesystem::path& file) const override;
  // Throws policy::Error naming the file for another model, vocabulary or training options.
  void load_checkpoint(const std::filesystem::path& file) override;
  void save_model(const std::filesystem::path& file) const override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Teacher-forced cross-entropy per token of the episodes' instructions (evaluation mode).
double speaker_loss(Speaker& speaker, const graph::ScanSet& scans,
                    const planners::ObservationSource& observations, std::span<const graph::Episode> episodes,
                    std::size_t batch);

// The speaker's instruction for each distinct path of `episodes` (first episode of each path_id, in
// file order), and the tokenized instructions of that path as references. Greedy, evaluation mode.
struct SpokenPaths {
  std::vector<const graph::Episode*> paths;
  std::vector<evaluation::Sentence> hypotheses;
  std::vector<std::vector<evaluation::Sentence>> references;
};
SpokenPaths speak_paths(Speaker& speaker, const graph::ScanSet& scans,
                        const planners::ObservationSource& observations,
                        std::span<const graph::Episode> episodes, std::size_t batch);
// Corpus BLEU-4 of speak_paths.
evaluation::BleuScore speaker_bleu(Speaker& speaker, const graph::ScanSet& scans,
                                   const planners::ObservationSource& observations,
                                   std::span<const graph::Episode> episodes, std::size_t batch);

// Throws policy::Error naming `file` unless a speaker checkpoint's stored config equals `mine`.
void check_same_speaker(const std::string& file, const SpeakerConfig& stored, const SpeakerConfig& mine);

}  // namespace avln::policy
