// The follower as a scorer: logit shapes, STOP, candidate padding, save/load, checkpoint kind and
// format, bad input; on the synthetic world, and once on real episodes.
#include <gtest/gtest.h>

#include <avln/graph/io.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/policy/error.hpp>
#include <fstream>
#include <map>

#include "checkpoint_bytes.hpp"
#include "policy_fixture.hpp"

namespace avln::policy {
namespace {

// Keeps the logits of every step, per slot.
struct LogitRecorder : planners::NavigatorVisitor {
  std::map<std::size_t, std::vector<planners::Logits>> logits;
  std::map<std::size_t, std::vector<int>> sizes;
  void on_step(int, std::span<const planners::StepObservation> obs, std::span<const planners::Logits> l,
               std::span<const int>) override {
    for (std::size_t j = 0; j < obs.size(); ++j) {
      logits[obs[j].slot].push_back(l[j]);
      sizes[obs[j].slot].push_back(obs[j].stop_action() + 1);
    }
  }
};

LogitRecorder run(Follower& f, const test::PolicyData& d, std::span<const graph::Episode> episodes,
                  int max_steps = 3) {
  planners::Navigator nav(d.scans, f, {.choice = planners::Choice::teacher, .max_steps = max_steps},
                          &d.features());
  LogitRecorder r;
  nav.run(episodes, &r);
  return r;
}

TEST(Follower, OneLogitPerCandidateAndStopScoresZero) {
  const auto& w = test::policy_world();
  auto f = test::small_follower(w);
  const auto episodes = test::episodes(w.train, 6);
  const auto r = run(f, w, episodes);
  ASSERT_EQ(r.logits.size(), 6u);
  for (const auto& [slot, steps] : r.logits)
    for (std::size_t t = 0; t < steps.size(); ++t) {
      ASSERT_EQ(steps[t].size(), r.sizes.at(slot)[t]);
      EXPECT_EQ(steps[t][steps[t].size() - 1], 0.0f);  // the STOP feature is all zeros
      EXPECT_TRUE(steps[t].allFinite());
    }
}

TEST(Follower, CandidatePaddingOfOtherEpisodesDoesNotChangeLogits) {
  const auto& w = test::policy_world();
  auto f = test::small_follower(w);
  auto episodes = test::episodes(w.train, 5, 3);
  for (auto& e : episodes) e.instruction = episodes[0].instruction;  // same length: same encoder padding
  const auto alone = run(f, w, std::span(episodes).first(1));
  const auto batch = run(f, w, episodes);
  ASSERT_EQ(alone.logits.at(0).size(), batch.logits.at(0).size());
  for (std::size_t t = 0; t < alone.logits.at(0).size(); ++t)
    EXPECT_TRUE(alone.logits.at(0)[t].isApprox(batch.logits.at(0)[t], 1e-5f)) << "step " << t;
}

TEST(Follower, AnEpisodesLogitsDoNotDependOnTheInstructionsOfItsBatch) {
  // Alone, the episode's instruction is its batch's widest (no padding); in the batch, another one is
  // longer. The max-pooled initial state takes a padding zero either way (docs/agent.md 1.2), so the
  // rollout is the same: evaluation does not depend on --batch or --shard, nor a data-parallel rank's
  // shard on the other ranks' episodes.
  const auto& w = test::policy_world();
  auto f = test::small_follower(w);
  auto episodes = test::episodes(w.train, 2, 3);
  episodes[0].instruction = "stop";  // 3 tokens: some features are negative at all of them
  episodes[1].instruction = "walk past the table and wait there by the door";
  const auto alone = run(f, w, std::span(episodes).first(1));
  const auto batch = run(f, w, episodes);
  ASSERT_EQ(alone.logits.at(0).size(), batch.logits.at(0).size());
  for (std::size_t t = 0; t < alone.logits.at(0).size(); ++t)
    EXPECT_TRUE(alone.logits.at(0)[t].isApprox(batch.logits.at(0)[t], 1e-5f)) << "step " << t;
}

TEST(Follower, SaveThenLoadGivesIdenticalLogits) {
  const auto& w = test::policy_world();
  auto f = test::small_follower(w, 5);
  const auto file = test::temp_dir("follower_save") / "model.pt";
  f.save(file);
  auto g = Follower::load(file, test::encoder(w));
  EXPECT_EQ(g.config(), f.config());
  EXPECT_EQ(g.parameter_count(), f.parameter_count());
  const auto episodes = test::episodes(w.train, 8);
  const auto a = run(f, w, episodes), b = run(g, w, episodes);
  for (const auto& [slot, steps] : a.logits)
    for (std::size_t t = 0; t < steps.size(); ++t) EXPECT_EQ(steps[t], b.logits.at(slot)[t]);
}

TEST(Follower, SameSeedSameModelAndDifferentSeedsDifferentModels) {
  const auto& w = test::policy_world();
  auto f = test::small_follower(w, 1), g = test::small_follower(w, 2), h = test::small_follower(w, 1);
  const auto episodes = test::episodes(w.train, 1);
  const auto first = run(f, w, episodes).logits.at(0)[0];
  EXPECT_NE(first, run(g, w, episodes).logits.at(0)[0]);
  EXPECT_EQ(first, run(h, w, episodes).logits.at(0)[0]);  // g's construction did not move h's seed
}

TEST(Follower, CorruptCheckpointIsAnError) {
  const auto file = test::write_file(test::temp_dir("follower_corrupt") / "model.pt", "not a checkpoint");
  const auto what = test::error_of<Error>([&] { Follower::load(file, {}); });
  EXPECT_NE(what.find(file.string() + ": not a readable avln checkpoint (corrupt"), std::string::npos)
      << what;
}

TEST(Follower, TruncatedCheckpointIsAnError) {
  const auto& w = test::policy_world();
  auto f = test::small_follower(w);
  const auto dir = test::temp_dir("follower_truncated");
  f.save(dir / "model.pt");
  const auto bytes = graph::read_text_file(dir / "model.pt");
  test::write_file(dir / "cut.pt", bytes.substr(0, bytes.size() / 2));
  const auto what = test::error_of<Error>([&] { Follower::load(dir / "cut.pt", {}); });
  EXPECT_NE(what.find((dir / "cut.pt").string() + ": "), std::string::npos) << what;
}

TEST(Follower, CheckpointOfAnotherKindIsAnError) {
  const auto& w = test::policy_world();
  const auto dir = test::temp_dir("follower_kind");
  test::small_follower(w).save(dir / "model.pt");
  auto bytes = graph::read_text_file(dir / "model.pt");
  ASSERT_TRUE(test::replace_in_entry(bytes, test::pickled("follower"), test::pickled("explorer")));
  test::write_file(dir / "explorer.pt", bytes);
  const auto what = test::error_of<Error>([&] { Follower::load(dir / "explorer.pt", {}); });
  EXPECT_EQ(what, (dir / "explorer.pt").string() +
                      ": avln/kind: an explorer checkpoint, expected a follower checkpoint");
}

TEST(Follower, CheckpointOfAnotherFormatIsAnError) {
  const auto& w = test::policy_world();
  const auto dir = test::temp_dir("follower_format");
  test::small_follower(w).save(dir / "model.pt");
  auto bytes = graph::read_text_file(dir / "model.pt");
  const std::string format = test::pickled("avln/format") + "q\x01K";  // the key, its memo, BININT1
  ASSERT_TRUE(test::replace_in_entry(bytes, format + '\x02', format + '\x05'));
  test::write_file(dir / "future.pt", bytes);
  const auto what = test::error_of<Error>([&] { Follower::load(dir / "future.pt", {}); });
  EXPECT_EQ(what, (dir / "future.pt").string() + ": avln/format: format 5, this avln reads format 2");
}

TEST(Follower, ObservationSizeMismatchIsAnError) {
  const auto& w = test::policy_world();
  auto c = test::small_config(w);
  c.feature_size += 4;
  c.observations.vocabulary.insert(c.observations.vocabulary.end(), {"w1", "w2", "w3", "w4"});
  Follower f(c, test::encoder(w), 1);
  const auto episodes = test::episodes(w.train, 1);
  const auto what = test::error_of<Error>([&] { run(f, w, episodes); });
  EXPECT_NE(what.find("instr_id " + episodes[0].instr_id + ": observation " + episodes[0].start()),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("36x" + std::to_string(c.feature_size)), std::string::npos) << what;
}

TEST(Follower, InstructionWithoutTokensIsAnError) {
  const auto& w = test::policy_world();
  auto f = test::small_follower(w);
  auto episodes = test::episodes(w.train, 1);
  episodes[0].instruction = "";
  const auto what = test::error_of<Error>([&] { run(f, w, episodes); });
  EXPECT_EQ(what, "instr_id " + episodes[0].instr_id + ": the instruction encodes to fewer than 3 tokens");
}

TEST(Follower, TokenOutsideTheVocabularyIsAnError) {
  const auto& w = test::policy_world();
  Follower f(
      test::small_config(w),
      [](const std::string&) {
        return std::vector<std::int64_t>{5, 100000, 2};
      },
      1);
  const auto episodes = test::episodes(w.train, 1);
  const auto what = test::error_of<Error>([&] { run(f, w, episodes); });
  EXPECT_NE(what.find("instr_id " + episodes[0].instr_id + ": token 100000"), std::string::npos) << what;
}

TEST(Follower, BadConfigIsAnError) {
  const auto& w = test::policy_world();
  auto c = test::small_config(w);
  c.hidden = 33;
  EXPECT_NE(test::error_of<Error>([&] { Follower(c, {}, 1); }).find("follower hidden"), std::string::npos);
  c = test::small_config(w);
  c.feature_size += 1;  // the spec describes one column less
  EXPECT_NE(test::error_of<Error>([&] { Follower(c, {}, 1); }).find("follower observations"),
            std::string::npos);
}

TEST(FollowerRealData, ScoresRealEpisodesOverTheirObjectObservations) {
  AVLN_REQUIRE_DATA();
  const auto& d = test::real_policy_data();
  auto f = test::small_follower(d);
  const auto episodes = test::episodes(d.val, 4);
  const auto r = run(f, d, episodes, 4);
  ASSERT_EQ(r.logits.size(), 4u);
  for (const auto& [slot, steps] : r.logits)
    for (const auto& l : steps) {
      EXPECT_TRUE(l.allFinite());
      EXPECT_EQ(l[l.size() - 1], 0.0f);
    }
}

}  // namespace
}  // namespace avln::policy
