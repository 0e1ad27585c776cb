// The lock-step navigator: teacher forcing reproduces the shortest paths, masking, bad scorers.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <avln/detail/json.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/io.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/navigator.hpp>
#include <map>
#include <stdexcept>
#include <type_traits>

#include "synthetic_scans.hpp"
#include "test_data.hpp"

namespace avln::planners {
namespace {

// The viewpoints of a trajectory without its turns in place.
std::vector<std::string> viewpoint_path(const graph::Trajectory& trajectory) {
  return graph::without_consecutive_repeats(trajectory, &graph::TrajectoryEntry::viewpoint);
}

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

void expect_teacher_forcing_equals_argmax(const graph::ScanSet& scans,
                                          std::span<const graph::Episode> episodes) {
  UniformScorer uniform;
  TeacherScorer teacher;
  const auto forced = Navigator(scans, uniform, {.choice = Choice::teacher}).run(episodes);
  const auto scored = Navigator(scans, teacher, {.choice = Choice::argmax}).run(episodes);
  ASSERT_EQ(forced.size(), scored.size());
  for (std::size_t i = 0; i < forced.size(); ++i) EXPECT_EQ(forced[i].trajectory, scored[i].trajectory);
}

TEST(Navigator, TeacherForcingEqualsArgmaxOverTheTeacherScorer) {
  AVLN_REQUIRE_DATA();
  auto episodes = val_seen();
  episodes.resize(40);
  expect_teacher_forcing_equals_argmax(test::real_scans(), episodes);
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

// Random sampling, 5 steps at most: every episode ends once, ended ones are never scored again.
// Returns how many episodes stopped before the limit.
std::size_t check_masking(const graph::ScanSet& scans, std::span<const graph::Episode> episodes) {
  const std::size_t n = episodes.size();
  RandomScorer random(7);
  Navigator nav(scans, random, {.choice = Choice::sample, .max_steps = 5, .seed = 3});
  CountingVisitor v;
  v.steps_seen.assign(n, 0);
  v.ended.assign(n, 0);
  v.done.assign(n, false);
  const auto results = nav.run(episodes, &v);
  std::size_t stopped_early = 0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(v.ended[i], 1);
    EXPECT_LE(v.steps_seen[i], 5);
    EXPECT_LE(viewpoint_path(results[i].trajectory).size(), 6u);
    stopped_early += v.steps_seen[i] < 5 ? 1 : 0;
  }
  return stopped_early;
}

TEST(Navigator, EndedEpisodesAreMaskedAndTheStepLimitHolds) {
  AVLN_REQUIRE_DATA();
  auto episodes = val_seen();
  episodes.resize(20);
  check_masking(test::real_scans(), episodes);
}

void expect_sampling_deterministic(const graph::ScanSet& scans, std::span<const graph::Episode> episodes) {
  auto run = [&](std::uint64_t seed) {
    UniformScorer uniform;
    return Navigator(scans, uniform, {.choice = Choice::sample, .seed = seed}).run(episodes);
  };
  const auto a = run(1), b = run(1), c = run(2);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].trajectory, b[i].trajectory);
    differs = differs || a[i].trajectory != c[i].trajectory;
  }
  EXPECT_TRUE(differs);
}

TEST(Navigator, SamplingIsDeterministicForASeed) {
  AVLN_REQUIRE_DATA();
  auto episodes = val_seen();
  episodes.resize(30);
  expect_sampling_deterministic(test::real_scans(), episodes);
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

// ---- The same contracts on a synthetic world generated in the test (no real data needed).

const graph::ScanSet& synthetic() { return test::synthetic_scans().scans; }

std::vector<graph::Episode> synthetic_episodes() {
  auto episodes = test::synthetic_scans().train.episodes();
  const auto& unseen = test::synthetic_scans().val_unseen.episodes();
  episodes.insert(episodes.end(), unseen.begin(), unseen.end());
  return episodes;
}

static_assert(!std::is_constructible_v<Navigator, graph::ScanSet&&, Scorer&, Navigator::Options>);
static_assert(std::is_constructible_v<Navigator, const graph::ScanSet&, Scorer&, Navigator::Options>);

TEST(NavigatorSynthetic, TeacherScorerWalksTheShortestPathToTheGoal) {
  const auto episodes = synthetic_episodes();
  ASSERT_GE(episodes.size(), 50u);
  TeacherScorer teacher;
  const auto results = Navigator(synthetic(), teacher, {.choice = Choice::argmax}).run_all(episodes, 16);
  ASSERT_EQ(results.size(), episodes.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& ep = episodes[i];
    ASSERT_EQ(results[i].instr_id, ep.instr_id);
    const auto& scan = synthetic().scan(ep.scan);
    std::vector<std::string> shortest;
    for (graph::VertexId v : synthetic().paths(ep.scan).path(scan.index(ep.start()), scan.index(ep.goal())))
      shortest.push_back(scan.viewpoint_id(v));
    EXPECT_EQ(viewpoint_path(results[i].trajectory), shortest) << ep.instr_id;
    // The synthetic routes are shortest paths themselves (the R2R route rule).
    EXPECT_EQ(shortest, ep.path) << ep.instr_id;
  }
}

TEST(NavigatorSynthetic, EveryPrimitiveIsATurnATiltOrAMoveAlongAnEdge) {
  auto episodes = synthetic_episodes();
  RandomScorer random(5);
  const auto results =
      Navigator(synthetic(), random, {.choice = Choice::sample, .max_steps = 8, .seed = 9}).run(episodes);
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& scan = synthetic().scan(episodes[i].scan);
    const auto& t = results[i].trajectory;
    ASSERT_FALSE(t.empty());
    EXPECT_EQ(t.front().viewpoint, episodes[i].start());
    for (std::size_t k = 1; k < t.size(); ++k) {
      const bool turned = t[k].viewpoint == t[k - 1].viewpoint &&
                          (t[k].heading != t[k - 1].heading || t[k].elevation != t[k - 1].elevation);
      const bool moved = t[k].viewpoint != t[k - 1].viewpoint &&
                         scan.adjacent(scan.index(t[k - 1].viewpoint), scan.index(t[k].viewpoint));
      EXPECT_TRUE(turned || moved) << results[i].instr_id << " entry " << k;
    }
  }
}

// Each step's observation carries the navigation path so far: the start, then every viewpoint moved
// to, ending where the agent stands (what the visited graph feature reads).
TEST(NavigatorSynthetic, ObservationsCarryThePathWalkedSoFar) {
  struct PathChecker : NavigatorVisitor {
    std::map<std::size_t, std::vector<graph::VertexId>> walked;
    int steps = 0;
    void on_step(int, std::span<const StepObservation> obs, std::span<const Logits>,
                 std::span<const int>) override {
      for (const auto& o : obs) {
        auto& w = walked[o.slot];
        if (w.empty() || w.back() != o.viewpoint) w.push_back(o.viewpoint);
        ASSERT_NE(o.visited, nullptr);
        EXPECT_EQ(*o.visited, w) << o.episode->instr_id;
        ++steps;
      }
    }
  } checker;
  RandomScorer random(3);
  Navigator(synthetic(), random, {.choice = Choice::sample, .max_steps = 6, .seed = 2})
      .run(synthetic_episodes(), &checker);
  EXPECT_GT(checker.steps, 100);
}

TEST(NavigatorSynthetic, TeacherForcingEqualsArgmaxOverTheTeacherScorer) {
  expect_teacher_forcing_equals_argmax(synthetic(), synthetic_episodes());
}

TEST(NavigatorSynthetic, EndedEpisodesAreMaskedAndTheStepLimitHolds) {
  EXPECT_GT(check_masking(synthetic(), synthetic_episodes()), 0u);  // random logits pick STOP now and then
}

TEST(NavigatorSynthetic, SamplingIsDeterministicForASeed) {
  expect_sampling_deterministic(synthetic(), synthetic_episodes());
}

// Fails at a chosen step and records the calls it receives.
struct ThrowingScorer : Scorer {
  int throw_at_step = 0;
  int begins = 0, ends = 0, steps = 0;
  void begin(std::span<const graph::Episode>) override { ++begins; }
  void score(std::span<const StepObservation> obs, std::vector<Logits>& logits) override {
    if (steps++ == throw_at_step) throw std::runtime_error("scorer failed");
    for (const auto& o : obs) logits.push_back(Logits::Zero(o.stop_action() + 1));
  }
  void reorder(std::span<const std::size_t>) override {}
  void end() override { ++ends; }
};

TEST(NavigatorSynthetic, EndIsCalledOnceWhenScoreThrows) {
  const auto episodes = synthetic_episodes();
  for (int at : {0, 2}) {
    ThrowingScorer scorer;
    scorer.throw_at_step = at;
    Navigator nav(synthetic(), scorer, {.choice = Choice::teacher});
    EXPECT_EQ(test::error_of<std::runtime_error>([&] { nav.run(episodes); }), "scorer failed");
    EXPECT_EQ(scorer.begins, 1);
    EXPECT_EQ(scorer.ends, 1) << "throw at step " << at;
    EXPECT_EQ(scorer.steps, at + 1);
  }
  ThrowingScorer fine;
  fine.throw_at_step = -1;
  Navigator(synthetic(), fine, {.choice = Choice::teacher}).run(episodes);
  EXPECT_EQ(fine.begins, 1);
  EXPECT_EQ(fine.ends, 1);
}

TEST(NavigatorSynthetic, EndIsCalledOnceWhenAMoveFailsAfterScoring) {
  // Logits of the wrong size throw after score() returned: end() still closes the batch.
  struct Recording : WrongSizeScorer {
    int ends = 0;
    void end() override { ++ends; }
  } bad;
  auto episodes = synthetic_episodes();
  episodes.resize(3);
  EXPECT_THROW(Navigator(synthetic(), bad, {}).run(episodes), Error);
  EXPECT_EQ(bad.ends, 1);
}

TEST(NavigatorSyntheticErrors, WrongLogitSizeNamesScanEpisodeAndStep) {
  auto episodes = synthetic_episodes();
  episodes.resize(1);
  WrongSizeScorer bad;
  try {
    Navigator(synthetic(), bad, {}).run(episodes);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), episodes[0].scan);
    EXPECT_EQ(e.item(), "episode " + episodes[0].instr_id + " step 0");
  }
}

TEST(NavigatorSyntheticErrors, EpisodeErrorsPutTheScanAndTheEpisodeInTheirSlots) {
  const auto base = synthetic_episodes().front();
  const std::string item = "episode " + base.instr_id;
  UniformScorer uniform;
  auto fails = [&](graph::Episode ep, Choice choice = Choice::argmax) {
    return test::error_of<Error>([&] { Navigator(synthetic(), uniform, {.choice = choice}).run({&ep, 1}); });
  };
  auto ep = base;
  ep.scan = "noSuchScan";
  EXPECT_EQ(fails(ep), item + ": unknown scan noSuchScan");  // a ScanSet from memory has no folder
  ep = base;
  ep.path.front() = "nowhere";
  EXPECT_EQ(fails(ep), base.scan + ": " + item + ": unknown start viewpoint nowhere");
  ep = base;
  ep.path.back() = "nowhere";
  EXPECT_EQ(fails(ep), base.scan + ": " + item + ": unknown goal viewpoint nowhere");
  ep = base;
  ep.path.clear();
  EXPECT_EQ(fails(ep), base.scan + ": " + item + ": empty path");
  ep = base;
  ep.path.resize(1);
  EXPECT_EQ(fails(ep, Choice::teacher),
            base.scan + ": " + item + ": teacher forcing needs an episode with a goal");
}

TEST(NavigatorSynthetic, ChoiceNamesFollowTheEnumConvention) {
  EXPECT_EQ(enum_name(Choice::teacher), "teacher");
  EXPECT_EQ(parse_enum<Choice>("argmax"), Choice::argmax);
  EXPECT_EQ(enum_choices<Choice>(), "teacher, sample, argmax");
  EXPECT_FALSE(parse_enum<Choice>("greedy").has_value());
}

}  // namespace
}  // namespace avln::planners
