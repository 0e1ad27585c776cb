// Training: imitation reduces the loss, A2C runs, resume is bit-exact, bad checkpoints and runs.
#include <gtest/gtest.h>

#include <avln/evaluation/evaluator.hpp>
#include <avln/graph/io.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/trainer.hpp>
#include <avln/policy/training_run.hpp>
#include <cmath>
#include <sstream>

#include "policy_fixture.hpp"

namespace avln::policy {
namespace {

using test::HashObservations;

TrainOptions options(Feedback feedback = Feedback::teacher) {
  TrainOptions o;
  o.batch = 4;
  o.seed = 3;
  o.feedback = feedback;
  o.learning_rate = 3e-3;
  o.max_steps = 8;
  return o;
}

std::vector<graph::EpisodeResult> argmax(Follower& f, const planners::ObservationSource& obs,
                                         std::span<const graph::Episode> episodes) {
  return run_follower(f, test::real_scans(), obs, episodes, 8, 8);
}

TEST(Trainer, ImitationReducesTheLoss) {
  AVLN_REQUIRE_DATA();
  HashObservations obs(8);
  auto f = test::small_follower(obs.feature_size());
  const auto train = test::val_seen_episodes(8);
  FollowerTrainer t(f, test::real_scans(), obs, train, options());
  const double before = t.imitation_loss(train);
  for (int i = 0; i < 30; ++i) t.step();
  const double after = t.imitation_loss(train);
  EXPECT_EQ(t.iteration(), 30);
  EXPECT_LT(after, 0.8 * before) << before << " -> " << after;
}

TEST(Trainer, SampleAndMixFeedbackGiveFiniteLosses) {
  AVLN_REQUIRE_DATA();
  HashObservations obs(8);
  for (auto feedback : {Feedback::sample, Feedback::mix})
    for (auto reward : {RewardKind::paper, RewardKind::envdrop}) {
      auto f = test::small_follower(obs.feature_size());
      auto o = options(feedback);
      o.reward = reward;
      FollowerTrainer t(f, test::real_scans(), obs, test::val_seen_episodes(8), o);
      for (int i = 0; i < 2; ++i) {
        const auto l = t.step();
        EXPECT_TRUE(std::isfinite(l.a2c) && std::isfinite(l.total));
        EXPECT_NE(l.a2c, 0.0);
        EXPECT_EQ(l.imitation != 0.0, feedback == Feedback::mix);
      }
    }
}

TEST(Trainer, ResumeGivesTheSameParametersAsAnUninterruptedRun) {
  AVLN_REQUIRE_DATA();
  HashObservations obs(8);
  const auto train = test::val_seen_episodes(10);
  const auto dir = test::temp_dir("trainer_resume");
  auto a = test::small_follower(obs.feature_size());
  {
    FollowerTrainer t(a, test::real_scans(), obs, train, options(Feedback::mix));
    for (int i = 0; i < 5; ++i) t.step();
  }
  auto b = test::small_follower(obs.feature_size());
  {
    FollowerTrainer t(b, test::real_scans(), obs, train, options(Feedback::mix));
    for (int i = 0; i < 2; ++i) t.step();
    t.save_checkpoint(dir / "checkpoint.pt");
  }
  auto c =
      test::small_follower(obs.feature_size(), 99);  // other initial parameters: all must come from the file
  FollowerTrainer t(c, test::real_scans(), obs, train, options(Feedback::mix));
  t.load_checkpoint(dir / "checkpoint.pt");
  EXPECT_EQ(t.iteration(), 2);
  for (int i = 0; i < 3; ++i) t.step();
  a.save(dir / "a.pt");
  c.save(dir / "c.pt");
  EXPECT_EQ(graph::read_text_file(dir / "a.pt"), graph::read_text_file(dir / "c.pt"));
  const auto episodes = test::val_seen_episodes(6, 200);
  const auto ra = argmax(a, obs, episodes), rc = argmax(c, obs, episodes);
  for (std::size_t i = 0; i < ra.size(); ++i) EXPECT_EQ(ra[i].trajectory, rc[i].trajectory);
}

class TrainerCheckpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    if (test::data_dir().empty()) GTEST_SKIP() << "real data not found (AVLN_DATA)";
    dir = test::temp_dir("trainer_checkpoint");
    auto f = test::small_follower(obs.feature_size());
    FollowerTrainer t(f, test::real_scans(), obs, test::val_seen_episodes(4), options());
    t.step();
    t.save_checkpoint(dir / "checkpoint.pt");
  }
  std::string load_error(Follower& f, TrainOptions o = options()) {
    FollowerTrainer t(f, test::real_scans(), obs, test::val_seen_episodes(4), o);
    try {
      t.load_checkpoint(dir / "checkpoint.pt");
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
  HashObservations obs{8};
  std::filesystem::path dir;
};

TEST_F(TrainerCheckpoint, OfAnotherSizeIsAnError) {
  auto f = test::small_follower(obs.feature_size(), 1, 48);
  const auto what = load_error(f);
  EXPECT_NE(what.find((dir / "checkpoint.pt").string() + ": follower config"), std::string::npos) << what;
  EXPECT_NE(what.find("another size"), std::string::npos) << what;
}

TEST_F(TrainerCheckpoint, WithAnotherVocabularyIsAnError) {
  auto c = test::small_config(obs.feature_size());
  c.vocabulary.push_back("zebra");
  Follower f(c, test::encoder(test::val_seen_vocabulary(), 40), 1);
  const auto what = load_error(f);
  EXPECT_NE(what.find("checkpoint.pt: vocabulary"), std::string::npos) << what;
}

TEST_F(TrainerCheckpoint, WithOtherTrainingOptionsIsAnError) {
  auto f = test::small_follower(obs.feature_size());
  auto o = options();
  o.ml_weight = 0.5;
  const auto what = load_error(f, o);
  EXPECT_NE(what.find("checkpoint.pt: training options"), std::string::npos) << what;
}

TEST_F(TrainerCheckpoint, CorruptIsAnError) {
  test::write_file(dir / "checkpoint.pt", "PK\x03\x04 garbage");
  auto f = test::small_follower(obs.feature_size());
  const auto what = load_error(f);
  EXPECT_NE(what.find("checkpoint.pt"), std::string::npos) << what;
  EXPECT_NE(what.find("corrupt"), std::string::npos) << what;
}

TEST(Trainer, EpisodesWhoseScansHaveNoObservationsAreAnError) {
  AVLN_REQUIRE_DATA();
  const auto train = test::val_seen_episodes(4);
  HashObservations obs(8, {train[0].scan});
  auto f = test::small_follower(obs.feature_size());
  try {
    FollowerTrainer(f, test::real_scans(), obs, train, options());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("training set: " + train[0].instr_id), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("no observations for scan " + train[0].scan), std::string::npos);
  }
}

TEST(Trainer, ObservationsOfAnotherSizeAreAnError) {
  AVLN_REQUIRE_DATA();
  HashObservations obs(8);
  auto f = test::small_follower(obs.feature_size() + 1);
  EXPECT_THROW(FollowerTrainer(f, test::real_scans(), obs, test::val_seen_episodes(4), options()), Error);
}

class TrainingRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (test::data_dir().empty()) GTEST_SKIP() << "real data not found (AVLN_DATA)";
    validation = {{"val", test::val_seen_episodes(6, 300)}};
    evaluator =
        std::make_unique<evaluation::Evaluator>(test::real_scans(), validation[0].episodes,
                                                evaluation::Options{.variant = evaluation::Variant::envdrop});
    validator = [this](const ValidationSet&, const std::vector<graph::EpisodeResult>& results) {
      const auto s = evaluator->evaluate(results).summary;
      return ValidationScore{s.success_rate, s.spl};
    };
  }
  RunSummary train(const RunOptions& o, long long iterations) {
    auto f = test::small_follower(obs.feature_size());
    FollowerTrainer t(f, test::real_scans(), obs, test::val_seen_episodes(8), options());
    auto run = o;
    run.iterations = iterations;
    std::ostringstream progress;
    return run_training(t, validation, validator, run, progress);
  }
  HashObservations obs{8};
  std::vector<ValidationSet> validation;
  std::unique_ptr<evaluation::Evaluator> evaluator;
  Validator validator;
};

TEST_F(TrainingRunTest, WritesLogCheckpointAndBestAndResumes) {
  const auto dir = test::temp_dir("training_run");
  RunOptions o{.dir = dir, .validate_every = 2, .report_every = 1, .identity = "{\"run\": 1}"};
  const auto first = train(o, 2);
  EXPECT_EQ(first.iterations, 2);
  EXPECT_GE(first.best_iteration, 2);
  EXPECT_TRUE(std::filesystem::exists(dir / "checkpoint.pt"));
  EXPECT_TRUE(std::filesystem::exists(dir / "best.pt"));
  o.resume = true;
  const auto second = train(o, 4);
  EXPECT_EQ(second.iterations, 4);
  const auto log = graph::read_text_file(dir / "log.jsonl");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 4);
  EXPECT_NE(log.find("\"iteration\": 4"), std::string::npos) << log;
  EXPECT_NE(log.find("\"val\": {\"val\": {\"success_rate\""), std::string::npos) << log;
}

TEST_F(TrainingRunTest, AFolderHoldingAnotherRunIsRefused) {
  const auto dir = test::temp_dir("training_run_other");
  train({.dir = dir, .validate_every = 10, .identity = "{\"run\": 1}"}, 1);
  try {
    train({.dir = dir, .validate_every = 10, .identity = "{\"run\": 2}"}, 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string() + ": run.json: the folder holds another run"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(train({.dir = dir, .validate_every = 10, .identity = "{\"run\": 1}"}, 1),
               Error);  // same run, no --resume
  EXPECT_EQ(
      train({.dir = dir, .validate_every = 10, .overwrite = true, .identity = "{\"run\": 2}"}, 1).iterations,
      1);
}

TEST_F(TrainingRunTest, ResumingAnEmptyFolderIsAnError) {
  const auto dir = test::temp_dir("training_run_empty");
  EXPECT_THROW(train({.dir = dir, .resume = true, .identity = "{}"}, 1), Error);
}

}  // namespace
}  // namespace avln::policy
