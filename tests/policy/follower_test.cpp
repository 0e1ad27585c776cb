// The follower as a scorer: logit shapes, STOP, candidate padding, save/load, bad input.
#include <gtest/gtest.h>

#include <avln/planners/navigator.hpp>
#include <avln/policy/error.hpp>
#include <fstream>

#include "policy_fixture.hpp"

namespace avln::policy {
namespace {

using test::HashObservations;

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

LogitRecorder run(Follower& f, const planners::ObservationSource& obs,
                  std::span<const graph::Episode> episodes, int max_steps = 3) {
  planners::Navigator nav(test::real_scans(), f,
                          {.choice = planners::Choice::teacher, .max_steps = max_steps}, &obs);
  LogitRecorder r;
  nav.run(episodes, &r);
  return r;
}

TEST(Follower, OneLogitPerCandidateAndStopScoresZero) {
  AVLN_REQUIRE_DATA();
  HashObservations obs(8);
  auto f = test::small_follower(obs.feature_size());
  const auto episodes = test::val_seen_episodes(6);
  const auto r = run(f, obs, episodes);
  ASSERT_EQ(r.logits.size(), 6u);
  for (const auto& [slot, steps] : r.logits)
    for (std::size_t t = 0; t < steps.size(); ++t) {
      ASSERT_EQ(steps[t].size(), r.sizes.at(slot)[t]);
      EXPECT_EQ(steps[t][steps[t].size() - 1], 0.0f);  // the STOP feature is all zeros
      EXPECT_TRUE(steps[t].allFinite());
    }
}

TEST(Follower, CandidatePaddingOfOtherEpisodesDoesNotChangeLogits) {
  AVLN_REQUIRE_DATA();
  HashObservations obs(8);
  auto f = test::small_follower(obs.feature_size());
  auto episodes = test::val_seen_episodes(5, 100);
  for (auto& e : episodes) e.instruction = episodes[0].instruction;  // same length: same encoder padding
  const auto alone = run(f, obs, std::span(episodes).first(1));
  const auto batch = run(f, obs, episodes);
  ASSERT_EQ(alone.logits.at(0).size(), batch.logits.at(0).size());
  for (std::size_t t = 0; t < alone.logits.at(0).size(); ++t)
    EXPECT_TRUE(alone.logits.at(0)[t].isApprox(batch.logits.at(0)[t], 1e-5f)) << "step " << t;
}

TEST(Follower, SaveThenLoadGivesIdenticalLogits) {
  AVLN_REQUIRE_DATA();
  HashObservations obs(8);
  auto f = test::small_follower(obs.feature_size(), 5);
  const auto file = test::temp_dir("follower_save") / "model.pt";
  f.save(file);
  auto g = Follower::load(file, test::encoder(test::val_seen_vocabulary(), 40));
  EXPECT_EQ(g.config(), f.config());
  EXPECT_EQ(g.parameter_count(), f.parameter_count());
  const auto episodes = test::val_seen_episodes(8);
  const auto a = run(f, obs, episodes), b = run(g, obs, episodes);
  for (const auto& [slot, steps] : a.logits)
    for (std::size_t t = 0; t < steps.size(); ++t) EXPECT_EQ(steps[t], b.logits.at(slot)[t]);
}

TEST(Follower, DifferentSeedsGiveDifferentModels) {
  AVLN_REQUIRE_DATA();
  HashObservations obs(8);
  auto f = test::small_follower(obs.feature_size(), 1), g = test::small_follower(obs.feature_size(), 2);
  const auto episodes = test::val_seen_episodes(1);
  EXPECT_NE(run(f, obs, episodes).logits.at(0)[0], run(g, obs, episodes).logits.at(0)[0]);
}

TEST(Follower, CorruptCheckpointIsAnError) {
  const auto file = test::write_file(test::temp_dir("follower_corrupt") / "model.pt", "not a checkpoint");
  try {
    Follower::load(file, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos) << e.what();
  }
}

TEST(Follower, TruncatedCheckpointIsAnError) {
  AVLN_REQUIRE_DATA();
  auto f = test::small_follower(136);
  const auto dir = test::temp_dir("follower_truncated");
  f.save(dir / "model.pt");
  std::ifstream in(dir / "model.pt", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  test::write_file(dir / "cut.pt", bytes.substr(0, bytes.size() / 2));
  try {
    Follower::load(dir / "cut.pt", {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.pt"), std::string::npos) << e.what();
  }
}

TEST(Follower, ObservationSizeMismatchIsAnError) {
  AVLN_REQUIRE_DATA();
  HashObservations obs(8);
  auto f = test::small_follower(obs.feature_size() + 4);
  const auto episodes = test::val_seen_episodes(1);
  try {
    run(f, obs, episodes);
    FAIL();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(episodes[0].instr_id), std::string::npos) << what;
    EXPECT_NE(what.find("observation " + episodes[0].start()), std::string::npos) << what;
    EXPECT_NE(what.find("36x140"), std::string::npos) << what;
  }
}

TEST(Follower, InstructionWithoutTokensIsAnError) {
  AVLN_REQUIRE_DATA();
  HashObservations obs(8);
  auto f = test::small_follower(obs.feature_size());
  auto episodes = test::val_seen_episodes(1);
  episodes[0].instruction = "";
  try {
    run(f, obs, episodes);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(episodes[0].instr_id + ": instruction"), std::string::npos)
        << e.what();
  }
}

TEST(Follower, TokenOutsideTheVocabularyIsAnError) {
  AVLN_REQUIRE_DATA();
  HashObservations obs(8);
  auto c = test::small_config(obs.feature_size());
  Follower f(
      c,
      [](const std::string&) {
        return std::vector<std::int64_t>{5, 100000, 2};
      },
      1);
  const auto episodes = test::val_seen_episodes(1);
  try {
    run(f, obs, episodes);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("token 100000"), std::string::npos) << e.what();
  }
}

TEST(Follower, BadConfigIsAnError) {
  AVLN_REQUIRE_DATA();
  auto c = test::small_config(100);
  c.hidden = 33;
  EXPECT_THROW(Follower(c, {}, 1), Error);
  c = test::small_config(64);  // not more than the 128 angle columns
  EXPECT_THROW(Follower(c, {}, 1), Error);
}

}  // namespace
}  // namespace avln::policy
