// The EnvDrop follower as a planners::Scorer: a BiLSTM instruction encoder, an attention LSTM decoder
// over the panorama and the instruction, and candidate logits (STOP = the zero feature, so its logit
// is 0). libtorch stays behind the pimpl.
// Usage: auto obs = avln::policy::build_observations(spec, "data/BBox", scans);
//        avln::policy::Follower f({.vocabulary = words, .feature_size = obs.features->feature_size(),
//                                  .observations = spec}, encode, 1);
//        avln::planners::Navigator nav(scans, f, {.choice = Choice::argmax}, obs.features.get());
//        f.save("model.pt");  auto g = avln::policy::Follower::load("model.pt", encode);
//
// Threads: one Follower serves one thread at a time (score() updates its batch state); distinct
// Followers may run on distinct threads. Checkpoint entries: "avln/format", "avln/kind" = "follower",
// "avln/observations" (the spec), "follower/config", "follower/vocabulary", "follower/<parameter>".
#pragma once

#include <avln/planners/scorer.hpp>
#include <avln/policy/observation_spec.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace avln::policy {

namespace detail {
struct FollowerAccess;  // the training code of this layer (policy/src)
}

struct FollowerConfig {
  std::vector<std::string> vocabulary;  // token list, index = id (<PAD> = 0); its size is the vocab size
  int feature_size = 0;       // F: columns of a panorama / candidate row (observations.feature_size())
  int angle_size = 128;       // columns of F after the visual ones that are the angle feature (no dropout)
  int word_embedding = 128;   // wemb (EnvDrop 256)
  int hidden = 256;           // rnn_dim (EnvDrop 512); each encoder direction has hidden/2
  int action_embedding = 64;  // aemb
  double dropout = 0.5;
  double feature_dropout = 0.4;      // of the view vector's visual columns, per entry
  double environment_dropout = 0.0;  // of the object-word columns, one mask per building and batch
  int max_instruction_length = 80;   // maxInput, tokens including <BOS> and <EOS>
  ObservationSpec observations;      // what the features are (stored with the weights, compared on resume)

  bool operator==(const FollowerConfig&) const = default;
  // One-line JSON of the sizes (every field but the vocabulary and the observations), and its inverse
  // (throws policy::Error naming `source`). environment_dropout is written only when not 0 (older
  // checkpoints and run folders lack it and read as 0).
  std::string to_json() const;
  static FollowerConfig from_json(const std::string& json, std::vector<std::string> vocabulary,
                                  ObservationSpec observations, const std::string& source);
};

// Token ids of an instruction ([<BOS>] + words + [<EOS>], padded with 0 or not), at most
// max_instruction_length of them.
using InstructionEncoder = std::function<std::vector<std::int64_t>(const std::string& instruction)>;

class Follower final : public planners::Scorer {
 public:
  // `seed` initialises the parameters. libtorch's global generator is used for that and restored
  // afterwards (not safe while another thread draws from it).
  Follower(FollowerConfig config, InstructionEncoder encode, std::uint64_t seed);
  ~Follower() override;
  Follower(Follower&&) noexcept;
  Follower& operator=(Follower&&) noexcept;

  const FollowerConfig& config() const noexcept;
  // Training mode turns dropout and feature dropout on; evaluation mode (the default) turns them off.
  void set_training(bool training);
  bool training() const noexcept;
  std::size_t parameter_count() const;

  // The environmental-dropout mask of an on-the-fly back-translated batch (EnvDrop's): while set (one
  // factor per visual column), the batches begun in training mode multiply the visual columns of every
  // panorama and candidate row by it, instead of feature dropout and the per-building masks of
  // environment_dropout. Evaluation mode ignores it. An empty mask clears it. Throws policy::Error for
  // another size than the visual columns.
  void set_batch_mask(std::vector<float> mask);

  bool needs_features() const override { return true; }
  // Throws policy::Error("", "instr_id <id>", ...) for an instruction that encodes to fewer than 3
  // tokens or ids out of range.
  void begin(std::span<const graph::Episode> episodes) override;
  // Throws policy::Error("", "instr_id <id>", ...) when a feature row has the wrong number of columns.
  void score(std::span<const planners::StepObservation> observations,
             std::vector<planners::Logits>& logits) override;
  // Copies the recurrent state (instruction context, h~, c) of the parent slots; see planners::Scorer.
  // Throws policy::Error while the trainer records this follower's steps.
  void reorder(std::span<const std::size_t> parents) override;
  void end() override;

  // What the decoder sees of feature rows (n x F): the view encoder's rows (n x visual + angle + graph
  // columns, the visual part word_embedding wide with tied_words), without dropout.
  planners::FeatureMatrix encode_views(const planners::FeatureMatrix& rows) const;
  // The instruction encoder's embedding of `token` (word_embedding values). Throws policy::Error for a
  // token outside the vocabulary.
  std::vector<float> token_embedding(std::int64_t token) const;

  // Parameters only, with the config, vocabulary and observation spec, written atomically.
  void save(const std::filesystem::path& file) const;
  // Throws policy::Error naming the file for a corrupt file, another checkpoint kind or format, or
  // parameters of the wrong shape.
  static Follower load(const std::filesystem::path& file, InstructionEncoder encode);

  struct Impl;

 private:
  friend struct detail::FollowerAccess;
  std::unique_ptr<Impl> impl_;
};

}  // namespace avln::policy
