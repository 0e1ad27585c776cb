// Corpus BLEU (Papineni et al., 2002), as speaker papers report it: for n = 1..4 the modified n-gram
// precision (each hypothesis n-gram counted at most as often as it occurs in one reference, the most
// generous one), summed over the corpus; their geometric mean times the brevity penalty
// exp(1 - r / c) when the corpus hypothesis length c is at most the reference length r, where r sums
// each hypothesis's closest reference length (ties: the shorter). No smoothing: a corpus without a
// matching 4-gram scores 0. (EnvDrop's script takes each hypothesis's shortest reference instead of
// the closest; the two differ only through the brevity penalty.)
// Usage: auto s = avln::evaluation::corpus_bleu({{"walk", "left"}}, {{{"walk", "left"}}});
//        s.bleu == 1.0
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace avln::evaluation {

using Sentence = std::vector<std::string>;

struct BleuScore {
  double bleu = 0;
  std::array<double, 4> precisions{};  // modified n-gram precisions, n = 1..4
  double brevity_penalty = 0;
  std::size_t hypothesis_length = 0;  // c
  std::size_t reference_length = 0;   // r
};

// references[i] holds the reference sentences of hypotheses[i] (at least one). Throws
// evaluation::Error for different counts or a hypothesis without references.
BleuScore corpus_bleu(std::span<const Sentence> hypotheses,
                      std::span<const std::vector<Sentence>> references);

}  // namespace avln::evaluation
