// The MP/EnvDrop tokenizer rule, the vocabulary and the encoding of docs/agent.md 1.1.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <avln/graph/data/tokenizer.hpp>
#include <avln/graph/error.hpp>

#include "test_data.hpp"

namespace {

using avln::graph::split_sentence;
using avln::graph::Vocabulary;
using Tokens = std::vector<std::string>;

TEST(Tokenizer, SplitsOnNonWordRuns) {
  EXPECT_EQ(split_sentence("Walk past the Sofa, then STOP."),
            (Tokens{"walk", "past", "the", "sofa", ",", "then", "stop", "."}));
}

TEST(Tokenizer, ExplodesPunctuationButKeepsDots) {
  EXPECT_EQ(split_sentence("it's here!? wait.. ok"),
            (Tokens{"it", "'", "s", "here", "!", "?", "wait", "..", "ok"}));
  EXPECT_EQ(split_sentence("a...b"), (Tokens{"a", "...", "b"}));
}

TEST(Tokenizer, KeepsPiecesWithInnerSpacesWhole) {
  // "\" ." has a space inside, so it is not punctuation-only: Python keeps it as one token.
  EXPECT_EQ(split_sentence("stop \" . now"), (Tokens{"stop", "\" .", "now"}));
  EXPECT_EQ(split_sentence("go . . on"), (Tokens{"go", ". .", "on"}));
}

TEST(Tokenizer, UnderscoreIsAWordCharButPunctuation) {
  EXPECT_EQ(split_sentence("__"), (Tokens{"_", "_"}));
  EXPECT_EQ(split_sentence("a_b"), (Tokens{"a_b"}));
}

TEST(Tokenizer, EmptyAndBlank) {
  EXPECT_TRUE(split_sentence("").empty());
  EXPECT_TRUE(split_sentence("  \t\n").empty());
}

RC_GTEST_PROP(Tokenizer, TokensAreLowercaseStrippedAndNonEmpty, (const std::string& text)) {
  for (const auto& token : split_sentence(text)) {
    RC_ASSERT(!token.empty());
    RC_ASSERT(token.front() != ' ' && token.back() != ' ');
    for (char c : token) RC_ASSERT(!(c >= 'A' && c <= 'Z'));
  }
}

Vocabulary small_vocab() {
  return Vocabulary::from_tokens({"<PAD>", "<UNK>", "<EOS>", "walk", "the"}, "v.txt");
}

TEST(Vocabulary, AppendsBos) {
  const Vocabulary v = small_vocab();
  EXPECT_EQ(v.size(), 6u);
  EXPECT_EQ(v.bos(), 5);
  EXPECT_EQ(v.token(5), "<BOS>");
  EXPECT_EQ(v.id("walk"), 3);
  EXPECT_EQ(v.id("sofa"), Vocabulary::kUnk);
}

TEST(Vocabulary, EncodePadsAndCuts) {
  const Vocabulary v = small_vocab();
  EXPECT_EQ(*v.encode("Walk the sofa", 8), (std::vector<int>{5, 3, 4, 1, 2, 0, 0, 0}));
  EXPECT_EQ(*v.encode("Walk the sofa", 5), (std::vector<int>{5, 3, 4, 1, 2}));
  EXPECT_EQ(*v.encode("Walk the sofa", 4), (std::vector<int>{5, 3, 4, 2}));
  EXPECT_FALSE(v.encode(" ", 8).has_value());
}

TEST(Vocabulary, SaveLoadRoundTrip) {
  const auto dir = avln::test::temp_dir("vocab");
  const Vocabulary v = small_vocab();
  v.save(dir / "vocab.txt");
  const Vocabulary back = Vocabulary::load(dir / "vocab.txt");
  EXPECT_EQ(back.tokens(), v.tokens());
}

TEST(VocabularyErrors, MissingSpecialTokens) {
  try {
    Vocabulary::from_tokens({"walk", "<PAD>", "<UNK>", "<EOS>"}, "v.txt");
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "v.txt: line 1: a vocabulary must start with <PAD>, <UNK>, <EOS>");
  }
}

TEST(VocabularyErrors, DuplicateToken) {
  try {
    Vocabulary::from_tokens({"<PAD>", "<UNK>", "<EOS>", "walk", "walk"}, "v.txt");
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "v.txt: line 5: duplicate token 'walk'");
  }
}

TEST(VocabularyErrors, EmptyLine) {
  const auto file =
      avln::test::write_file(avln::test::temp_dir("vocab-empty") / "v.txt", "<PAD>\n<UNK>\n<EOS>\n\nwalk\n");
  try {
    Vocabulary::load(file);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": line 4: empty token");
  }
}

TEST(VocabularyReal, TrainStatistics) {
  AVLN_REQUIRE_DATA();
  const auto dir = avln::test::data_dir() / "R2R";
  const auto train = avln::graph::Dataset::load(dir / "R2R_train.json");
  const auto val = avln::graph::Dataset::load(dir / "R2R_val_seen.json");
  auto mean_tokens = [](const avln::graph::Dataset& data) {
    double total = 0;
    for (const auto& ep : data.episodes())
      total += static_cast<double>(split_sentence(ep.instruction).size());
    return total / static_cast<double>(data.episodes().size());
  };
  EXPECT_NEAR(mean_tokens(train), 29.4097, 1e-4);  // docs/conventions.md 3.2: 29.4
  EXPECT_NEAR(mean_tokens(val), 29.6562, 1e-4);    // docs/conventions.md 3.2: 29.7
  const Vocabulary vocab = Vocabulary::build({&train}, 5);
  // 990 file lines (3 specials + 987 words with count >= 5); <BOS> makes 991 ids. The released
  // train_vocab.txt has 991 lines (992 ids): one word more than this train file gives.
  EXPECT_EQ(vocab.size(), 991u);
  EXPECT_EQ(vocab.token(3), "the");  // the most frequent words
  EXPECT_EQ(vocab.token(4), ".");
  for (const auto& ep : val.episodes()) {
    const auto ids = vocab.encode(ep.instruction, 80);
    ASSERT_TRUE(ids.has_value());
    ASSERT_EQ(ids->size(), 80u);
    EXPECT_EQ(ids->front(), vocab.bos());
  }
}

}  // namespace
