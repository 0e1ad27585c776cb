// The speaker benches' training set: the synthetic world's training routes of 5-7 steps, each with an
// instruction of 24-32 words drawn uniformly from a vocabulary of 919 tokens (the real data's shapes;
// the peer, tests/bench/python/speaker_reference.py, draws the same).
// Usage: const auto routes = avln::bench::SpeakerRoutes(graph::Dataset::load("R2R_train.json"));
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <cstddef>
#include <random>
#include <string>
#include <vector>

namespace avln::bench {

inline constexpr std::size_t kSpeakerVocabulary = 919;  // tokens, <PAD> <UNK> <EOS> ... <BOS>

// "w" + the base-26 letters of i: distinct words that the tokenizer keeps whole.
inline std::string filler_word(std::size_t i) {
  std::string w = "w";
  do {
    w += static_cast<char>('a' + i % 26);
    i /= 26;
  } while (i > 0);
  return w;
}

struct SpeakerRoutes {
  explicit SpeakerRoutes(const graph::Dataset& dataset) {
    vocabulary = {"<PAD>", "<UNK>", "<EOS>"};
    for (std::size_t i = 0; vocabulary.size() + 1 < kSpeakerVocabulary; ++i)
      vocabulary.push_back(filler_word(i));
    vocabulary.push_back("<BOS>");
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<std::size_t> word(3, kSpeakerVocabulary - 2), length(24, 32);
    for (auto e : dataset.episodes()) {
      if (e.path.size() < 5 || e.path.size() > 7) continue;
      e.instruction.clear();
      for (std::size_t n = length(rng), k = 0; k < n; ++k)
        e.instruction += (k ? " " : "") + vocabulary[word(rng)];
      train.push_back(std::move(e));
    }
  }
  std::vector<std::string> vocabulary;
  std::vector<graph::Episode> train;
};

}  // namespace avln::bench
