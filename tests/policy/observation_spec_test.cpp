// The observation spec of a checkpoint: JSON read and written in full, bad fields named, and a
// checkpoint rebuilds exactly the observations it was trained on.
#include <gtest/gtest.h>

#include <avln/graph/panorama.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/observation_spec.hpp>
#include <cstring>

#include "policy_fixture.hpp"

namespace avln::policy {
namespace {

ObservationSpec custom() {
  ObservationSpec s;
  s.weight = graph::ObjectWeight::binary;
  s.normalisation = graph::Normalisation::l2;
  s.allow_missing = true;
  s.vocabulary = {"chair", "table", "bed"};
  return s;
}

TEST(ObservationSpec, JsonRoundTripsEveryField) {
  const auto s = custom();
  EXPECT_EQ(s.to_json(),
            "{\"kind\": \"objects\", \"weight\": \"binary\", \"normalisation\": \"l2\", \"hash_dims\": 0, "
            "\"allow_missing\": true, \"angle_size\": 128, \"vocabulary\": [\"chair\", \"table\", \"bed\"], "
            "\"view_encoding\": \"bag\", \"graph_features\": false}");
  EXPECT_EQ(ObservationSpec::from_json(s.to_json(), "m.pt"), s);
  auto tied = s;
  tied.view_encoding = ViewEncoding::tied_words;
  tied.graph_features = true;
  EXPECT_EQ(ObservationSpec::from_json(tied.to_json(), "m.pt"), tied);
  EXPECT_EQ(tied.feature_size(), 3 + 128 + 4);
  ObservationSpec hashed;
  hashed.hash_dims = 64;
  hashed.angle_size = 32;
  EXPECT_EQ(ObservationSpec::from_json(hashed.to_json(), "m.pt"), hashed);
}

TEST(ObservationSpec, MissingUnknownAndBadFieldsAreErrorsNamingTheCheckpoint) {
  auto json = custom().to_json();
  auto without = [&](const std::string& field) {
    auto j = json;
    const auto at = j.find(", \"" + field + "\"");
    const auto end = j.find(", \"", at + 3);
    return j.erase(at, end - at);
  };
  auto error = [](const std::string& j) {
    return test::error_of<Error>([&] { ObservationSpec::from_json(j, "m.pt"); });
  };
  EXPECT_NE(error(without("normalisation")).find("m.pt: observations"), std::string::npos);
  EXPECT_NE(error(without("normalisation")).find("normalisation"), std::string::npos);
  EXPECT_EQ(error("{\"colour\": 1, " + json.substr(1)), "m.pt: observations colour: unknown field");
  auto bad = json;
  bad.replace(bad.find("\"l2\""), 4, "\"l3\"");
  EXPECT_EQ(error(bad), "m.pt: observations normalisation: unknown 'l3' (expected none, l1, l2)");
  bad = json;
  bad.replace(bad.find("\"objects\""), 9, "\"cnn\"");
  EXPECT_EQ(error(bad), "m.pt: observations kind: unknown 'cnn' (expected objects)");
  bad = json;
  const std::string words = "[\"chair\", \"table\", \"bed\"]";
  bad.replace(bad.find(words), words.size(), "[]");
  EXPECT_EQ(error(bad), "m.pt: observations vocabulary: give either a vocabulary or hash_dims > 0");
  bad = json;
  bad.replace(bad.find("\"bag\""), 5, "\"bow\"");
  EXPECT_EQ(error(bad), "m.pt: observations view_encoding: unknown 'bow' (expected bag, tied_words)");
  bad = json.substr(0, json.rfind("false")) + "1}";
  EXPECT_NE(error(bad).find("m.pt: observations graph_features"), std::string::npos);
  // The fields added after the first release may be absent (older checkpoints): today's defaults.
  const auto old = ObservationSpec::from_json(json.substr(0, json.find(", \"view_encoding\"")) + "}", "m.pt");
  EXPECT_EQ(old.view_encoding, ViewEncoding::bag);
  EXPECT_FALSE(old.graph_features);
}

// Every feature row a source gives for the first steps of some episodes.
std::vector<planners::FeatureMatrix> rows(const test::PolicyData& w,
                                          const planners::ObservationSource& source) {
  std::vector<planners::FeatureMatrix> out;
  for (const auto& e : test::episodes(w.val, 4)) {
    planners::StepObservation obs;
    obs.scan = &w.scans.scan(e.scan);
    obs.viewpoint = *obs.scan->find(e.start());
    obs.view_index = 14;
    const auto candidates = graph::panorama_candidates(*obs.scan, obs.viewpoint, obs.view_index);
    obs.candidates = &candidates;
    source.fill(obs);
    out.push_back(obs.panorama);
    out.push_back(obs.candidate_features);
  }
  return out;
}

TEST(ObservationSpec, ACheckpointRebuildsExactlyTheObservationsItWasTrainedOn) {
  const auto& w = test::policy_world();
  auto spec = w.spec;
  spec.weight = graph::ObjectWeight::binary;
  spec.normalisation = graph::Normalisation::l2;
  const auto trained_on = build_observations(spec, w.dir / "BBox", w.scans);
  auto c = test::small_config(w);
  c.observations = spec;
  const auto file = test::temp_dir("observation_spec") / "model.pt";
  Follower(c, test::encoder(w), 1).save(file);

  const auto loaded = Follower::load(file, test::encoder(w));
  EXPECT_EQ(loaded.config().observations, spec);
  const auto rebuilt = build_observations(loaded.config().observations, w.dir / "BBox", w.scans);
  const auto expected = rows(w, *trained_on.features), actual = rows(w, *rebuilt.features);
  ASSERT_EQ(expected.size(), actual.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(expected[i].rows(), actual[i].rows());
    ASSERT_EQ(expected[i].cols(), actual[i].cols());
    EXPECT_EQ(0, std::memcmp(expected[i].data(), actual[i].data(), sizeof(float) * expected[i].size()));
  }
  // The encoding matters: the default weights give other rows (so the comparison above can fail).
  const auto defaults = rows(w, w.features());
  bool differs = false;
  for (std::size_t i = 0; i < defaults.size(); ++i) differs = differs || defaults[i] != expected[i];
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace avln::policy
