// Training the active agent: imitation lowers the loss, A2C terms are finite and present, resume is
// bit-exact, checkpoints of another kind or options are refused, the curriculum's stages start from
// the previous stage's best model and refuse lengths that do not increase. Synthetic world, tiny models.
#include <gtest/gtest.h>

#include <avln/evaluation/evaluator.hpp>
#include <avln/graph/io.hpp>
#include <avln/policy/active_trainer.hpp>
#include <avln/policy/error.hpp>
#include <cmath>
#include <sstream>

#include "policy_fixture.hpp"

namespace avln::policy {
namespace {

ActiveTrainOptions options(Feedback feedback = Feedback::teacher, int steps = 2) {
  ActiveTrainOptions o;
  o.navigation.batch = 4;
  o.navigation.seed = 3;
  o.navigation.feedback = feedback;
  o.navigation.learning_rate = 3e-3;
  o.navigation.max_steps = 8;
  o.max_exploration_steps = steps;
  return o;
}

ActiveAgent agent(const test::PolicyData& w, std::uint64_t seed = 1) {
  return ActiveAgent(test::small_follower(w, seed), {.knowledge = 12}, seed);
}

TEST(ActiveTrainer, ImitationReducesTheLossWhetherTheTeacherOrTheAgentExplores) {
  const auto& w = test::policy_world();
  const auto train = test::episodes(w.train, 8);
  for (const auto exploration : {planners::Choice::teacher, planners::Choice::sample}) {
    auto a = agent(w);
    auto o = options();
    o.imitation_exploration = exploration;
    ActiveTrainer t(a, w.scans, w.features(), train, o);
    const double before = t.imitation_loss(train);
    for (int i = 0; i < 20; ++i) {
      const auto l = t.step();
      EXPECT_GT(l.exploration_imitation, 0.0);
      EXPECT_EQ(l.a2c, 0.0);
    }
    const double after = t.imitation_loss(train);
    EXPECT_EQ(t.iteration(), 20);
    EXPECT_LT(after, 0.8 * before) << enum_name(exploration) << ": " << before << " -> " << after;
    EXPECT_FALSE(a.training());
  }
}

TEST(ActiveTrainer, SampleAndMixFeedbackGiveFiniteNavigationAndExplorationTerms) {
  const auto& w = test::policy_world();
  for (auto [feedback, reward] : {std::pair{Feedback::sample, ExplorationReward::paper},
                                  std::pair{Feedback::mix, ExplorationReward::released}}) {
    auto a = agent(w);
    auto o = options(feedback);
    o.exploration_reward = reward;
    ActiveTrainer t(a, w.scans, w.features(), test::episodes(w.train, 8), o);
    for (int i = 0; i < 2; ++i) {
      const auto l = t.step();
      EXPECT_TRUE(std::isfinite(l.a2c) && std::isfinite(l.exploration_a2c) && std::isfinite(l.total));
      EXPECT_NE(l.a2c, 0.0);
      EXPECT_NE(l.exploration_a2c, 0.0);
      EXPECT_EQ(l.imitation != 0.0, feedback == Feedback::mix);
    }
  }
}

TEST(ActiveTrainer, TheReleasedExplorerTrainsToo) {
  const auto& w = test::policy_world();
  ActiveAgent a(test::small_follower(w), {.kind = ExplorerKind::released, .knowledge = 12}, 1);
  ActiveTrainer t(a, w.scans, w.features(), test::episodes(w.train, 8), options(Feedback::mix));
  for (int i = 0; i < 2; ++i) {
    const auto l = t.step();
    EXPECT_TRUE(std::isfinite(l.total));
    EXPECT_GT(l.exploration_imitation, 0.0);
    EXPECT_NE(l.exploration_a2c, 0.0);
  }
}

TEST(ActiveTrainer, ResumeGivesTheSameLossesAndParametersAsAnUninterruptedRun) {
  const auto& w = test::policy_world();
  const auto train = test::episodes(w.train, 10);
  const auto dir = test::temp_dir("active_trainer_resume");
  auto a = agent(w);
  std::vector<double> uninterrupted;
  {
    ActiveTrainer t(a, w.scans, w.features(), train, options(Feedback::mix));
    for (int i = 0; i < 4; ++i) uninterrupted.push_back(t.step().total);
  }
  auto b = agent(w);
  {
    ActiveTrainer t(b, w.scans, w.features(), train, options(Feedback::mix));
    for (int i = 0; i < 2; ++i) EXPECT_EQ(t.step().total, uninterrupted[static_cast<std::size_t>(i)]);
    t.save_checkpoint(dir / "checkpoint.pt");
  }
  auto c = agent(w, 99);  // other initial parameters: all must come from the file
  ActiveTrainer t(c, w.scans, w.features(), train, options(Feedback::mix));
  t.load_checkpoint(dir / "checkpoint.pt");
  EXPECT_EQ(t.iteration(), 2);
  for (int i = 2; i < 4; ++i) EXPECT_EQ(t.step().total, uninterrupted[static_cast<std::size_t>(i)]);
  a.save(dir / "a.pt");
  c.save(dir / "c.pt");
  EXPECT_EQ(graph::read_text_file(dir / "a.pt"), graph::read_text_file(dir / "c.pt"));
}

TEST(ActiveTrainer, AugmentationAlternatesBatchesAndResumesBitExactly) {
  const auto& w = test::policy_world();
  const auto train = test::episodes(w.train, 8);
  const Augmentation augment{test::episodes(w.train, 6, 9), 0.6};
  const auto dir = test::temp_dir("active_trainer_augment");
  auto plain = agent(w), a = agent(w);
  ActiveTrainer p(plain, w.scans, w.features(), train, options(Feedback::mix));
  ActiveTrainer t(a, w.scans, w.features(), train, options(Feedback::mix), augment);
  // Iteration 0: the same ground-truth batch; iteration 1: the augmentation set's (weight 0.6).
  EXPECT_EQ(p.step().total, t.step().total);
  EXPECT_NE(p.step().total, t.step().total);
  t.save_checkpoint(dir / "checkpoint.pt");
  std::vector<double> uninterrupted;
  for (int i = 0; i < 2; ++i) uninterrupted.push_back(t.step().total);
  auto c = agent(w, 99);
  ActiveTrainer r(c, w.scans, w.features(), train, options(Feedback::mix), augment);
  r.load_checkpoint(dir / "checkpoint.pt");
  for (int i = 0; i < 2; ++i) EXPECT_EQ(r.step().total, uninterrupted[static_cast<std::size_t>(i)]);
  a.save(dir / "a.pt");
  c.save(dir / "c.pt");
  EXPECT_EQ(graph::read_text_file(dir / "a.pt"), graph::read_text_file(dir / "c.pt"));
  ActiveTrainer without(c, w.scans, w.features(), train, options(Feedback::mix));
  EXPECT_THROW(without.load_checkpoint(dir / "checkpoint.pt"), Error);
}

TEST(ActiveTrainer, AnExceptionMidStepLeavesTheTrainerAsBefore) {
  const auto& w = test::policy_world();
  const auto train = test::episodes(w.train, 8);
  test::BreakableObservations obs(w.features());
  auto a = agent(w), b = agent(w);
  ActiveTrainer ta(a, w.scans, obs, train, options(Feedback::mix));
  ActiveTrainer tb(b, w.scans, w.features(), train, options(Feedback::mix));
  ta.step();
  tb.step();
  obs.broken = true;
  EXPECT_NE(test::error_of<Error>([&] { ta.step(); }).find("the follower expects 36x"), std::string::npos);
  EXPECT_FALSE(a.training());
  EXPECT_EQ(ta.iteration(), 1);
  obs.broken = false;
  EXPECT_EQ(ta.step().total, tb.step().total);  // the same batch, dropout and samples as without the failure
  const auto dir = test::temp_dir("active_trainer_exception");
  a.save(dir / "a.pt");
  b.save(dir / "b.pt");
  EXPECT_EQ(graph::read_text_file(dir / "a.pt"), graph::read_text_file(dir / "b.pt"));
}

TEST(ActiveTrainer, CheckpointsOfAnotherKindOrOtherOptionsAreRefused) {
  const auto& w = test::policy_world();
  const auto dir = test::temp_dir("active_trainer_kinds");
  const auto train = test::episodes(w.train, 4);
  {
    auto f = test::small_follower(w);
    FollowerTrainer t(f, w.scans, w.features(), train, options().navigation);
    t.save_checkpoint(dir / "follower.pt");
    auto a = agent(w);
    ActiveTrainer u(a, w.scans, w.features(), train, options());
    u.save_checkpoint(dir / "active.pt");
    EXPECT_EQ(
        test::error_of<Error>([&] { t.load_checkpoint(dir / "active.pt"); }),
        (dir / "active.pt").string() + ": avln/kind: an active checkpoint, expected a follower checkpoint");
    EXPECT_EQ(
        test::error_of<Error>([&] { u.load_checkpoint(dir / "follower.pt"); }),
        (dir / "follower.pt").string() + ": avln/kind: a follower checkpoint, expected an active checkpoint");
  }
  auto a = agent(w);
  ActiveTrainer other(a, w.scans, w.features(), train, options(Feedback::teacher, 3));
  EXPECT_NE(test::error_of<Error>([&] {
              other.load_checkpoint(dir / "active.pt");
            }).find("active.pt: training options"),
            std::string::npos);
  ActiveAgent bigger(test::small_follower(w), {.knowledge = 16}, 1);
  ActiveTrainer big(bigger, w.scans, w.features(), train, options());
  EXPECT_NE(test::error_of<Error>([&] {
              big.load_checkpoint(dir / "active.pt");
            }).find("active.pt: explorer config"),
            std::string::npos);
}

TEST(ActiveTrainer, OptionsJsonRoundTripsAndNamesTheImitationRule) {
  auto o = options(Feedback::sample, 3);
  o.navigation.seed = (std::uint64_t{1} << 63) + 5;
  o.exploration_imitation = ExplorationImitation::every_step;
  o.exploration_reward = ExplorationReward::released;
  o.imitation_exploration = planners::Choice::argmax;
  EXPECT_EQ(ActiveTrainOptions::from_json(o.to_json(), "x"), o);
  auto json = o.to_json();
  json.replace(json.find("\"every-step\""), 12, "\"every-where\"");
  EXPECT_EQ(
      test::error_of<Error>([&] { ActiveTrainOptions::from_json(json, "run.json"); }),
      "run.json: options exploration_imitation: unknown 'every-where' (expected teacher-path, every-step)");
}

TEST(ActiveTrainer, ZeroExplorationStepsAreRefused) {
  const auto& w = test::policy_world();
  auto a = agent(w);
  EXPECT_EQ(test::error_of<Error>([&] {
              ActiveTrainer(a, w.scans, w.features(), test::episodes(w.train, 4),
                            options(Feedback::teacher, 0));
            }),
            "max exploration steps: must be at least 1");
}

class Curriculum : public ::testing::Test {
 protected:
  void SetUp() override {
    validation = {{"val", test::episodes(w.val, 4)}};
    evaluator = std::make_unique<evaluation::Evaluator>(
        w.scans, validation[0].episodes, evaluation::Options{.variant = evaluation::Variant::envdrop});
    validator = [this](const ValidationSet&, const std::vector<graph::EpisodeResult>& results) {
      const auto s = evaluator->evaluate(results).summary;
      return ValidationScore{s.success_rate, s.spl};
    };
  }
  std::vector<RunSummary> run(ActiveAgent& a, const std::vector<int>& lengths,
                              const std::filesystem::path& dir, std::ostringstream& progress) {
    return run_curriculum(a, test::encoder(w), w.scans, w.features(), train, options(), lengths, validation,
                          validator, {.dir = dir, .iterations = 2, .validate_every = 2, .identity = "{}"},
                          progress);
  }
  const test::PolicyData& w = test::policy_world();
  const std::vector<graph::Episode> train = test::episodes(w.train, 6);
  std::vector<ValidationSet> validation;
  std::unique_ptr<evaluation::Evaluator> evaluator;
  Validator validator;
};

TEST_F(Curriculum, EachStageStartsFromThePreviousStagesBestModel) {
  const auto dir = test::temp_dir("active_curriculum");
  auto a = agent(w);
  std::ostringstream progress;
  const auto summaries = run(a, {1, 2}, dir, progress);
  ASSERT_EQ(summaries.size(), 2u);
  EXPECT_NE(progress.str().find("curriculum stage S=2 in " + (dir / "steps-2").string() + ", from " +
                                (dir / "steps-1" / "best.pt").string()),
            std::string::npos)
      << progress.str();
  // Stage 2 by hand from stage 1's best model: the same parameters.
  auto by_hand = ActiveAgent::load(dir / "steps-1" / "best.pt", test::encoder(w));
  auto o = options();
  o.max_exploration_steps = 2;
  ActiveTrainer t(by_hand, w.scans, w.features(), train, o);
  t.step();
  t.step();
  by_hand.save(dir / "by_hand.pt");
  a.save(dir / "curriculum.pt");
  EXPECT_EQ(graph::read_text_file(dir / "by_hand.pt"), graph::read_text_file(dir / "curriculum.pt"));
}

TEST_F(Curriculum, LengthsThatDoNotIncreaseAreRefusedBeforeAnyFolderIsTouched) {
  const auto dir = test::temp_dir("active_curriculum_bad") / "run";
  auto a = agent(w);
  std::ostringstream progress;
  EXPECT_EQ(test::error_of<Error>([&] {
              run(a, {1, 3, 2}, dir, progress);
            }),
            "curriculum: 1,3,2: lengths must increase");
  EXPECT_EQ(test::error_of<Error>([&] {
              run(a, {0, 1}, dir, progress);
            }),
            "curriculum: 0,1: exploration lengths must be at least 1");
  EXPECT_FALSE(std::filesystem::exists(dir));
}

}  // namespace
}  // namespace avln::policy
