// Training: imitation reduces the loss, A2C runs, resume is bit-exact, bad checkpoints, an exception
// mid-step, options JSON (seeds above 2^63, enum names, the default learning rate), augmentation offline
// and on the fly (back-translation under a shared mask).
#include <gtest/gtest.h>

#include <avln/graph/io.hpp>
#include <avln/policy/back_translation.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/trainer.hpp>
#include <avln/policy/training_run.hpp>
#include <cmath>

#include "policy_fixture.hpp"

namespace avln::policy {
namespace {

TrainOptions options(Feedback feedback = Feedback::teacher) {
  TrainOptions o;
  o.batch = 4;
  o.seed = 3;
  o.feedback = feedback;
  o.learning_rate = 3e-3;
  o.max_steps = 8;
  return o;
}

std::vector<graph::EpisodeResult> argmax(Follower& f, std::span<const graph::Episode> episodes) {
  const auto& w = test::policy_world();
  return run_follower(f, w.scans, w.features(), episodes, 8, 8);
}

TEST(Trainer, ImitationReducesTheLoss) {
  const auto& w = test::policy_world();
  auto f = test::small_follower(w);
  const auto train = test::episodes(w.train, 8);
  FollowerTrainer t(f, w.scans, w.features(), train, options());
  const double before = t.imitation_loss(train);
  for (int i = 0; i < 30; ++i) t.step();
  const double after = t.imitation_loss(train);
  EXPECT_EQ(t.iteration(), 30);
  EXPECT_LT(after, 0.8 * before) << before << " -> " << after;
  EXPECT_FALSE(f.training());
}

TEST(Trainer, SampleAndMixFeedbackGiveFiniteLosses) {
  const auto& w = test::policy_world();
  for (auto feedback : {Feedback::sample, Feedback::mix})
    for (auto reward : {RewardKind::paper, RewardKind::envdrop}) {
      auto f = test::small_follower(w);
      auto o = options(feedback);
      o.reward = reward;
      FollowerTrainer t(f, w.scans, w.features(), test::episodes(w.train, 8), o);
      for (int i = 0; i < 2; ++i) {
        const auto l = t.step();
        EXPECT_TRUE(std::isfinite(l.a2c) && std::isfinite(l.total));
        EXPECT_NE(l.a2c, 0.0);
        EXPECT_EQ(l.imitation != 0.0, feedback == Feedback::mix);
      }
    }
}

TEST(Trainer, ResumeGivesTheSameParametersAsAnUninterruptedRun) {
  const auto& w = test::policy_world();
  const auto train = test::episodes(w.train, 10);
  const auto dir = test::temp_dir("trainer_resume");
  auto a = test::small_follower(w);
  {
    FollowerTrainer t(a, w.scans, w.features(), train, options(Feedback::mix));
    for (int i = 0; i < 5; ++i) t.step();
  }
  auto b = test::small_follower(w);
  {
    FollowerTrainer t(b, w.scans, w.features(), train, options(Feedback::mix));
    for (int i = 0; i < 2; ++i) t.step();
    t.save_checkpoint(dir / "checkpoint.pt");
  }
  auto c = test::small_follower(w, 99);  // other initial parameters: all must come from the file
  FollowerTrainer t(c, w.scans, w.features(), train, options(Feedback::mix));
  t.load_checkpoint(dir / "checkpoint.pt");
  EXPECT_EQ(t.iteration(), 2);
  for (int i = 0; i < 3; ++i) t.step();
  a.save(dir / "a.pt");
  c.save(dir / "c.pt");
  EXPECT_EQ(graph::read_text_file(dir / "a.pt"), graph::read_text_file(dir / "c.pt"));
  const auto episodes = test::episodes(w.val, 6);
  const auto ra = argmax(a, episodes), rc = argmax(c, episodes);
  for (std::size_t i = 0; i < ra.size(); ++i) EXPECT_EQ(ra[i].trajectory, rc[i].trajectory);
}

TEST(Trainer, AnExceptionMidStepLeavesTheTrainerAsBefore) {
  const auto& w = test::policy_world();
  const auto train = test::episodes(w.train, 8);
  test::BreakableObservations obs(w.features());
  auto a = test::small_follower(w), b = test::small_follower(w);
  FollowerTrainer ta(a, w.scans, obs, train, options(Feedback::mix));
  FollowerTrainer tb(b, w.scans, w.features(), train, options(Feedback::mix));
  ta.step();
  tb.step();
  obs.broken = true;
  EXPECT_NE(test::error_of<Error>([&] { ta.step(); }).find("the follower expects 36x"), std::string::npos);
  EXPECT_FALSE(a.training());
  EXPECT_EQ(ta.iteration(), 1);
  obs.broken = false;
  const auto la = ta.step(), lb = tb.step();  // the same batch, dropout and samples as without the failure
  EXPECT_EQ(la.total, lb.total);
  EXPECT_EQ(ta.iteration(), 2);
  const auto dir = test::temp_dir("trainer_exception");
  a.save(dir / "a.pt");
  b.save(dir / "b.pt");
  EXPECT_EQ(graph::read_text_file(dir / "a.pt"), graph::read_text_file(dir / "b.pt"));
}

TEST(Trainer, ASeedAbove2To63SurvivesTheOptionsJsonAndACheckpoint) {
  auto o = options();
  o.seed = (std::uint64_t{1} << 63) + 5;
  EXPECT_NE(o.to_json().find("\"seed\": 9223372036854775813"), std::string::npos) << o.to_json();
  EXPECT_EQ(TrainOptions::from_json(o.to_json(), "x"), o);
  const auto& w = test::policy_world();
  auto f = test::small_follower(w);
  FollowerTrainer t(f, w.scans, w.features(), test::episodes(w.train, 4), o);
  t.step();
  const auto dir = test::temp_dir("trainer_seed");
  t.save_checkpoint(dir / "checkpoint.pt");
  auto g = test::small_follower(w);
  FollowerTrainer u(g, w.scans, w.features(), test::episodes(w.train, 4), o);
  u.load_checkpoint(dir / "checkpoint.pt");
  EXPECT_EQ(u.iteration(), 1);
}

TEST(Trainer, OptionsJsonNamesItsEnumsAndRejectsUnknownOnes) {
  EXPECT_EQ(enum_name(Feedback::mix), "mix");
  EXPECT_EQ(parse_enum<RewardKind>("envdrop"), RewardKind::envdrop);
  EXPECT_EQ(enum_choices<Feedback>(), "teacher, sample, mix");
  auto json = options(Feedback::sample).to_json();
  EXPECT_NE(json.find("\"feedback\": \"sample\""), std::string::npos) << json;
  json.replace(json.find("\"sample\""), 8, "\"sampled\"");
  EXPECT_EQ(test::error_of<Error>([&] { TrainOptions::from_json(json, "run.json"); }),
            "run.json: options feedback: unknown 'sampled' (expected teacher, sample, mix)");
}

TEST(Trainer, TheDefaultLearningRateIsTheCliOne) {
  EXPECT_EQ(TrainOptions{}.learning_rate, kDefaultLearningRate);
  EXPECT_EQ(kDefaultLearningRate, 3e-4);
}

class TrainerCheckpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = test::temp_dir("trainer_checkpoint");
    auto f = test::small_follower(w);
    FollowerTrainer t(f, w.scans, w.features(), test::episodes(w.train, 4), options());
    t.step();
    t.save_checkpoint(dir / "checkpoint.pt");
  }
  std::string load_error(Follower& f, TrainOptions o = options()) {
    FollowerTrainer t(f, w.scans, w.features(), test::episodes(w.train, 4), o);
    return test::error_of<Error>([&] { t.load_checkpoint(dir / "checkpoint.pt"); });
  }
  const test::PolicyData& w = test::policy_world();
  std::filesystem::path dir;
};

TEST_F(TrainerCheckpoint, OfAnotherSizeIsAnError) {
  auto f = test::small_follower(w, 1, 48);
  const auto what = load_error(f);
  EXPECT_NE(what.find((dir / "checkpoint.pt").string() + ": follower config"), std::string::npos) << what;
  EXPECT_NE(what.find("another size"), std::string::npos) << what;
}

TEST_F(TrainerCheckpoint, WithAnotherVocabularyIsAnError) {
  auto c = test::small_config(w);
  c.vocabulary.push_back("zebra");
  Follower f(c, test::encoder(w), 1);
  const auto what = load_error(f);
  EXPECT_NE(what.find("checkpoint.pt: vocabulary"), std::string::npos) << what;
}

TEST_F(TrainerCheckpoint, WithOtherObservationsIsAnError) {
  auto c = test::small_config(w);
  c.observations.normalisation = graph::Normalisation::l2;
  Follower f(c, test::encoder(w), 1);
  const auto what = load_error(f);
  EXPECT_NE(what.find("checkpoint.pt: observations: the checkpoint was trained on other observations"),
            std::string::npos)
      << what;
}

TEST_F(TrainerCheckpoint, WithOtherTrainingOptionsIsAnError) {
  auto f = test::small_follower(w);
  auto o = options();
  o.ml_weight = 0.5;
  const auto what = load_error(f, o);
  EXPECT_NE(what.find("checkpoint.pt: training options"), std::string::npos) << what;
}

TEST_F(TrainerCheckpoint, CorruptIsAnError) {
  test::write_file(dir / "checkpoint.pt", "PK\x03\x04 garbage");
  auto f = test::small_follower(w);
  const auto what = load_error(f);
  EXPECT_NE(what.find("checkpoint.pt"), std::string::npos) << what;
  EXPECT_NE(what.find("corrupt"), std::string::npos) << what;
}

TEST(Trainer, EpisodesWhoseScansHaveNoObservationsAreAnError) {
  const auto& w = test::policy_world();
  const auto train = test::episodes(w.train, 4);
  std::vector<graph::Scan> others;
  for (std::size_t i = 0; i < w.scans.size(); ++i)
    if (w.scans.scan_at(i).name() != train[0].scan) others.push_back(w.scans.scan_at(i));
  const auto some = graph::ScanSet::from_scans(std::move(others), 1);
  const auto partial = build_observations(w.spec, w.dir / "BBox", some);
  auto f = test::small_follower(w);
  const auto what =
      test::error_of<Error>([&] { FollowerTrainer(f, w.scans, *partial.features, train, options()); });
  EXPECT_NE(what.find("training set: instr_id " + train[0].instr_id + ": no observations for scan " +
                      train[0].scan),
            std::string::npos)
      << what;
}

TEST(Trainer, ObservationsOfAnotherSizeAreAnError) {
  const auto& w = test::policy_world();
  auto spec = w.spec;
  spec.vocabulary.pop_back();
  const auto fewer = build_observations(spec, w.dir / "BBox", w.scans);
  auto f = test::small_follower(w);
  EXPECT_NE(test::error_of<Error>([&] {
              FollowerTrainer(f, w.scans, *fewer.features, test::episodes(w.train, 4), options());
            }).find("observations: feature size"),
            std::string::npos);
}

TEST(TrainerRealData, ImitationReducesTheLossOnRealEpisodes) {
  AVLN_REQUIRE_DATA();
  const auto& d = test::real_policy_data();
  auto f = test::small_follower(d);
  const auto train = test::episodes(d.train, 8);
  FollowerTrainer t(f, d.scans, d.features(), train, options());
  const double before = t.imitation_loss(train);
  for (int i = 0; i < 20; ++i) t.step();
  EXPECT_LT(t.imitation_loss(train), 0.9 * before);
}

}  // namespace
}  // namespace avln::policy

namespace avln::policy {
namespace {

TEST(TrainerAugmentation, AlternatesBatchesAndResumesBitExactly) {
  const auto& w = test::policy_world();
  const auto train = test::episodes(w.train, 8);
  const Augmentation augment{test::episodes(w.train, 6, 9), 0.6};
  const auto dir = test::temp_dir("trainer_augment");
  auto plain = test::small_follower(w);
  auto augmented = test::small_follower(w);
  FollowerTrainer p(plain, w.scans, w.features(), train, options());
  FollowerTrainer a(augmented, w.scans, w.features(), train, options(), augment);
  // Iteration 0 takes the same ground-truth batch; iteration 1 the augmentation set's.
  p.step();
  a.step();
  plain.save(dir / "p1.pt");
  augmented.save(dir / "a1.pt");
  EXPECT_EQ(graph::read_text_file(dir / "p1.pt"), graph::read_text_file(dir / "a1.pt"));
  p.step();
  a.step();
  plain.save(dir / "p2.pt");
  augmented.save(dir / "a2.pt");
  EXPECT_NE(graph::read_text_file(dir / "p2.pt"), graph::read_text_file(dir / "a2.pt"));
  a.save_checkpoint(dir / "checkpoint.pt");
  p.save_checkpoint(dir / "plain.pt");
  for (int i = 0; i < 3; ++i) a.step();
  auto resumed = test::small_follower(w, 42);
  FollowerTrainer r(resumed, w.scans, w.features(), train, options(), augment);
  r.load_checkpoint(dir / "checkpoint.pt");
  for (int i = 0; i < 3; ++i) r.step();
  augmented.save(dir / "a5.pt");
  resumed.save(dir / "r5.pt");
  EXPECT_EQ(graph::read_text_file(dir / "a5.pt"), graph::read_text_file(dir / "r5.pt"));
  // A checkpoint without augmentation, and the reverse, are refused.
  EXPECT_THROW(r.load_checkpoint(dir / "plain.pt"), Error);
  EXPECT_THROW(p.load_checkpoint(dir / "checkpoint.pt"), Error);
  Augmentation other = augment;
  other.episodes.pop_back();
  FollowerTrainer o(resumed, w.scans, w.features(), train, options(), other);
  EXPECT_THROW(o.load_checkpoint(dir / "checkpoint.pt"), Error);
}

// On-the-fly back-translation: routes whose instructions are ignored.
std::vector<graph::Episode> routes_without_instructions(const test::PolicyData& w) {
  auto routes = test::episodes(w.train, 6, 9);
  for (auto& e : routes) e.instruction.clear();
  return routes;
}

// Without feature dropout the mask is all ones: training on the fly is training offline on the
// speaker's instructions (the same batches, the same dropout stream).
TEST(TrainerAugmentation, OnTheFlyWithoutFeatureDropoutEqualsOfflineOnTheSpeakersWords) {
  const auto& w = test::policy_world();
  const auto train = test::episodes(w.train, 8);
  const auto routes = routes_without_instructions(w);
  auto c = test::small_config(w);
  c.feature_dropout = 0;
  Speaker speaker(test::small_speaker_config(w), 2);
  const BackTranslation bt{.speaker = &speaker, .observations = &w.features()};
  const std::vector<float> ones(w.spec.visual_size(), 1.0f);
  const Augmentation offline{back_translate(bt, w.scans, routes, ones), 0.6};
  const auto dir = test::temp_dir("trainer_on_the_fly_ones");
  Follower a(c, test::encoder(w), 1), b(c, test::encoder(w), 1);
  FollowerTrainer on(a, w.scans, w.features(), train, options(), {routes, 0.6, bt});
  FollowerTrainer off(b, w.scans, w.features(), train, options(), offline);
  for (int i = 0; i < 4; ++i) {
    on.step();
    off.step();
  }
  a.save(dir / "a.pt");
  b.save(dir / "b.pt");
  EXPECT_EQ(graph::read_text_file(dir / "a.pt"), graph::read_text_file(dir / "b.pt"));
}

TEST(TrainerAugmentation, OnTheFlyDiffersFromOfflineAndIsDeterministicPerSeed) {
  const auto& w = test::policy_world();
  const auto train = test::episodes(w.train, 8);
  const auto routes = test::episodes(w.train, 6, 9);
  Speaker speaker(test::small_speaker_config(w), 2);
  const Augmentation on_the_fly{routes, 0.6, {.speaker = &speaker, .observations = &w.features()}};
  const auto dir = test::temp_dir("trainer_on_the_fly");
  const auto trained = [&](const Augmentation& augment, std::uint64_t seed, const std::string& name) {
    auto f = test::small_follower(w);
    auto o = options(Feedback::mix);
    o.seed = seed;
    FollowerTrainer t(f, w.scans, w.features(), train, o, augment);
    for (int i = 0; i < 4; ++i) t.step();
    f.save(dir / name);
    return graph::read_text_file(dir / name);
  };
  const auto first = trained(on_the_fly, 3, "a.pt");
  EXPECT_EQ(first, trained(on_the_fly, 3, "b.pt"));
  EXPECT_NE(first, trained(on_the_fly, 4, "c.pt"));
  EXPECT_NE(first, trained({routes, 0.6}, 3, "d.pt"));
}

TEST(TrainerAugmentation, OnTheFlyResumesBitExactlyAndChecksItsSpeaker) {
  const auto& w = test::policy_world();
  const auto train = test::episodes(w.train, 8);
  const auto routes = routes_without_instructions(w);
  Speaker speaker(test::small_speaker_config(w), 2), other(test::small_speaker_config(w), 3);
  const Augmentation augment{routes, 0.6, {.speaker = &speaker, .observations = &w.features()}};
  const auto dir = test::temp_dir("trainer_on_the_fly_resume");
  auto f = test::small_follower(w);
  FollowerTrainer t(f, w.scans, w.features(), train, options(Feedback::mix), augment);
  for (int i = 0; i < 3; ++i) t.step();
  t.save_checkpoint(dir / "checkpoint.pt");
  for (int i = 0; i < 4; ++i) t.step();
  auto resumed = test::small_follower(w, 42);
  FollowerTrainer r(resumed, w.scans, w.features(), train, options(Feedback::mix), augment);
  r.load_checkpoint(dir / "checkpoint.pt");
  for (int i = 0; i < 4; ++i) r.step();
  f.save(dir / "f.pt");
  resumed.save(dir / "r.pt");
  EXPECT_EQ(graph::read_text_file(dir / "f.pt"), graph::read_text_file(dir / "r.pt"));
  // Another speaker, or the same routes offline, are another augmentation.
  Augmentation changed = augment;
  changed.speaker.speaker = &other;
  FollowerTrainer o(resumed, w.scans, w.features(), train, options(Feedback::mix), changed);
  EXPECT_THROW(o.load_checkpoint(dir / "checkpoint.pt"), Error);
  FollowerTrainer p(resumed, w.scans, w.features(), train, options(Feedback::mix), {routes, 0.6});
  EXPECT_THROW(p.load_checkpoint(dir / "checkpoint.pt"), Error);
  // A speaker without observations, or of another vocabulary, is refused at construction.
  Augmentation blind = augment;
  blind.speaker.observations = nullptr;
  EXPECT_THROW(FollowerTrainer(resumed, w.scans, w.features(), train, options(), blind), Error);
  auto words = test::small_speaker_config(w);
  std::swap(words.vocabulary[3], words.vocabulary[4]);
  Speaker foreign(words, 1);
  Augmentation mismatch = augment;
  mismatch.speaker.speaker = &foreign;
  EXPECT_THROW(FollowerTrainer(resumed, w.scans, w.features(), train, options(), mismatch), Error);
}

}  // namespace
}  // namespace avln::policy
