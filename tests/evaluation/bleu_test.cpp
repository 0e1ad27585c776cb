// Corpus BLEU-4 on hand-computed cases: a perfect match, no matching 4-gram, clipping, the brevity
// penalty with the closest reference length, corpus (not sentence) averaging, bad input.
#include <gtest/gtest.h>

#include <avln/evaluation/bleu.hpp>
#include <avln/evaluation/error.hpp>
#include <cmath>
#include <sstream>

namespace avln::evaluation {
namespace {

Sentence words(const std::string& text) {
  std::istringstream in(text);
  Sentence out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

TEST(Bleu, PerfectMatchIsOne) {
  const std::vector<Sentence> h{words("walk past the table and stop at the door")};
  const std::vector<std::vector<Sentence>> r{{words("walk past the table and stop at the door")}};
  const auto s = corpus_bleu(h, r);
  EXPECT_DOUBLE_EQ(s.bleu, 1.0);
  EXPECT_DOUBLE_EQ(s.brevity_penalty, 1.0);
  for (double p : s.precisions) EXPECT_DOUBLE_EQ(p, 1.0);
}

TEST(Bleu, NoMatchingFourGramIsZero) {
  // Every unigram, bigram and trigram matches, no 4-gram does.
  const std::vector<Sentence> h{words("a b c x a b c")};
  const std::vector<std::vector<Sentence>> r{{words("a b c y a b c")}};
  const auto s = corpus_bleu(h, r);
  EXPECT_GT(s.precisions[2], 0.0);
  EXPECT_DOUBLE_EQ(s.precisions[3], 0.0);
  EXPECT_DOUBLE_EQ(s.bleu, 0.0);
}

TEST(Bleu, ClipsRepeatedWordsAtTheirMostGenerousReference) {
  // "the the the the": 4 unigrams, "the" occurs twice in the second reference -> p1 = 2/4.
  const std::vector<Sentence> h{words("the the the the")};
  const std::vector<std::vector<Sentence>> r{{words("the cat is here"), words("the the mat is")}};
  const auto s = corpus_bleu(h, r);
  EXPECT_DOUBLE_EQ(s.precisions[0], 0.5);
  EXPECT_DOUBLE_EQ(s.precisions[1], 1.0 / 3.0);  // "the the" once in a reference, 3 bigrams
  EXPECT_DOUBLE_EQ(s.bleu, 0.0);                 // no trigram "the the the"
}

TEST(Bleu, BrevityPenaltyUsesTheClosestReferenceLength) {
  // Hypothesis of 6 words, references of 4, 8 and 12 words: the closest are 4 and 8 (both 2 away),
  // the tie goes to the shorter, 4 < 6, so no penalty. With references of 8 and 12 only: r = 8.
  const Sentence hyp = words("go up the stairs turn left");
  const std::vector<Sentence> h{hyp};
  {
    const std::vector<std::vector<Sentence>> r{{words("go up the stairs"),
                                                words("go up the stairs turn left and stop"),
                                                words("go up the stairs turn left and stop by the bed")}};
    const auto s = corpus_bleu(h, r);
    EXPECT_EQ(s.reference_length, 4u);
    EXPECT_DOUBLE_EQ(s.brevity_penalty, 1.0);
    EXPECT_DOUBLE_EQ(s.bleu, 1.0);
  }
  {
    const std::vector<std::vector<Sentence>> r{{words("go up the stairs turn left and stop"),
                                                words("go up the stairs turn left and stop by the bed")}};
    const auto s = corpus_bleu(h, r);
    EXPECT_EQ(s.reference_length, 8u);
    EXPECT_EQ(s.hypothesis_length, 6u);
    EXPECT_NEAR(s.brevity_penalty, std::exp(1.0 - 8.0 / 6.0), 1e-15);
    EXPECT_NEAR(s.bleu, std::exp(1.0 - 8.0 / 6.0), 1e-15);  // every n-gram of the hypothesis matches
  }
}

TEST(Bleu, SumsCountsOverTheCorpus) {
  // Hypothesis 1 matches entirely (5 words), hypothesis 2 ("a b c d e") only its unigram "a".
  // p1 = 6/10, p2 = 4/8, p3 = 3/6, p4 = 2/4; c = r = 10.
  const std::vector<Sentence> h{words("v w x y z"), words("a b c d e")};
  const std::vector<std::vector<Sentence>> r{{words("v w x y z")}, {words("a q r s t")}};
  const auto s = corpus_bleu(h, r);
  EXPECT_DOUBLE_EQ(s.precisions[0], 0.6);
  EXPECT_DOUBLE_EQ(s.precisions[1], 0.5);
  EXPECT_DOUBLE_EQ(s.precisions[2], 0.5);
  EXPECT_DOUBLE_EQ(s.precisions[3], 0.5);
  EXPECT_NEAR(s.bleu, std::pow(0.6 * 0.5 * 0.5 * 0.5, 0.25), 1e-15);
}

TEST(Bleu, RefusesMismatchedOrMissingReferences) {
  const std::vector<Sentence> h{words("a b")};
  EXPECT_THROW(corpus_bleu(h, std::vector<std::vector<Sentence>>{}), Error);
  EXPECT_THROW(corpus_bleu(h, std::vector<std::vector<Sentence>>{{}}), Error);
  EXPECT_DOUBLE_EQ(
      corpus_bleu(std::vector<Sentence>{{}}, std::vector<std::vector<Sentence>>{{words("a")}}).bleu, 0.0);
}

}  // namespace
}  // namespace avln::evaluation
