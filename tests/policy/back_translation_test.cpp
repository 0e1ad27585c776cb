// On-the-fly back-translation: the speaker's generation under a mask equals its generation on masked
// features, back_translate writes that for the shortest path, the follower under a batch mask scores
// as on masked features without feature dropout, and the compatibility checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/planners/navigator.hpp>
#include <avln/policy/back_translation.hpp>
#include <avln/policy/error.hpp>

#include "policy_fixture.hpp"

namespace avln::policy {
namespace {

// A mask over the visual columns: 0 for every third column, 2 elsewhere (p = 0.5's values).
std::vector<float> test_mask(const test::PolicyData& w) {
  std::vector<float> mask(w.spec.visual_size());
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = i % 3 == 1 ? 0.0f : 2.0f;
  return mask;
}

void mask_rows(planners::FeatureMatrix& rows, std::span<const float> mask) {
  for (Eigen::Index c = 0; c < static_cast<Eigen::Index>(mask.size()); ++c) rows.col(c) *= mask[c];
}

// The observations of `inner` with the visual columns of every row multiplied by `mask`.
class MaskedObservations final : public planners::ObservationSource {
 public:
  MaskedObservations(const planners::ObservationSource& inner, std::vector<float> mask)
      : inner_(inner), mask_(std::move(mask)) {}
  int feature_size() const override { return inner_.feature_size(); }
  bool has(const graph::Scan& scan, graph::VertexId v) const override { return inner_.has(scan, v); }
  void fill(planners::StepObservation& obs) const override {
    inner_.fill(obs);
    mask_rows(obs.panorama, mask_);
    mask_rows(obs.candidate_features, mask_);
  }

 private:
  const planners::ObservationSource& inner_;
  std::vector<float> mask_;
};

TEST(BackTranslation, GeneratesWhatTheSpeakerWritesOnTheMaskedShortestPath) {
  const auto& w = test::policy_world();
  Speaker s(test::small_speaker_config(w), 4);
  const auto episodes = test::episodes(w.train, 5, 2);
  const auto mask = test_mask(w);
  std::vector<planners::RouteObservation> routes, masked;
  for (const auto& e : episodes) {
    routes.push_back(planners::observe_route(w.scans, w.features(), e));
    masked.push_back(routes.back());
    mask_rows(masked.back().panoramas, mask);
    mask_rows(masked.back().actions, mask);
  }
  EXPECT_EQ(s.generate(routes, {.visual_mask = mask}), s.generate(masked, {}));
  // Sampled words follow every change of the logits: the mask changes them.
  std::vector<std::string> keys;
  for (const auto& e : episodes) keys.push_back(e.instr_id);
  const auto sampled = s.generate(masked, {.sample = true, .seed = 5}, keys);
  EXPECT_EQ(s.generate(routes, {.sample = true, .seed = 5, .visual_mask = mask}, keys), sampled);
  EXPECT_NE(s.generate(routes, {.sample = true, .seed = 5}, keys), sampled);
  // back_translate: the same greedy words (at least one, at most 120) in evaluation mode, for the
  // shortest path even when the episode's path is only its two ends.
  const auto expected = s.generate(masked, {.max_length = 120, .min_length = 1});
  auto ends = episodes;
  for (auto& e : ends) e.path = {e.start(), e.goal()};
  s.set_training(true);
  const BackTranslation bt{.speaker = &s, .observations = &w.features()};
  const auto written = back_translate(bt, w.scans, ends, mask);
  EXPECT_TRUE(s.training());
  ASSERT_EQ(written.size(), episodes.size());
  for (std::size_t i = 0; i < written.size(); ++i) {
    EXPECT_FALSE(expected[i].empty());
    EXPECT_EQ(written[i].instruction, s.decode(expected[i])) << i;
    EXPECT_EQ(written[i].instr_id, episodes[i].instr_id);
    EXPECT_EQ(written[i].path, ends[i].path);
    const auto ids = s.encode(written[i].instruction);  // the same ids back (cut to 40 tokens)
    ASSERT_GE(ids.size(), 3u);
    EXPECT_TRUE(std::equal(ids.begin() + 1, ids.end() - 1, expected[i].begin())) << i;
  }
  EXPECT_THROW(back_translate(bt, w.scans, ends, std::vector<float>(3, 1.0f)), Error);
}

// Logits of every step of a teacher-forced batch.
struct LogitRecorder final : planners::NavigatorVisitor {
  std::vector<planners::Logits> logits;
  void on_step(int, std::span<const planners::StepObservation>, std::span<const planners::Logits> l,
               std::span<const int>) override {
    logits.insert(logits.end(), l.begin(), l.end());
  }
};

std::vector<planners::Logits> teacher_logits(Follower& f, const planners::ObservationSource& features,
                                             std::span<const graph::Episode> episodes) {
  const auto& w = test::policy_world();
  planners::Navigator nav(w.scans, f, {.choice = planners::Choice::teacher, .max_steps = 8}, &features);
  LogitRecorder recorder;
  nav.run(episodes, &recorder);
  return recorder.logits;
}

// With ordinary dropout off (feature and environmental dropout on), a follower in training mode under
// a batch mask scores every step as an evaluation-mode follower on masked features: the mask reaches
// every panorama and candidate row, and replaces feature dropout and the per-building masks.
TEST(BackTranslation, TheFollowerUnderABatchMaskSeesMaskedFeaturesOnly) {
  const auto& w = test::policy_world();
  auto c = test::small_config(w);
  c.dropout = 0;
  c.feature_dropout = 0.4;
  c.environment_dropout = 0.5;
  Follower masked(c, test::encoder(w), 9), plain(c, test::encoder(w), 9);
  const auto episodes = test::episodes(w.train, 4, 1);
  const auto mask = test_mask(w);
  const MaskedObservations masked_features(w.features(), mask);
  const auto expected = teacher_logits(plain, masked_features, episodes);
  masked.set_batch_mask(mask);
  masked.set_training(true);
  const auto seen = teacher_logits(masked, w.features(), episodes);
  ASSERT_EQ(seen.size(), expected.size());
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_TRUE(seen[i].isApprox(expected[i], 1e-5f)) << i;
  // Evaluation mode ignores the mask; clearing it brings feature dropout back.
  masked.set_training(false);
  const auto unmasked = teacher_logits(plain, w.features(), episodes);
  const auto eval = teacher_logits(masked, w.features(), episodes);
  for (std::size_t i = 0; i < eval.size(); ++i) EXPECT_TRUE(eval[i].isApprox(unmasked[i], 1e-6f)) << i;
  masked.set_batch_mask({});
  masked.set_training(true);
  EXPECT_FALSE(teacher_logits(masked, masked_features, episodes)[0].isApprox(expected[0], 1e-5f));
  EXPECT_THROW(masked.set_batch_mask(std::vector<float>(2, 1.0f)), Error);
}

TEST(BackTranslation, RefusesASpeakerOfAnotherVocabularyOrOtherObjectWords) {
  const auto& w = test::policy_world();
  const auto follower = test::small_config(w);
  check_back_translation(Speaker(test::small_speaker_config(w), 1), follower, "speaker.pt");
  auto words = test::small_speaker_config(w);
  std::swap(words.vocabulary[3], words.vocabulary[4]);
  try {
    check_back_translation(Speaker(words, 1), follower, "speaker.pt");
    ADD_FAILURE() << "accepted another vocabulary";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("speaker.pt: vocabulary: "), std::string::npos) << e.what();
  }
  auto objects = test::small_speaker_config(w);
  objects.observations.vocabulary.pop_back();
  objects.feature_size = objects.observations.feature_size();
  try {
    check_back_translation(Speaker(objects, 1), follower, "speaker.pt");
    ADD_FAILURE() << "accepted other object words";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot share a mask"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace avln::policy
