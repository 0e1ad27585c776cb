// The lock-step navigator: teacher forcing reproduces the shortest paths, masking, bad scorers.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <avln/detail/json.hpp>
#include <avln/graph/dataset.hpp>
#include <avln/graph/io.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/navigator.hpp>
#include <map>

#include "test_data.hpp"

namespace avln::planners {
namespace {

std::vector<graph::Episode> val_seen() {
  return graph::Dataset::load(test::data_dir() / "R2R" / "R2R_val_seen.json").episodes();
}

// instr_id -> de-duplicated viewpoints of the reference shortest agent.
std::map<std::string, std::vector<std::string>> reference_shortest_paths() {
  const auto file = test::data_dir() / "reference" / "val_seen" / "shortest_agent.json.gz";
  const std::string text = graph::read_text_file(file);
  simdjson::dom::parser parser;
  std::map<std::string, std::vector<std::string>> out;
  for (auto item : detail::array(detail::parse_json(parser, text, file.string()), file.string(), "")) {
    auto obj = detail::object(item, file.string(), "");
    const std::string id =
        detail::string(detail::field(obj, "instr_id", file.string(), ""), file.string(), "");
    graph::Trajectory t;
    for (auto e : detail::array(detail::field(obj, "trajectory", file.string(), id), file.string(), id))
      t.push_back({std::string(detail::array(e, file.string(), id).at(0).get_string().value()), 0, 0});
    out[id] = viewpoint_path(t);
  }
  return out;
}

TEST(Navigator, TeacherScorerFollowsTheReferenceShortestPaths) {
  AVLN_REQUIRE_DATA();
  const auto episodes = val_seen();
  TeacherScorer teacher;
  Navigator nav(test::real_scans(), teacher, {.choice = Choice::argmax});
  const auto results = nav.run_all(episodes, 64);
  const auto reference = reference_shortest_paths();
  ASSERT_EQ(results.size(), episodes.size());
  ASSERT_EQ(reference.size(), episodes.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    ASSERT_EQ(results[i].instr_id, episodes[i].instr_id);
    const auto path = viewpoint_path(results[i].trajectory);
    EXPECT_EQ(path.back(), episodes[i].goal()) << episodes[i].instr_id;
    EXPECT_EQ(path, reference.at(episodes[i].instr_id)) << episodes[i].instr_id;
  }
}

TEST(Navigator, TeacherForcingEqualsArgmaxOverTheTeacherScorer) {
  AVLN_REQUIRE_DATA();
  auto episodes = val_seen();
  episodes.resize(40);
  UniformScorer uniform;
  TeacherScorer teacher;
  const auto forced = Navigator(test::real_scans(), uniform, {.choice = Choice::teacher}).run(episodes);
  const auto scored = Navigator(test::real_scans(), teacher, {.choice = Choice::argmax}).run(episodes);
  for (std::size_t i = 0; i < forced.size(); ++i) EXPECT_EQ(forced[i].trajectory, scored[i].trajectory);
}

// Counts what the visitor sees: running episodes never include ended ones.
struct CountingVisitor : NavigatorVisitor {
  std::vector<int> steps_seen, ended;
  std::vector<bool> done;
  void on_step(int, std::span<const StepObservation> obs, std::span<const Logits>,
               std::span<const int>) override {
    for (const auto& o : obs) {
      EXPECT_FALSE(done.at(o.slot));
      ++steps_seen.at(o.slot);
    }
  }
  void on_end(std::size_t slot, const graph::SimState&, bool) override {
    done.at(slot) = true;
    ++ended.at(slot);
  }
};

TEST(Navigator, EndedEpisodesAreMaskedAndTheStepLimitHolds) {
  AVLN_REQUIRE_DATA();
  auto episodes = val_seen();
  episodes.resize(20);
  RandomScorer random(7);
  Navigator nav(test::real_scans(), random, {.choice = Choice::sample, .max_steps = 5, .seed = 3});
  CountingVisitor v;
  v.steps_seen.assign(20, 0);
  v.ended.assign(20, 0);
  v.done.assign(20, false);
  const auto results = nav.run(episodes, &v);
  for (std::size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(v.ended[i], 1);
    EXPECT_LE(v.steps_seen[i], 5);
    EXPECT_LE(viewpoint_path(results[i].trajectory).size(), 6u);
  }
}

TEST(Navigator, SamplingIsDeterministicForASeed) {
  AVLN_REQUIRE_DATA();
  auto episodes = val_seen();
  episodes.resize(30);
  auto run = [&](std::uint64_t seed) {
    UniformScorer uniform;
    return Navigator(test::real_scans(), uniform, {.choice = Choice::sample, .seed = seed}).run(episodes);
  };
  const auto a = run(1), b = run(1), c = run(2);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].trajectory, b[i].trajectory);
    differs = differs || a[i].trajectory != c[i].trajectory;
  }
  EXPECT_TRUE(differs);
}

struct WrongSizeScorer : Scorer {
  void begin(std::span<const graph::Episode>) override {}
  void score(std::span<const StepObservation> obs, std::vector<Logits>& logits) override {
    logits.assign(obs.size(), Logits::Zero(1));
  }
  void reorder(std::span<const std::size_t>) override {}
};

TEST(Navigator, LogitsOfTheWrongSizeAreAnError) {
  AVLN_REQUIRE_DATA();
  auto episodes = val_seen();
  episodes.resize(1);
  WrongSizeScorer bad;
  Navigator nav(test::real_scans(), bad, {});
  try {
    nav.run(episodes);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(episodes[0].instr_id), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("step 0"), std::string::npos) << e.what();
  }
}

TEST(Navigator, UnknownScanIsAnError) {
  AVLN_REQUIRE_DATA();
  auto episodes = val_seen();
  episodes.resize(1);
  episodes[0].scan = "noSuchScan";
  UniformScorer uniform;
  try {
    Navigator(test::real_scans(), uniform, {}).run(episodes);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scan noSuchScan"), std::string::npos) << e.what();
  }
}

TEST(Navigator, TeacherForcingWithoutAGoalIsAnError) {
  AVLN_REQUIRE_DATA();
  auto episodes = val_seen();
  episodes.resize(1);
  episodes[0].path.resize(1);
  UniformScorer uniform;
  EXPECT_THROW(Navigator(test::real_scans(), uniform, {.choice = Choice::teacher}).run(episodes), Error);
}

TEST(Actions, ArgmaxTakesTheFirstMaximum) {
  Logits l(4);
  l << 1, 3, 3, kMaskedLogit;
  EXPECT_EQ(argmax_action(l), 1);
}

RC_GTEST_PROP(Actions, SamplingNeverPicksAMaskedAction, (std::uint64_t seed)) {
  std::mt19937_64 rng(seed);
  const int n = 1 + static_cast<int>(rng() % 8);
  Logits l(n);
  for (int k = 0; k < n; ++k)
    l[k] = (rng() % 3 == 0) ? kMaskedLogit : static_cast<float>(uniform01(rng) * 10 - 5);
  l[static_cast<int>(rng() % n)] = 0.5f;
  for (int r = 0; r < 20; ++r) RC_ASSERT(l[sample_action(l, rng)] != kMaskedLogit);
}

}  // namespace
}  // namespace avln::planners
