// The EnvDrop follower (active-vln-reference section 2) as a planners::Scorer: a BiLSTM instruction
// encoder, an attention LSTM decoder over the panorama and the instruction, and candidate logits
// (STOP = the zero feature, so its logit is 0). libtorch stays behind the pimpl.
// Usage: avln::policy::Follower f({.vocabulary = words, .feature_size = obs.feature_size()}, encode, 1);
//        avln::planners::Navigator nav(scans, f, {.choice = Choice::argmax}, &obs);
//        f.save("model.pt");  auto g = avln::policy::Follower::load("model.pt", encode);
#pragma once

#include <avln/planners/scorer.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace avln::policy {

struct FollowerConfig {
  std::vector<std::string> vocabulary;  // token list, index = id (<PAD> = 0); its size is the vocab size
  int feature_size = 0;                 // F: columns of a panorama / candidate row (visual + angle)
  int angle_size = 128;       // trailing columns of F that are the angle feature (no feature dropout)
  int word_embedding = 128;   // wemb (EnvDrop 256)
  int hidden = 256;           // rnn_dim (EnvDrop 512); each encoder direction has hidden/2
  int action_embedding = 64;  // aemb
  double dropout = 0.5;
  double feature_dropout = 0.4;
  int max_instruction_length = 80;  // maxInput, tokens including <BOS> and <EOS>
  std::string observations;         // the caller's description of the features (stored, compared on resume)

  bool operator==(const FollowerConfig&) const = default;
  // One-line JSON of the sizes (every field but the vocabulary and the observations), and its inverse
  // (throws policy::Error naming `source`).
  std::string to_json() const;
  static FollowerConfig from_json(const std::string& json, std::vector<std::string> vocabulary,
                                  std::string observations, const std::string& source);
};

// Token ids of an instruction ([<BOS>] + words + [<EOS>], padded with 0 or not), at most
// max_instruction_length of them.
using InstructionEncoder = std::function<std::vector<std::int64_t>(const std::string& instruction)>;

class Follower final : public planners::Scorer {
 public:
  // `seed` initialises the parameters (torch's global generator is seeded with it).
  Follower(FollowerConfig config, InstructionEncoder encode, std::uint64_t seed);
  ~Follower() override;
  Follower(Follower&&) noexcept;
  Follower& operator=(Follower&&) noexcept;

  const FollowerConfig& config() const noexcept;
  // Training mode turns dropout and feature dropout on; evaluation mode (the default) turns them off.
  void set_training(bool training);
  bool training() const noexcept;
  std::size_t parameter_count() const;

  bool needs_features() const override { return true; }
  // Throws policy::Error for an instruction that encodes to fewer than 3 tokens or ids out of range.
  void begin(std::span<const graph::Episode> episodes) override;
  // Throws policy::Error when a feature row has the wrong number of columns.
  void score(std::span<const planners::StepObservation> observations,
             std::vector<planners::Logits>& logits) override;
  void end() override;

  // Parameters only, with the config and vocabulary, written atomically.
  void save(const std::filesystem::path& file) const;
  // Throws policy::Error naming the file for a corrupt file or parameters of the wrong shape.
  static Follower load(const std::filesystem::path& file, InstructionEncoder encode);

  // Sets the libtorch CPU threads and glibc malloc's thresholds (dependencies.md section 5: big freed
  // tensor buffers are kept instead of being returned to the OS). Call once at start-up.
  static void configure_runtime(int threads);

  struct Impl;
  Impl& impl() noexcept { return *impl_; }  // for the training code of this layer

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace avln::policy
