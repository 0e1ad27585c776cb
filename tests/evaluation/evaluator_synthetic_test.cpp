// The evaluator on a synthetic world generated in the test (no real data needed): the reference path
// itself scores perfectly, staying at the start scores by hand-computable rules, and the variants' id
// rules hold on a whole split.
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/evaluation/error.hpp>
#include <avln/evaluation/evaluator.hpp>
#include <avln/evaluation/path_metrics.hpp>
#include <cmath>
#include <type_traits>

#include "synthetic_scans.hpp"
#include "test_data.hpp"

namespace {

using namespace avln::evaluation;
using avln::graph::EpisodeResult;
using avln::graph::Trajectory;

static_assert(!std::is_constructible_v<Evaluator, avln::graph::ScanSet&&, std::vector<avln::graph::Episode>>);
static_assert(
    std::is_constructible_v<Evaluator, const avln::graph::ScanSet&, std::vector<avln::graph::Episode>>);

const avln::test::SyntheticScans& world() { return avln::test::synthetic_scans(); }

// One entry per viewpoint of `path`, each repeated once as a turn in place.
Trajectory with_turns(const std::vector<std::string>& path) {
  Trajectory t;
  for (const auto& vp : path) {
    t.push_back({vp, 0.0, 0.0});
    t.push_back({vp, 0.5, 0.0});
  }
  return t;
}

TEST(EvaluatorSynthetic, TheReferencePathScoresPerfectly) {
  const auto& episodes = world().val_unseen.episodes();
  const Evaluator evaluator(world().scans, episodes, {.variant = Variant::envdrop});
  std::vector<EpisodeResult> results;
  for (const auto& ep : episodes) results.push_back({ep.instr_id, with_turns(ep.path)});
  const Evaluation out = evaluator.evaluate(results, "synthetic.json");
  ASSERT_EQ(out.episodes.size(), episodes.size());
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    const auto& m = out.episodes[i];
    const auto& scan = world().scans.scan(episodes[i].scan);
    const auto& sp = world().scans.paths(episodes[i].scan);
    std::vector<avln::graph::VertexId> path;
    for (const auto& vp : episodes[i].path) path.push_back(scan.index(vp));
    EXPECT_EQ(m.ne, 0.0);
    EXPECT_EQ(m.oe, 0.0);
    EXPECT_EQ(m.tl, avln::graph::geodesic_length(sp, path));
    EXPECT_NEAR(m.tl, m.sp, 1e-9);  // synthetic routes are shortest paths
    EXPECT_EQ(m.steps, 2 * path.size() - 1);
    EXPECT_TRUE(m.success);
    EXPECT_NEAR(m.spl, 1.0, 1e-9);
    EXPECT_EQ(m.ndtw, 1.0);  // the turns are removed before DTW
    EXPECT_EQ(m.sdtw, 1.0);
    EXPECT_EQ(m.cls, 1.0);
  }
  EXPECT_EQ(out.summary.success_rate, 1.0);
  EXPECT_EQ(out.summary.ndtw, 1.0);
}

TEST(EvaluatorSynthetic, StayingAtTheStartScoresTheShortestDistanceAsError) {
  const auto& episodes = world().val_seen.episodes();
  const Evaluator evaluator(world().scans, episodes);  // MP rules: ids <path_id>_0.._2
  std::vector<EpisodeResult> results;
  for (const auto& id : evaluator.expected_ids()) {
    const auto& ep =
        *std::find_if(episodes.begin(), episodes.end(), [&](const auto& e) { return e.instr_id == id; });
    results.push_back({id, {{ep.start(), 1.0, 0.0}}});
  }
  const Evaluation out = evaluator.evaluate(results);
  ASSERT_EQ(out.episodes.size(), results.size());
  double success = 0, error = 0;
  for (std::size_t i = 0; i < out.episodes.size(); ++i) {
    const auto& m = out.episodes[i];
    EXPECT_EQ(m.tl, 0.0);
    EXPECT_EQ(m.steps, 0u);
    EXPECT_EQ(m.ne, m.sp);
    EXPECT_EQ(m.oe, m.sp);
    EXPECT_GT(m.sp, 0.0);
    EXPECT_EQ(m.success, m.sp < 3.0);
    EXPECT_EQ(m.spl, m.success ? 1.0 : 0.0);
    EXPECT_EQ(m.sdtw, success_weighted_ndtw(m.ndtw, m.ne, 3.0));
    success += m.success ? 1 : 0;
    error += m.ne;
  }
  const double n = static_cast<double>(out.episodes.size());
  EXPECT_DOUBLE_EQ(out.summary.success_rate, success / n);
  EXPECT_DOUBLE_EQ(out.summary.nav_error, error / n);
  EXPECT_DOUBLE_EQ(out.summary.length, 0.0);
}

TEST(EvaluatorSynthetic, MpRulesNeedThreeIdsPerPathAndEnvDropTheEpisodesOwn) {
  const auto& episodes = world().val_seen.episodes();
  const Evaluator mp(world().scans, episodes, {.variant = Variant::mp});
  const Evaluator ed(world().scans, episodes, {.variant = Variant::envdrop});
  EXPECT_EQ(mp.expected_ids().size(), 3 * world().val_seen.paths().size());
  EXPECT_EQ(ed.expected_ids().size(), episodes.size());
  std::vector<EpisodeResult> results;
  for (const auto& ep : episodes) results.push_back({ep.instr_id, {{ep.start(), 0.0, 0.0}}});
  results.pop_back();
  const std::string message = avln::test::error_of<Error>([&] { ed.evaluate(results, "r.json"); });
  EXPECT_EQ(message.rfind("r.json: instr_id " + episodes.back().instr_id + ": missing 1 of", 0), 0u)
      << message;
  EXPECT_NE(message.find("(envdrop rules)"), std::string::npos) << message;
}

TEST(EvaluatorSynthetic, VariantNamesFollowTheEnumConvention) {
  EXPECT_EQ(parse_variant("envdrop"), Variant::envdrop);
  EXPECT_EQ(avln::enum_name(Variant::mp), "mp");
  EXPECT_EQ(avln::test::error_of<Error>([] { (void)parse_variant("r4r"); }),
            "variant 'r4r': unknown variant (expected one of: mp, envdrop)");
}

}  // namespace
