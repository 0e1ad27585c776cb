// Baseline agents on val_seen: the shortest agent reproduces the official trajectories exactly, the
// stop agent its single snapped pose, the random agent obeys MP's rule and is deterministic per seed.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <avln/evaluation/evaluator.hpp>
#include <avln/graph/discrete_motion.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/seeded_random.hpp>
#include <avln/planners/baseline_agents.hpp>
#include <avln/planners/error.hpp>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "../graph/motion_synthetic.hpp"
#include "r2r_fixture.hpp"
#include "synthetic_scans.hpp"
#include "test_data.hpp"

namespace {

using avln::graph::EpisodeResult;
using avln::planners::BaselineKind;
using avln::planners::run_baseline;

const std::vector<avln::graph::Episode>& val_seen() {
  static const auto episodes =
      avln::test::read_r2r_episodes(avln::test::data_dir() / "R2R/R2R_val_seen.json");
  return episodes;
}

std::map<std::string, avln::graph::Trajectory> reference(const std::string& agent) {
  std::map<std::string, avln::graph::Trajectory> out;
  for (auto& r :
       avln::test::read_results(avln::test::data_dir() / "reference/val_seen" / (agent + "_agent.json.gz")))
    out.emplace(r.instr_id, std::move(r.trajectory));
  return out;
}

void expect_matches_reference(const std::vector<EpisodeResult>& results, const std::string& agent) {
  const auto want = reference(agent);
  ASSERT_EQ(results.size(), 1021u);
  ASSERT_EQ(want.size(), 1021u);
  std::size_t entries = 0, mismatched = 0;
  for (const EpisodeResult& r : results) {
    const auto it = want.find(r.instr_id);
    ASSERT_NE(it, want.end()) << r.instr_id;
    const auto& w = it->second;
    ASSERT_EQ(r.trajectory.size(), w.size()) << r.instr_id;
    for (std::size_t i = 0; i < w.size(); ++i) {
      const bool same = r.trajectory[i].viewpoint == w[i].viewpoint &&
                        std::abs(r.trajectory[i].heading - w[i].heading) <= 1e-9 &&
                        std::abs(r.trajectory[i].elevation - w[i].elevation) <= 1e-9;
      mismatched += same ? 0 : 1;
      EXPECT_TRUE(same) << r.instr_id << " entry " << i;
    }
    entries += w.size();
  }
  EXPECT_EQ(mismatched, 0u);
  EXPECT_GT(entries, results.size() - 1);
}

TEST(BaselineAgents, ShortestAgentReproducesReference) {
  AVLN_REQUIRE_DATA();
  const auto results = run_baseline(BaselineKind::shortest, avln::test::real_scans(), val_seen(), 0);
  expect_matches_reference(results, "shortest");
  for (std::size_t i = 0; i < results.size(); ++i) EXPECT_EQ(results[i].instr_id, val_seen()[i].instr_id);
}

TEST(BaselineAgents, StopAgentReproducesReference) {
  AVLN_REQUIRE_DATA();
  const auto results = run_baseline(BaselineKind::stop, avln::test::real_scans(), val_seen(), 0);
  expect_matches_reference(results, "stop");
  for (const auto& r : results) {
    ASSERT_EQ(r.trajectory.size(), 1u);
    EXPECT_EQ(r.trajectory[0].elevation, 0.0);
    EXPECT_EQ(std::fmod(r.trajectory[0].heading / avln::graph::kHeadingStep, 1.0), 0.0);
  }
}

// MP RandomAgent's rule: each step is a +30 deg turn in place, or a move (heading and elevation
// unchanged) to navigable index 1 of the previous pose; at most 5 moves and 30 steps.
void expect_random_rule(const avln::graph::ScanSet& scans, const avln::graph::Episode& ep,
                        const avln::graph::Trajectory& t) {
  const auto& scan = scans.scan(ep.scan);
  const avln::graph::DiscreteMotion sim(scan);
  ASSERT_GE(t.size(), 1u);
  ASSERT_LE(t.size(), 31u) << ep.instr_id;
  EXPECT_EQ(t[0].viewpoint, ep.start());
  EXPECT_EQ(t[0].elevation, 0.0);
  int moves = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const auto prev = sim.new_episode(scan.index(t[i - 1].viewpoint), t[i - 1].heading, t[i - 1].elevation);
    EXPECT_EQ(t[i].elevation, 0.0);
    if (t[i].viewpoint == t[i - 1].viewpoint) {
      const double turned = std::remainder(t[i].heading - t[i - 1].heading, 2 * std::numbers::pi);
      EXPECT_NEAR(turned, std::numbers::pi / 6, 1e-9) << ep.instr_id << " entry " << i;
    } else {
      ++moves;
      EXPECT_EQ(t[i].heading, t[i - 1].heading) << ep.instr_id << " entry " << i;
      const auto nav = sim.navigable(prev);
      ASSERT_GT(nav.size(), 1u);
      EXPECT_EQ(scan.viewpoint_id(nav[1].viewpoint), t[i].viewpoint) << ep.instr_id << " entry " << i;
    }
  }
  EXPECT_LE(moves, 5) << ep.instr_id;
  if (moves < 5) {
    EXPECT_EQ(t.size(), 31u) << ep.instr_id;  // only the 30-step limit ends it early
  }
}

TEST(BaselineAgents, RandomAgentFollowsRule) {
  AVLN_REQUIRE_DATA();
  const auto& scans = avln::test::real_scans();
  const auto results = run_baseline(BaselineKind::random, scans, val_seen(), 2020);
  ASSERT_EQ(results.size(), val_seen().size());
  std::set<std::size_t> lengths;
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_EQ(results[i].instr_id, val_seen()[i].instr_id);
    expect_random_rule(scans, val_seen()[i], results[i].trajectory);
    lengths.insert(results[i].trajectory.size());
  }
  EXPECT_GE(lengths.size(), 10u);  // the initial counter varies
}

TEST(BaselineAgents, ReferenceRandomTrajectoriesObeyTheSameRule) {
  AVLN_REQUIRE_DATA();
  const auto want = reference("random");
  for (const auto& ep : val_seen()) expect_random_rule(avln::test::real_scans(), ep, want.at(ep.instr_id));
}

TEST(BaselineAgents, RandomAgentIsDeterministicPerSeed) {
  AVLN_REQUIRE_DATA();
  const auto& scans = avln::test::real_scans();
  const std::vector<avln::graph::Episode> some(val_seen().begin(), val_seen().begin() + 100);
  const auto a = run_baseline(BaselineKind::random, scans, some, 7);
  const auto b = run_baseline(BaselineKind::random, scans, some, 7);
  const auto c = run_baseline(BaselineKind::random, scans, some, 8);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].trajectory, b[i].trajectory);
    differ += a[i].trajectory != c[i].trajectory ? 1 : 0;
  }
  EXPECT_GT(differ, 50u);
}

TEST(BaselineAgents, RandomAgentOnAPartAfterSkippingIsTheWholeRunsPart) {
  AVLN_REQUIRE_DATA();
  const auto& scans = avln::test::real_scans();
  const std::vector<avln::graph::Episode> some(val_seen().begin(), val_seen().begin() + 100);
  const std::vector<avln::graph::Episode> tail(some.begin() + 37, some.end());
  const auto whole = run_baseline(BaselineKind::random, scans, some, 7);
  const auto part = run_baseline(BaselineKind::random, scans, tail, 7, 37);
  ASSERT_EQ(part.size(), tail.size());
  for (std::size_t i = 0; i < part.size(); ++i) {
    EXPECT_EQ(part[i].instr_id, whole[37 + i].instr_id);
    EXPECT_EQ(part[i].trajectory, whole[37 + i].trajectory) << i;
  }
  // Without the skip the part's draws start over.
  const auto fresh = run_baseline(BaselineKind::random, scans, tail, 7);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < part.size(); ++i) differ += fresh[i].trajectory != part[i].trajectory ? 1 : 0;
  EXPECT_GT(differ, 20u);
}

TEST(BaselineAgents, RandomAgentTurnsWhenNothingIsNavigable) {
  // Viewpoint 0's only neighbour is straight behind the start heading until the agent has turned.
  const auto scan = avln::test::synthetic_scan({{0, 0, 0}, {0, -1, 0}}, {{0, 1}});
  const avln::graph::DiscreteMotion sim(scan);
  avln::planners::RandomAgent agent(3);
  for (int run = 0; run < 20; ++run) {
    const auto t = agent.run(sim, 0, 0.0);
    ASSERT_GE(t.size(), 2u);
    for (std::size_t i = 1; i < t.size(); ++i) {
      if (t[i].viewpoint != t[i - 1].viewpoint) {
        EXPECT_EQ(t[i].heading, t[i - 1].heading);
      }
    }
  }
}

TEST(SeededRandom, UniformIntCoversRangeDeterministically) {
  std::mt19937_64 a(42), b(42);
  std::vector<int> counts(12, 0);
  for (int i = 0; i < 12000; ++i) {
    const int x = avln::graph::uniform_int(a, -11, 0);
    ASSERT_EQ(x, avln::graph::uniform_int(b, -11, 0));
    ASSERT_GE(x, -11);
    ASSERT_LE(x, 0);
    ++counts[static_cast<std::size_t>(x + 11)];
  }
  for (int c : counts) EXPECT_NEAR(c, 1000, 150);
  std::mt19937_64 c(1);
  EXPECT_EQ(avln::graph::uniform_below(c, 1), 0u);
  EXPECT_THROW(avln::graph::uniform_int(c, 1, 0), avln::graph::Error);
}

RC_GTEST_PROP(SeededRandom, UniformBelowStaysInRange, (std::uint64_t seed, std::uint64_t n)) {
  RC_PRE(n > 0);
  std::mt19937_64 rng(seed);
  RC_ASSERT(avln::graph::uniform_below(rng, n) < n);
}

avln::graph::ScanSet tiny_scans() {
  std::vector<avln::graph::Scan> scans;
  scans.push_back(avln::test::synthetic_scan({{0, 0, 0}, {0, 1, 0}, {5, 5, 0}, {6, 5, 0}}, {{0, 1}, {2, 3}}));
  return avln::graph::ScanSet::from_scans(std::move(scans), 1);
}

avln::graph::Episode episode(std::vector<std::string> path, std::string scan = "synthetic") {
  avln::graph::Episode ep;
  ep.instr_id = "9_0";
  ep.scan = std::move(scan);
  ep.path = std::move(path);
  return ep;
}

TEST(BaselineErrors, UnknownViewpoint) {
  try {
    run_baseline(BaselineKind::stop, tiny_scans(), {episode({"nope"})}, 0);
    FAIL() << "no error";
  } catch (const avln::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: viewpoint nope: unknown viewpoint");
  }
}

TEST(BaselineErrors, UnknownScan) {
  try {
    run_baseline(BaselineKind::stop, tiny_scans(), {episode({"vp0"}, "XYZ")}, 0);
    FAIL() << "no error";
  } catch (const avln::Error& e) {
    EXPECT_NE(std::string(e.what()).find("scan XYZ"), std::string::npos) << e.what();
  }
}

TEST(BaselineErrors, ShortestAgentNeedsGoal) {
  try {
    run_baseline(BaselineKind::shortest, tiny_scans(), {episode({"vp0"})}, 0);
    FAIL() << "no error";
  } catch (const avln::planners::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: episode 9_0: no goal for the shortest agent");
  }
}

TEST(BaselineErrors, UnreachableGoal) {
  try {
    run_baseline(BaselineKind::shortest, tiny_scans(), {episode({"vp0", "vp3"})}, 0);
    FAIL() << "no error";
  } catch (const avln::planners::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: viewpoint vp0 -> vp3: goal unreachable");
  }
}

TEST(BaselineErrors, NanHeading) {
  auto ep = episode({"vp0", "vp1"});
  ep.heading = std::nan("");
  try {
    run_baseline(BaselineKind::random, tiny_scans(), {ep}, 0);
    FAIL() << "no error";
  } catch (const avln::graph::Error& e) {
    EXPECT_STREQ(e.what(), "synthetic: viewpoint vp0 heading: not a finite angle (nan)");
  }
}

TEST(BaselineErrors, UnknownKind) {
  EXPECT_EQ(avln::planners::parse_baseline_kind("random"), BaselineKind::random);
  EXPECT_EQ(avln::enum_name(BaselineKind::shortest), "shortest");
  try {
    avln::planners::parse_baseline_kind("greedy");
    FAIL() << "no error";
  } catch (const avln::planners::Error& e) {
    EXPECT_STREQ(e.what(), "agent 'greedy': unknown baseline (expected one of: stop, shortest, random)");
  }
}

// ---- The agents on a synthetic world generated in the test (no real data needed).

const avln::graph::ScanSet& synthetic() { return avln::test::synthetic_scans().scans; }
const std::vector<avln::graph::Episode>& synthetic_val_seen() {
  return avln::test::synthetic_scans().val_seen.episodes();
}

TEST(BaselineAgentsSynthetic, ShortestAgentReachesTheGoalWithTlEqualToTheShortestDistance) {
  const auto& episodes = synthetic_val_seen();
  ASSERT_GE(episodes.size(), 20u);
  const auto results = run_baseline(BaselineKind::shortest, synthetic(), episodes, 0);
  ASSERT_EQ(results.size(), episodes.size());
  const avln::evaluation::Evaluator evaluator(synthetic(), episodes,
                                              {.variant = avln::evaluation::Variant::envdrop});
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& ep = episodes[i];
    const auto& scan = synthetic().scan(ep.scan);
    const auto& t = results[i].trajectory;
    EXPECT_EQ(results[i].instr_id, ep.instr_id);
    EXPECT_EQ(t.back().viewpoint, ep.goal()) << ep.instr_id;
    std::vector<avln::graph::VertexId> walk;
    for (const auto& e : t) walk.push_back(scan.index(e.viewpoint));
    walk = avln::graph::without_consecutive_repeats(walk);
    EXPECT_EQ(walk, synthetic().paths(ep.scan).path(walk.front(), walk.back())) << ep.instr_id;
    const auto m = evaluator.score(ep.instr_id, t);
    EXPECT_TRUE(m.success) << ep.instr_id;
    EXPECT_EQ(m.ne, 0.0) << ep.instr_id;
    EXPECT_NEAR(m.tl, m.sp, 1e-9) << ep.instr_id;
    EXPECT_DOUBLE_EQ(m.tl, avln::graph::geodesic_length(synthetic().paths(ep.scan), walk));
    EXPECT_NEAR(m.spl, 1.0, 1e-9) << ep.instr_id;
  }
}

TEST(BaselineAgentsSynthetic, StopAgentRecordsTheSnappedStartPoseOnly) {
  const auto results = run_baseline(BaselineKind::stop, synthetic(), synthetic_val_seen(), 0);
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& t = results[i].trajectory;
    ASSERT_EQ(t.size(), 1u);
    EXPECT_EQ(t[0].viewpoint, synthetic_val_seen()[i].start());
    EXPECT_EQ(t[0].elevation, 0.0);
    EXPECT_NEAR(t[0].heading,
                avln::graph::heading_step(synthetic_val_seen()[i].heading) * avln::graph::kHeadingStep,
                1e-12);
  }
}

TEST(BaselineAgentsSynthetic, RandomAgentFollowsRuleAndIsDeterministicPerSeed) {
  auto episodes = avln::test::synthetic_scans().train.episodes();
  const auto a = run_baseline(BaselineKind::random, synthetic(), episodes, 7);
  const auto b = run_baseline(BaselineKind::random, synthetic(), episodes, 7);
  const auto c = run_baseline(BaselineKind::random, synthetic(), episodes, 8);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    expect_random_rule(synthetic(), episodes[i], a[i].trajectory);
    EXPECT_EQ(a[i].trajectory, b[i].trajectory);
    differ += a[i].trajectory != c[i].trajectory ? 1 : 0;
  }
  EXPECT_GT(differ, a.size() / 2);
}

TEST(BaselineErrors, KindNamesFollowTheEnumConvention) {
  EXPECT_EQ(avln::enum_choices<BaselineKind>(), "stop, shortest, random");
  for (BaselineKind kind : {BaselineKind::stop, BaselineKind::shortest, BaselineKind::random})
    EXPECT_EQ(avln::planners::parse_baseline_kind(avln::enum_name(kind)), kind);
}

}  // namespace
