// The speaker: route observations equal the follower's teacher-forced ones; the teacher-forced
// log-probability of an instruction is the sum of its per-token terms (and matches a step-by-step
// decode); greedy decoding is deterministic and never emits <UNK>; sampling depends on the seed and
// key only; training lowers the loss and resumes bit-exactly; checkpoints refuse other kinds.
#include <gtest/gtest.h>

#include <avln/graph/io.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/speaker_route_scorer.hpp>
#include <avln/policy/speaker_trainer.hpp>
#include <cmath>

#include "policy_fixture.hpp"

namespace avln::policy {
namespace {

std::vector<planners::RouteObservation> routes_of(const test::PolicyData& w,
                                                  std::span<const graph::Episode> e) {
  std::vector<planners::RouteObservation> out;
  for (const auto& episode : e) out.push_back(planners::observe_route(w.scans, w.features(), episode));
  return out;
}

// Records the features the navigator shows at each step of a teacher-forced run.
struct Recorder final : planners::NavigatorVisitor {
  std::vector<planners::FeatureMatrix> panoramas, actions;
  void on_step(int, std::span<const planners::StepObservation> obs, std::span<const planners::Logits>,
               std::span<const int> chosen) override {
    panoramas.push_back(obs[0].panorama);
    actions.push_back(obs[0].candidate_features.row(chosen[0]));
  }
};

TEST(RouteObservation, EqualsWhatATeacherForcedFollowerSees) {
  const auto& w = test::policy_world();
  const auto& episode = w.train.front();
  const auto route = planners::observe_route(w.scans, w.features(), episode);
  ASSERT_EQ(route.steps(), episode.path.size());
  planners::TeacherScorer teacher;
  planners::Navigator nav(w.scans, teacher, {.choice = planners::Choice::teacher}, &w.features());
  Recorder recorder;
  nav.run({&episode, 1}, &recorder);
  ASSERT_EQ(recorder.panoramas.size(), route.steps());
  for (std::size_t s = 0; s < route.steps(); ++s) {
    EXPECT_EQ(route.panoramas.middleRows(36 * static_cast<Eigen::Index>(s), 36), recorder.panoramas[s]) << s;
    EXPECT_EQ(route.actions.row(static_cast<Eigen::Index>(s)), recorder.actions[s]) << s;
  }
  EXPECT_TRUE(route.actions.row(route.actions.rows() - 1).isZero());
}

TEST(RouteObservation, RefusesAStepToAViewpointThatIsNoCandidate) {
  const auto& w = test::policy_world();
  auto episode = w.train.front();
  std::swap(episode.path[1], episode.path.back());  // the goal is not next to the start
  const auto& scan = w.scans.scan(episode.scan);
  ASSERT_GT(w.scans.paths(episode.scan).distance(*scan.find(episode.path[0]), *scan.find(episode.path[1])),
            0);
  try {
    planners::observe_route(w.scans, w.features(), episode);
    if (episode.path.size() > 2) ADD_FAILURE() << "accepted a jump";
  } catch (const avln::Error& e) {
    EXPECT_NE(std::string(e.what()).find("is not a candidate of"), std::string::npos) << e.what();
  }
  episode.path[1] = "no-such-viewpoint";
  EXPECT_THROW(planners::observe_route(w.scans, w.features(), episode), avln::Error);
}

TEST(Speaker, TeacherForcedLogProbabilityIsTheSumOfItsTokens) {
  const auto& w = test::policy_world();
  Speaker s(test::small_speaker_config(w), 3);
  const auto episodes = test::episodes(w.train, 3);
  const auto routes = routes_of(w, episodes);
  std::vector<std::vector<std::int64_t>> tokens;
  for (const auto& e : episodes) tokens.push_back(s.encode(e.instruction));
  const auto batched = s.token_log_probs(routes, tokens);
  ASSERT_EQ(batched.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_EQ(batched[i].size(), tokens[i].size() - 1);  // every token after <BOS>, <EOS> included
    // Alone, the same instruction gets the same terms (padding of the batch changes nothing).
    const auto alone = s.token_log_probs({&routes[i], 1}, {&tokens[i], 1});
    double sum = 0, sum_alone = 0;
    for (std::size_t k = 0; k < batched[i].size(); ++k) {
      EXPECT_LT(batched[i][k], 0.0);
      EXPECT_NEAR(batched[i][k], alone[0][k], 1e-5);
      sum += batched[i][k];
      sum_alone += alone[0][k];
    }
    EXPECT_NEAR(sum, sum_alone, 1e-4);
    // A prefix ending in <EOS> scores its tokens with the same terms: log p factorises by position.
    std::vector<std::int64_t> prefix(tokens[i].begin(), tokens[i].begin() + 3);
    prefix.push_back(graph::Vocabulary::kEos);
    const auto p = s.token_log_probs({&routes[i], 1}, {&prefix, 1});
    ASSERT_EQ(p[0].size(), 3u);
    EXPECT_NEAR(p[0][0], batched[i][0], 1e-5);
    EXPECT_NEAR(p[0][1], batched[i][1], 1e-5);
  }
}

TEST(Speaker, GreedyDecodingIsDeterministicAndItsOwnBestScore) {
  const auto& w = test::policy_world();
  Speaker s(test::small_speaker_config(w), 5);
  const auto routes = routes_of(w, test::episodes(w.train, 4));
  const auto a = s.generate(routes, {.max_length = 12});
  const auto b = s.generate(routes, {.max_length = 12});
  EXPECT_EQ(a, b);
  for (const auto& words : a) {
    EXPECT_LE(words.size(), 12u);
    for (const auto id : words) {
      EXPECT_NE(id, graph::Vocabulary::kUnk);
      EXPECT_NE(id, graph::Vocabulary::kPad);
      EXPECT_NE(id, s.vocabulary().bos());
      EXPECT_NE(id, graph::Vocabulary::kEos);
    }
  }
  // Each greedy word is the argmax given its prefix: no single-word change scores higher there.
  std::vector<std::int64_t> greedy{s.vocabulary().bos()};
  greedy.insert(greedy.end(), a[0].begin(), a[0].end());
  greedy.push_back(graph::Vocabulary::kEos);
  const auto lp = s.token_log_probs({&routes[0], 1}, {&greedy, 1})[0];
  std::vector<std::int64_t> other = greedy;
  other[1] = other[1] == 3 ? 4 : 3;
  const auto lq = s.token_log_probs({&routes[0], 1}, {&other, 1})[0];
  EXPECT_GE(lp[0], lq[0]);
  // The decoded text tokenizes back to the same ids.
  const auto text = s.decode(a[0]);
  const auto again = s.encode(text);
  if (!a[0].empty()) {
    ASSERT_EQ(again.size(), a[0].size() + 2);
    EXPECT_TRUE(std::equal(a[0].begin(), a[0].end(), again.begin() + 1)) << text;
  }
}

TEST(Speaker, SamplingDependsOnTheSeedAndTheKeyOnly) {
  const auto& w = test::policy_world();
  Speaker s(test::small_speaker_config(w), 5);
  const auto episodes = test::episodes(w.train, 4);
  const auto routes = routes_of(w, episodes);
  const std::vector<std::string> keys{"a", "b", "c", "d"};
  const auto one = s.generate(routes, {.sample = true, .seed = 7, .max_length = 10}, keys);
  const auto two = s.generate(routes, {.sample = true, .seed = 7, .max_length = 10}, keys);
  EXPECT_EQ(one, two);
  // Route 2 alone, with its key, gets the same words as in the batch.
  const auto alone =
      s.generate({&routes[2], 1}, {.sample = true, .seed = 7, .max_length = 10}, {&keys[2], 1});
  EXPECT_EQ(alone[0], one[2]);
  const auto other = s.generate(routes, {.sample = true, .seed = 8, .max_length = 10}, keys);
  EXPECT_NE(one, other);
  EXPECT_THROW(s.generate(routes, {.sample = true}), Error);  // no keys
}

TEST(SpeakerRouteScorer, GivesTheMeanTokenLogProbabilityOfEachPath) {
  const auto& w = test::policy_world();
  Speaker s(test::small_speaker_config(w), 2);
  const auto& episode = w.train.front();
  const auto& scan = w.scans.scan(episode.scan);
  std::vector<graph::VertexId> reference;
  for (const auto& id : episode.path) reference.push_back(*scan.find(id));
  const std::vector<std::vector<graph::VertexId>> paths{reference, {reference.front()}};
  SpeakerRouteScorer scorer(s, w.scans, w.features());
  const auto means = scorer.mean_token_log_probs(episode, paths);
  ASSERT_EQ(means.size(), 2u);
  const auto route = planners::observe_route(w.scans, w.features(), episode);
  const auto tokens = s.encode(episode.instruction);
  const auto terms = s.token_log_probs({&route, 1}, {&tokens, 1})[0];
  double sum = 0;
  for (double t : terms) sum += t;
  EXPECT_NEAR(means[0], sum / static_cast<double>(terms.size()), 1e-6);
  EXPECT_NE(means[0], means[1]);  // the route matters
  auto empty = episode;
  empty.instruction = "";
  EXPECT_THROW(scorer.mean_token_log_probs(empty, paths), Error);
}

SpeakerTrainOptions train_options() { return {.batch = 4, .seed = 3, .learning_rate = 3e-3}; }

TEST(SpeakerTrainer, LowersTheLossAndResumesBitExactly) {
  const auto& w = test::policy_world();
  const auto train = test::episodes(w.train, 12);
  const auto dir = test::temp_dir("speaker_resume");
  Speaker a(test::small_speaker_config(w), 1);
  const double before = speaker_loss(a, w.scans, w.features(), train, 8);
  {
    SpeakerTrainer t(a, w.scans, w.features(), train, train_options());
    for (int i = 0; i < 6; ++i) EXPECT_TRUE(std::isfinite(t.step().total));
  }
  EXPECT_LT(speaker_loss(a, w.scans, w.features(), train, 8), before);
  EXPECT_FALSE(a.training());
  Speaker b(test::small_speaker_config(w), 1);
  {
    SpeakerTrainer t(b, w.scans, w.features(), train, train_options());
    for (int i = 0; i < 2; ++i) t.step();
    t.save_checkpoint(dir / "checkpoint.pt");
  }
  Speaker c(test::small_speaker_config(w), 77);
  SpeakerTrainer t(c, w.scans, w.features(), train, train_options());
  t.load_checkpoint(dir / "checkpoint.pt");
  EXPECT_EQ(t.iteration(), 2);
  for (int i = 0; i < 4; ++i) t.step();
  a.save(dir / "a.pt");
  c.save(dir / "c.pt");
  EXPECT_EQ(graph::read_text_file(dir / "a.pt"), graph::read_text_file(dir / "c.pt"));
  auto other = train_options();
  other.learning_rate = 1e-2;
  SpeakerTrainer u(c, w.scans, w.features(), train, other);
  EXPECT_THROW(u.load_checkpoint(dir / "checkpoint.pt"), Error);
}

TEST(SpeakerTrainer, BleuOfTheReferencesThemselves) {
  // speak_paths groups the episodes by path and keeps every instruction of a path as a reference.
  const auto& w = test::policy_world();
  Speaker s(test::small_speaker_config(w), 1);
  const auto spoken = speak_paths(s, w.scans, w.features(), w.val, 4);
  std::size_t references = 0;
  for (const auto& r : spoken.references) references += r.size();
  EXPECT_EQ(references, w.val.size());
  EXPECT_LT(spoken.paths.size(), w.val.size());
  const auto perfect =
      evaluation::corpus_bleu(std::vector<evaluation::Sentence>(spoken.references.size()), spoken.references);
  EXPECT_EQ(perfect.bleu, 0.0);
  std::vector<evaluation::Sentence> firsts;
  for (const auto& r : spoken.references) firsts.push_back(r.front());
  EXPECT_DOUBLE_EQ(evaluation::corpus_bleu(firsts, spoken.references).bleu, 1.0);
}

TEST(SpeakerCheckpoint, RoundTripsAndRefusesOtherKinds) {
  const auto& w = test::policy_world();
  const auto dir = test::temp_dir("speaker_checkpoint");
  Speaker s(test::small_speaker_config(w), 1);
  s.save(dir / "speaker.pt");
  auto t = Speaker::load(dir / "speaker.pt");
  EXPECT_EQ(t.config(), s.config());
  const auto routes = routes_of(w, test::episodes(w.train, 2));
  EXPECT_EQ(t.generate(routes, {.max_length = 8}), s.generate(routes, {.max_length = 8}));
  auto f = test::small_follower(w);
  f.save(dir / "follower.pt");
  EXPECT_THROW(Speaker::load(dir / "follower.pt"), Error);
  EXPECT_THROW(Follower::load(dir / "speaker.pt", test::encoder(w)), Error);
  try {
    Speaker::load(dir / "follower.pt");
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("follower.pt"), std::string::npos) << e.what();
  }
}

TEST(SpeakerTrainer, RefusesEpisodesWithoutInstructionsOrObservationsOfAnotherSize) {
  const auto& w = test::policy_world();
  Speaker s(test::small_speaker_config(w), 1);
  auto train = test::episodes(w.train, 2);
  train[1].instruction.clear();
  EXPECT_THROW(SpeakerTrainer(s, w.scans, w.features(), train, train_options()), Error);
  EXPECT_THROW(SpeakerTrainer(s, w.scans, w.features(), {}, train_options()), Error);
  const auto routes = routes_of(w, test::episodes(w.train, 1));
  std::vector<std::int64_t> bad{5, 6};  // no <BOS>
  EXPECT_THROW(s.token_log_probs({&routes[0], 1}, {&bad, 1}), Error);
  std::vector<std::int64_t> outside{s.vocabulary().bos(), 100000};
  EXPECT_THROW(s.token_log_probs({&routes[0], 1}, {&outside, 1}), Error);
}

}  // namespace
}  // namespace avln::policy
