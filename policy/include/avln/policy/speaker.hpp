// EnvDrop's speaker: from the observations along a route to an instruction. An encoder reads the
// candidate row of each action taken (a BiLSTM), attends with it over that step's panorama, and reads
// the attended views (a second BiLSTM); an LSTM decoder over the vocabulary attends over the encoded
// route at every word (docs/agent.md 6.1). It scores instructions for a route (teacher forcing: the
// beam search's speaker score) and writes instructions for routes (back-translation). libtorch stays
// behind the pimpl.
// Usage: avln::policy::Speaker s({.vocabulary = words, .feature_size = obs.features->feature_size(),
//                                 .observations = spec}, 1);
//        auto route = avln::planners::observe_route(scans, *obs.features, episode);
//        auto lp = s.token_log_probs({&route, 1}, {&tokens, 1});  // per token after <BOS>
//        auto words = s.generate({&route, 1}, {});                 // greedy, <UNK> banned
//        s.save("speaker.pt");  auto t = avln::policy::Speaker::load("speaker.pt");
//
// Tokens are ids of the speaker's vocabulary (graph::Vocabulary layout: <PAD> 0, <UNK> 1, <EOS> 2,
// <BOS> last). Threads: one Speaker serves one thread at a time. Checkpoint entries: "avln/kind" =
// "speaker", "avln/observations", "speaker/config", "speaker/vocabulary", "speaker/<parameter>".
#pragma once

#include <avln/graph/data/tokenizer.hpp>
#include <avln/planners/route_observation.hpp>
#include <avln/policy/observation_spec.hpp>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace avln::policy {

struct SpeakerConfig {
  std::vector<std::string> vocabulary;  // token list, index = id, <BOS> last
  int feature_size = 0;                 // columns of a feature row (observations.feature_size())
  int angle_size = 128;                 // columns after the visual ones that are not dropped out
  int word_embedding = 128;             // EnvDrop 256
  int hidden = 256;                     // EnvDrop 512; each encoder direction has hidden / 2
  double dropout = 0.5;                 // EnvDrop 0.6
  double feature_dropout = 0.3;         // of the visual columns, per entry
  int max_instruction_length = 80;      // tokens with <BOS> and <EOS>, in training and when generating
  ObservationSpec observations;

  bool operator==(const SpeakerConfig&) const = default;
  // One-line JSON of the sizes (not the vocabulary or observations), and its inverse (throws
  // policy::Error naming `source`).
  std::string to_json() const;
  static SpeakerConfig from_json(const std::string& json, std::vector<std::string> vocabulary,
                                 ObservationSpec observations, const std::string& source);
};

struct GenerateOptions {
  bool sample = false;     // false: argmax at every word; true: a sample of the softmax
  std::uint64_t seed = 0;  // sampling: route i draws from a stream of (seed, keys[i])
  int max_length = 0;      // words per instruction; 0: max_instruction_length - 2
  int min_length = 0;      // words before <EOS> may end the instruction (back-translation: 1)
  // Empty, or one factor per visual column (the columns before the angle feature): every panorama
  // and action row of the routes is multiplied by it first (the environmental-dropout mask of an
  // on-the-fly back-translated batch, policy/back_translation.hpp).
  std::vector<float> visual_mask = {};
};

class Speaker {
 public:
  // `seed` initialises the parameters (libtorch's global generator, restored afterwards).
  Speaker(SpeakerConfig config, std::uint64_t seed);
  ~Speaker();
  Speaker(Speaker&&) noexcept;
  Speaker& operator=(Speaker&&) noexcept;

  const SpeakerConfig& config() const noexcept;
  const graph::Vocabulary& vocabulary() const noexcept;
  // Training mode turns dropout and feature dropout on; evaluation mode (the default) off.
  void set_training(bool training);
  bool training() const noexcept;
  std::size_t parameter_count() const;

  // [<BOS>] + ids + [<EOS>] of an instruction, cut to max_instruction_length (last = <EOS>); empty
  // when it has no word.
  std::vector<std::int64_t> encode(const std::string& instruction) const;
  // The words of generated ids, joined by spaces (what graph::Tokenizer splits back into the ids).
  std::string decode(std::span<const std::int64_t> words) const;

  // Teacher-forced log-probability of each token of tokens[i] after <BOS>, through its first <EOS>
  // (or its end), given routes[i]. Throws policy::Error for shape mismatches, ids outside the
  // vocabulary, a sequence not starting with <BOS>, or an empty route.
  std::vector<std::vector<double>> token_log_probs(std::span<const planners::RouteObservation> routes,
                                                   std::span<const std::vector<std::int64_t>> tokens);
  // One instruction per route: word ids without <BOS> and <EOS>. <UNK>, <PAD> and <BOS> are never
  // emitted; generation stops at <EOS> or max_length words. Throws policy::Error for a visual_mask of
  // another size than the visual columns. Sampling uses keys[i] (say, instr_id) so
  // that a route's instruction does not depend on its batch (keys may be empty for argmax).
  std::vector<std::vector<std::int64_t>> generate(std::span<const planners::RouteObservation> routes,
                                                  const GenerateOptions& options,
                                                  std::span<const std::string> keys = {});

  // Parameters with the config, vocabulary and observations, written atomically.
  void save(const std::filesystem::path& file) const;
  // Throws policy::Error naming the file for a corrupt file, another kind (a follower's), or
  // parameters of the wrong shape.
  static Speaker load(const std::filesystem::path& file);

  struct Impl;

 private:
  friend struct SpeakerAccess;
  std::unique_ptr<Impl> impl_;
};

}  // namespace avln::policy
