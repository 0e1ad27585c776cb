// The follower's view encodings and environmental dropout: tied object words start as the instruction
// words' vectors, the bag passes rows through, one dropout mask per building and batch, and a
// checkpoint written before these options existed loads and scores as it did.
#include <gtest/gtest.h>

#include <avln/graph/io.hpp>
#include <avln/planners/active_navigator.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/policy/active_agent.hpp>
#include <avln/policy/error.hpp>
#include <map>

#include "checkpoint_bytes.hpp"
#include "policy_fixture.hpp"

namespace avln::policy {
namespace {

constexpr int kAngle = 128;

// A config over object words {tied word, a word no instruction has} and the fixture's vocabulary.
FollowerConfig tied_config(const test::PolicyData& w, const std::string& word) {
  auto c = test::small_config(w);
  c.observations.vocabulary = {word, "qqqnotaword"};
  c.observations.view_encoding = ViewEncoding::tied_words;
  c.feature_size = c.observations.feature_size();
  return c;
}

// An instruction word that the synthetic world's objects use too.
std::string shared_word(const test::PolicyData& w) {
  for (const auto& word : w.spec.vocabulary)
    if (w.vocabulary->id(word) != w.vocabulary->id("<UNK>")) return word;
  return {};
}

TEST(ViewEncoding, TiedObjectWordStartsAsTheInstructionWordsVector) {
  const auto& w = test::policy_world();
  const auto word = shared_word(w);
  ASSERT_FALSE(word.empty());
  const Follower f(tied_config(w, word), test::encoder(w), 3);
  const auto e = f.token_embedding(w.vocabulary->id(word));
  ASSERT_EQ(e.size(), 16u);

  planners::FeatureMatrix rows = planners::FeatureMatrix::Zero(3, 2 + kAngle);
  rows(0, 0) = 1;                          // the word alone covers the view
  rows(1, 0) = 0.25f, rows(1, 1) = 0.75f;  // area-weighted with the absent word
  rows(2, 1) = 1;                          // the absent word alone
  for (int k = 0; k < kAngle; ++k) rows(0, 2 + k) = rows(1, 2 + k) = 0.01f * k;
  const auto out = f.encode_views(rows);
  ASSERT_EQ(out.cols(), 16 + kAngle);
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(out(0, i), e[static_cast<std::size_t>(i)]) << i;
    EXPECT_NEAR(out(1, i), 0.25f * e[static_cast<std::size_t>(i)] + 0.75f * out(2, i), 1e-6f) << i;
  }
  EXPECT_EQ(out.block(0, 16, 2, kAngle), rows.block(0, 2, 2, kAngle));  // the angle passes unchanged
  // The absent word has a vector of its own, not <UNK>'s and not zero.
  const auto unk = f.token_embedding(w.vocabulary->id("<UNK>"));
  EXPECT_FALSE(out.row(2).head(16).isZero());
  EXPECT_NE(out(2, 0), unk[0]);
}

TEST(ViewEncoding, TiedWordsSurviveSaveAndLoad) {
  const auto& w = test::policy_world();
  const Follower f(tied_config(w, shared_word(w)), test::encoder(w), 4);
  const auto file = test::temp_dir("view_encoding_tied") / "model.pt";
  f.save(file);
  const auto g = Follower::load(file, test::encoder(w));
  EXPECT_EQ(g.config(), f.config());
  planners::FeatureMatrix rows = planners::FeatureMatrix::Zero(1, 2 + kAngle);
  rows(0, 0) = 0.5f, rows(0, 1) = 0.5f;
  EXPECT_EQ(g.encode_views(rows), f.encode_views(rows));
}

TEST(ViewEncoding, BagPassesRowsThroughAndWrongWidthIsAnError) {
  const auto& w = test::policy_world();
  const auto f = test::small_follower(w);
  const planners::FeatureMatrix rows = planners::FeatureMatrix::Random(4, f.config().feature_size);
  EXPECT_EQ(f.encode_views(rows), rows);
  EXPECT_THROW(f.encode_views(planners::FeatureMatrix::Zero(1, 3)), Error);
  EXPECT_THROW(f.token_embedding(-1), Error);
}

TEST(ViewEncoding, TiedWordsWithHashedDimensionsIsAnError) {
  ObservationSpec s;
  s.hash_dims = 8;
  auto json = s.to_json();
  json.replace(json.find("\"bag\""), 5, "\"tied_words\"");
  EXPECT_THROW(ObservationSpec::from_json(json, "m.pt"), Error);
}

// The active agent over a follower with graph features: both explorers explore, fold and finish, and a
// fold changes only the explored direction's logit.
TEST(ViewEncoding, TheActiveAgentExploresWithGraphFeatures) {
  const auto& w = test::policy_world();
  auto spec = w.spec;
  spec.graph_features = true;
  const auto observations = build_observations(spec, w.dir / "BBox", w.scans);
  auto c = test::small_config(w);
  c.observations = spec;
  c.feature_size = observations.features->feature_size();
  struct Folds : planners::ActiveNavigatorVisitor {
    std::size_t count = 0;
    void on_fold(std::span<const planners::DirectionEnd> ends, std::span<const planners::Logits> before,
                 std::span<const planners::Logits> after) override {
      for (std::size_t j = 0; j < ends.size(); ++j, ++count)
        for (Eigen::Index k = 0; k < before[j].size(); ++k)
          if (k != ends[j].direction) {
            EXPECT_EQ(after[j][k], before[j][k]);
          }
    }
  };
  for (const auto kind : {ExplorerKind::paper, ExplorerKind::released}) {
    ActiveAgent agent(Follower(c, test::encoder(w), 2), {.kind = kind, .knowledge = 12}, 1);
    planners::ActiveOptions options;
    options.gate = planners::ExplorationGate::all;
    options.navigation = {.choice = planners::Choice::argmax, .max_steps = 5};
    options.max_exploration_steps = 2;
    planners::ActiveNavigator nav(w.scans, agent, agent, options, observations.features.get());
    Folds folds;
    const auto runs = nav.run(test::episodes(w.val, 4), &folds);
    ASSERT_EQ(runs.size(), 4u);
    EXPECT_GT(folds.count, 0u);
  }
}

TEST(ViewEncoding, TheActiveAgentRefusesEncodingsItDoesNotTakeYet) {
  const auto& w = test::policy_world();
  const auto what = test::error_of<Error>(
      [&] { ActiveAgent(Follower(tied_config(w, shared_word(w)), test::encoder(w), 1), {}, 1); });
  EXPECT_NE(what.find("follower observations: the active agent needs the bag view encoding"),
            std::string::npos)
      << what;
}

// Four slots, two per building, with the same instruction and the same (all-ones) features: in
// training with only environmental dropout on, slots of one building score alike, the two buildings
// differently, and a new batch draws new masks.
TEST(EnvironmentDropout, OneMaskPerBuildingWithinABatch) {
  const auto& w = test::policy_world();
  auto c = test::small_config(w);
  c.dropout = 0;
  c.feature_dropout = 0;
  c.environment_dropout = 0.5;
  Follower f(c, test::encoder(w), 7);
  f.set_training(true);
  std::vector<std::string> scans;
  for (const auto& e : w.train)
    if (std::find(scans.begin(), scans.end(), e.scan) == scans.end()) scans.push_back(e.scan);
  ASSERT_GE(scans.size(), 2u);
  std::vector<graph::Episode> episodes;
  for (const auto& scan : {scans[0], scans[0], scans[1], scans[1]}) {
    auto e = w.train.front();
    e.scan = scan;
    e.instr_id = "e" + std::to_string(episodes.size());
    episodes.push_back(e);
  }
  const std::vector<graph::Candidate> candidates(3);
  auto score = [&] {
    std::vector<planners::StepObservation> obs(4);
    for (std::size_t i = 0; i < 4; ++i) {
      obs[i].slot = i;
      obs[i].episode = &episodes[i];
      obs[i].scan = &w.scans.scan(episodes[i].scan);
      obs[i].candidates = &candidates;
      obs[i].panorama = planners::FeatureMatrix::Ones(36, c.feature_size);
      obs[i].candidate_features = planners::FeatureMatrix::Ones(4, c.feature_size);
      obs[i].candidate_features.row(3).setZero();
    }
    std::vector<planners::Logits> logits;
    f.score(obs, logits);
    return logits;
  };
  f.begin(episodes);
  const auto first = score();
  const auto second = score();  // a later step of the same batch: the same masks
  f.end();
  EXPECT_TRUE(first[0].isApprox(first[1], 1e-6f));
  EXPECT_TRUE(first[2].isApprox(first[3], 1e-6f));
  EXPECT_FALSE(first[0].isApprox(first[2], 1e-3f));
  f.begin(episodes);
  const auto again = score();
  f.end();
  EXPECT_FALSE(again[0].isApprox(first[0], 1e-3f));  // a new batch, new masks
  // Evaluation mode: no masks, every slot alike.
  f.set_training(false);
  f.begin(episodes);
  const auto plain = score();
  f.end();
  EXPECT_TRUE(plain[0].isApprox(plain[2], 1e-6f));
  (void)second;
}

// What a checkpoint of the previous release holds: the same entries without view_encoding and
// graph_features (observations), forged by blanking those fields (environment_dropout 0 is not written).
TEST(ViewEncoding, CheckpointWithoutTheNewFieldsLoadsAndScoresUnchanged) {
  const auto& w = test::policy_world();
  const auto dir = test::temp_dir("view_encoding_old");
  auto f = test::small_follower(w, 9);
  f.save(dir / "new.pt");
  auto bytes = graph::read_text_file(dir / "new.pt");
  const std::string spec_fields = ", \"view_encoding\": \"bag\", \"graph_features\": false}";
  ASSERT_TRUE(test::replace_in_entry(bytes, spec_fields, std::string(spec_fields.size() - 1, ' ') + "}"));
  ASSERT_EQ(bytes.find("view_encoding"), std::string::npos);
  ASSERT_EQ(bytes.find("environment_dropout"), std::string::npos);
  test::write_file(dir / "old.pt", bytes);
  auto g = Follower::load(dir / "old.pt", test::encoder(w));
  EXPECT_EQ(g.config(), f.config());
  const auto episodes = test::episodes(w.val, 6);
  planners::Navigator a(w.scans, f, {.choice = planners::Choice::argmax}, &w.features());
  planners::Navigator b(w.scans, g, {.choice = planners::Choice::argmax}, &w.features());
  const auto ra = a.run(episodes), rb = b.run(episodes);
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t i = 0; i < ra.size(); ++i) EXPECT_EQ(ra[i].trajectory, rb[i].trajectory);
}

}  // namespace
}  // namespace avln::policy
