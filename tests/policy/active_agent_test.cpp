// The active agent: its scorer is the follower's decoder step; where() over K + 1 with STOP at 0; the
// knowledge update changes only the explored directions and is forgotten at the next step; fork and
// reorder; save/load; checkpoint kinds; bad exploration sequences. Hand-built steps on the synthetic
// world, evaluation mode.
#include <gtest/gtest.h>

#include <avln/graph/io.hpp>
#include <avln/planners/active_navigator.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/planners/teacher.hpp>
#include <avln/policy/active_agent.hpp>
#include <avln/policy/error.hpp>
#include <map>

#include "policy_fixture.hpp"

namespace avln::policy {
namespace {

using planners::DirectionEnd;
using planners::DirectionQuery;
using planners::ExplorationQuery;
using planners::Logits;
using planners::StepObservation;

constexpr ExplorerConfig kExplorer{.knowledge = 12};

// One episode's body in the world, moved by hand.
struct Body {
  const graph::Episode* episode;
  const graph::Scan* scan;
  graph::DiscreteMotion motion;
  graph::SimState state;
  std::vector<graph::Candidate> candidates;
};

Body body(const test::PolicyData& w, const graph::Episode& e) {
  const auto& scan = w.scans.scan(e.scan);
  graph::DiscreteMotion motion(scan);
  const auto state = motion.new_episode(*scan.find(e.start()), e.heading, 0.0);
  return {&e, &scan, motion, state, {}};
}

// What the body observes now (features filled), as `slot`.
StepObservation observe(const test::PolicyData& w, Body& b, std::size_t slot) {
  b.candidates = graph::panorama_candidates(*b.scan, b.state.viewpoint, b.state.view_index);
  StepObservation obs;
  obs.slot = slot;
  obs.episode = b.episode;
  obs.scan = b.scan;
  obs.viewpoint = b.state.viewpoint;
  obs.heading = b.state.heading;
  obs.elevation = b.state.elevation;
  obs.view_index = b.state.view_index;
  obs.candidates = &b.candidates;
  const auto& paths = w.scans.paths(b.scan->name());
  const auto goal = *b.scan->find(b.episode->goal());
  obs.teacher_action = static_cast<int>(
      planners::Teacher(*b.scan, paths).candidate_index(b.candidates, b.state.viewpoint, goal));
  obs.distance_to_goal = paths.distance(b.state.viewpoint, goal);
  w.features().fill(obs);
  return obs;
}

Body moved(const Body& b, int k) {
  Body next = b;
  graph::Trajectory ignored;
  next.state = planners::move_to_candidate(next.motion, next.state, b.candidates[static_cast<std::size_t>(k)],
                                           ignored);
  next.candidates.clear();
  return next;
}

ActiveAgent make_agent(const test::PolicyData& w, std::uint64_t follower_seed = 3, std::uint64_t seed = 1) {
  return ActiveAgent(test::small_follower(w, follower_seed), kExplorer, seed);
}

// The batch's first navigation step: begin, score; returns the logits.
std::vector<Logits> first_step(ActiveAgent& agent, std::span<const graph::Episode> batch,
                               const std::vector<StepObservation>& observations) {
  agent.begin(batch);
  agent.begin_exploration(batch);
  std::vector<Logits> logits;
  agent.score(observations, logits);
  return logits;
}

// Where-queries for the observations (nothing explored yet).
struct Where {
  std::vector<std::vector<bool>> explored;
  std::vector<DirectionQuery> queries;
  Where(const std::vector<StepObservation>& observations, const std::vector<Logits>& logits) {
    for (const auto& o : observations) explored.emplace_back(o.candidates->size(), false);
    for (std::size_t j = 0; j < observations.size(); ++j)
      queries.push_back({&observations[j], &logits[j], &explored[j], 0, 0, observations[j].teacher_action});
  }
};

class ActiveAgentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    batch = test::episodes(w.train, 3, 1);
    for (const auto& e : batch) bodies.push_back(body(w, e));
    for (std::size_t i = 0; i < bodies.size(); ++i) observations.push_back(observe(w, bodies[i], i));
  }
  // Explores direction k of slot i for the given steps (each a candidate index at the exploration
  // viewpoint before it), the last one marked last; returns the explore() logits of each step.
  std::vector<Logits> explore_path(ActiveAgent& agent, std::size_t i, int k, const std::vector<int>& then) {
    std::vector<Logits> out;
    Body at = moved(bodies[i], k);
    for (std::size_t s = 0; s <= then.size(); ++s) {
      ExplorationQuery q{observe(w, at, i), k, static_cast<int>(s) + 1, s == then.size(), true};
      std::vector<Logits> logits;
      agent.explore(std::span(&q, 1), logits);
      out.push_back(logits.at(0));
      if (s < then.size()) at = moved(at, then[s]);
      kept.push_back(at);  // keeps candidates alive for the observation pointers
    }
    return out;
  }
  const test::PolicyData& w = test::policy_world();
  std::vector<graph::Episode> batch;
  std::vector<Body> bodies;
  std::vector<Body> kept;
  std::vector<StepObservation> observations;
};

TEST_F(ActiveAgentTest, ScoreIsTheFollowersDecoderStep) {
  auto follower = test::small_follower(w, 3);
  const auto dir = test::temp_dir("active_score");
  follower.save(dir / "follower.pt");
  auto agent = ActiveAgent::from_follower(dir / "follower.pt", test::encoder(w), kExplorer, 1);
  const auto episodes = test::episodes(w.train, 6);
  struct Keep : planners::NavigatorVisitor {
    std::vector<Logits> all;
    void on_step(int, std::span<const StepObservation>, std::span<const Logits> l,
                 std::span<const int>) override {
      all.insert(all.end(), l.begin(), l.end());
    }
  } a, b;
  planners::Navigator(w.scans, follower, {.choice = planners::Choice::teacher, .max_steps = 5}, &w.features())
      .run(episodes, &a);
  planners::Navigator(w.scans, agent, {.choice = planners::Choice::teacher, .max_steps = 5}, &w.features())
      .run(episodes, &b);
  ASSERT_EQ(a.all.size(), b.all.size());
  ASSERT_GT(a.all.size(), 12u);
  for (std::size_t i = 0; i < a.all.size(); ++i) {
    ASSERT_EQ(a.all[i].size(), b.all[i].size());
    EXPECT_LE((a.all[i] - b.all[i]).cwiseAbs().maxCoeff(), 1e-6f) << "row " << i;
  }
}

TEST_F(ActiveAgentTest, WhereGivesOneLogitPerDirectionAndStopAtZeroMaskingNothing) {
  auto agent = make_agent(w);
  const auto nav = first_step(agent, batch, observations);
  Where where(observations, nav);
  where.explored[0][0] = true;  // the navigator masks explored directions, not the agent
  std::vector<Logits> logits;
  agent.where(where.queries, logits);
  ASSERT_EQ(logits.size(), batch.size());
  for (std::size_t j = 0; j < logits.size(); ++j) {
    ASSERT_EQ(logits[j].size(), observations[j].stop_action() + 1);
    EXPECT_TRUE(logits[j].allFinite());
    EXPECT_EQ(logits[j][logits[j].size() - 1], 0.0f);
    EXPECT_GT(logits[j].head(logits[j].size() - 1).cwiseAbs().maxCoeff(), 0.0f);
  }
  // Alone in its batch, a slot gets the same logits.
  std::vector<Logits> alone;
  agent.where(std::span(where.queries).subspan(1, 1), alone);
  EXPECT_LE((alone[0] - logits[1]).cwiseAbs().maxCoeff(), 1e-6f);
}

TEST_F(ActiveAgentTest, FoldChangesOnlyTheExploredDirectionsAndIsForgottenAtTheNextStep) {
  auto agent = make_agent(w);
  const auto before = first_step(agent, batch, observations);
  Where where(observations, before);
  std::vector<Logits> where_before;
  agent.where(where.queries, where_before);
  // Slot 0 explores direction 0 for two steps, slot 2 its last direction for one.
  const int k2 = observations[2].stop_action() - 1;
  const auto steps0 = explore_path(agent, 0, 0, {0});
  const auto steps2 = explore_path(agent, 2, k2, {});
  ASSERT_EQ(steps0.size(), 2u);
  for (const auto& l : steps0) EXPECT_EQ(l[l.size() - 1], 0.0f);
  auto after0 = before[0], after2 = before[2];
  const std::vector<DirectionEnd> ends{{0, 0, 2}, {2, k2, 1}};
  std::vector<Logits*> targets{&after0, &after2};
  agent.fold(ends, targets);
  EXPECT_NE(after0[0], before[0][0]);
  EXPECT_NE(after2[k2], before[2][k2]);
  for (Eigen::Index k = 1; k < after0.size(); ++k) EXPECT_EQ(after0[k], before[0][k]) << "slot 0 logit " << k;
  for (Eigen::Index k = 0; k < after2.size(); ++k)
    if (k != k2) {
      EXPECT_EQ(after2[k], before[2][k]) << "slot 2 logit " << k;
    }
  // The next where() sees the knowledge in the explored rows only (the attention mixes all rows).
  std::vector<Logits> where_after;
  where.explored[0][0] = where.explored[2][static_cast<std::size_t>(k2)] = true;
  agent.where(where.queries, where_after);
  EXPECT_EQ(where_after[1], where_before[1]);  // slot 1 explored nothing
  EXPECT_NE(where_after[0][0], where_before[0][0]);
  EXPECT_EQ(where_after[0][where_after[0].size() - 1], 0.0f);
  // Folding direction 0 of slot 0 again is refused.
  explore_path(agent, 1, 0, {});
  const std::vector<DirectionEnd> again{{0, 0, 1}};
  EXPECT_NE(
      test::error_of<Error>([&] { agent.fold(again, std::span(targets).first(1)); }).find("slot 0: fold()"),
      std::string::npos);
  // Next step: the same logits as the follower's (the knowledge does not enter its state).
  auto follower = test::small_follower(w, 3);
  follower.begin(batch);
  std::vector<Logits> ignored, expected, got;
  follower.score(observations, ignored);
  std::vector<Body> next;
  for (std::size_t i = 0; i < bodies.size(); ++i)
    next.push_back(moved(bodies[i], observations[i].teacher_action));
  std::vector<StepObservation> second;
  for (std::size_t i = 0; i < next.size(); ++i) second.push_back(observe(w, next[i], i));
  follower.score(second, expected);
  agent.score(second, got);
  for (std::size_t j = 0; j < got.size(); ++j) EXPECT_EQ(got[j], expected[j]) << "slot " << j;
}

TEST_F(ActiveAgentTest, DrivenByTheActiveNavigatorItFoldsOnlyTheExploredDirections) {
  // The whole loop: learned gate, sampled so that directions get explored, every fold checked.
  struct Check : planners::ActiveNavigatorVisitor {
    std::size_t folds = 0, where_calls = 0;
    void on_where(std::span<const DirectionQuery> q, std::span<const Logits> l,
                  std::span<const int>) override {
      ++where_calls;
      for (std::size_t j = 0; j < q.size(); ++j) EXPECT_EQ(l[j][l[j].size() - 1], 0.0f);
    }
    void on_fold(std::span<const DirectionEnd> ends, std::span<const Logits> before,
                 std::span<const Logits> after) override {
      for (std::size_t j = 0; j < ends.size(); ++j, ++folds)
        for (Eigen::Index k = 0; k < before[j].size(); ++k)
          if (k != ends[j].direction) {
            EXPECT_EQ(after[j][k], before[j][k]) << "logit " << k;
          }
    }
  } check;
  auto agent = make_agent(w);
  planners::ActiveOptions options;
  options.navigation = {.choice = planners::Choice::sample, .max_steps = 6, .seed = 2};
  options.exploration_choice = planners::Choice::sample;
  options.exploration_seed = 5;
  options.max_exploration_steps = 2;
  planners::ActiveNavigator nav(w.scans, agent, agent, options, &w.features());
  const auto runs = nav.run(test::episodes(w.train, 8), &check);
  EXPECT_EQ(runs.size(), 8u);
  EXPECT_GT(check.where_calls, 0u);
  EXPECT_GT(check.folds, 3u);
}

TEST_F(ActiveAgentTest, ExplorationOutOfSequenceIsAnError) {
  auto agent = make_agent(w);
  first_step(agent, batch, observations);
  Body at = moved(bodies[0], 0);
  ExplorationQuery q{observe(w, at, 0), 0, 2, false, true};
  std::vector<Logits> logits;
  EXPECT_EQ(test::error_of<Error>([&] { agent.explore(std::span(&q, 1), logits); }),
            "slot 0: exploration step 2 of direction 0 out of sequence (step 0 of direction -1 came last)");
  q.step = 1;
  q.direction = observations[0].stop_action();
  EXPECT_NE(test::error_of<Error>([&] {
              agent.explore(std::span(&q, 1), logits);
            }).find("slot 0: direction " + std::to_string(q.direction) + " is not one of its"),
            std::string::npos);
  q.observation.slot = 7;
  EXPECT_EQ(test::error_of<Error>([&] { agent.explore(std::span(&q, 1), logits); }),
            "slot 7: not scored in this batch (3 slots)");
}

TEST_F(ActiveAgentTest, ForkedSlotsExploreAsFreshRuns) {
  // Explores direction 0 of slot 1 for two steps and folds it; the explore() and folded logits.
  auto explore_and_fold = [&](ActiveAgent& agent, const Logits& navigation) {
    auto out = explore_path(agent, 1, 0, {0});
    auto folded = navigation;
    const std::vector<DirectionEnd> ends{{1, 0, 2}};
    std::vector<Logits*> targets{&folded};
    agent.fold(ends, targets);
    out.push_back(folded);
    return out;
  };
  auto fresh = make_agent(w);
  const auto nav = first_step(fresh, batch, observations);
  Where original(observations, nav);
  std::vector<Logits> expected;
  fresh.where(original.queries, expected);
  const auto expected_steps = explore_and_fold(fresh, nav[1]);

  auto agent = make_agent(w);
  first_step(agent, batch, observations);
  const std::vector<std::size_t> parents{1, 1, 0};  // new slots 0 and 1: old 1; new slot 2: old 0
  agent.reorder(parents);
  std::vector<StepObservation> forked{observations[1], observations[1], observations[0]};
  for (std::size_t i = 0; i < forked.size(); ++i) forked[i].slot = i;
  const std::vector<Logits> forked_nav{nav[1], nav[1], nav[0]};
  Where where(forked, forked_nav);
  std::vector<Logits> logits;
  agent.where(where.queries, logits);
  EXPECT_EQ(logits[0], logits[1]);
  EXPECT_LE((logits[0] - expected[1]).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_LE((logits[2] - expected[0]).cwiseAbs().maxCoeff(), 1e-6f);
  const auto steps = explore_and_fold(agent, nav[1]);
  ASSERT_EQ(steps.size(), expected_steps.size());
  for (std::size_t s = 0; s < steps.size(); ++s)
    EXPECT_LE((steps[s] - expected_steps[s]).cwiseAbs().maxCoeff(), 1e-6f) << "step " << s;
  // Slot 0, forked from the same parent, still has nothing explored.
  std::vector<Logits> again;
  agent.where(std::span(where.queries).first(1), again);
  EXPECT_EQ(again[0], logits[0]);
  EXPECT_EQ(test::error_of<planners::Error>([&] {
              const std::vector<std::size_t> bad{3};
              agent.reorder(bad);
            }),
            "scorer: parent 3: not one of the 3 current slots");
}

TEST_F(ActiveAgentTest, SaveThenLoadGivesIdenticalLogits) {
  auto agent = make_agent(w);
  const auto dir = test::temp_dir("active_save");
  agent.save(dir / "active.pt");
  auto loaded = ActiveAgent::load(dir / "active.pt", test::encoder(w));
  EXPECT_EQ(loaded.explorer_config(), agent.explorer_config());
  EXPECT_EQ(loaded.follower_config(), agent.follower_config());
  EXPECT_EQ(loaded.parameter_count(), agent.parameter_count());
  std::vector<std::vector<Logits>> runs;
  for (auto* a : {&agent, &loaded}) {
    auto nav = first_step(*a, batch, observations);
    Where where(observations, nav);
    std::vector<Logits> logits;
    a->where(where.queries, logits);
    const auto steps = explore_path(*a, 0, 1, {0});
    auto folded = nav[0];
    const std::vector<DirectionEnd> ends{{0, 1, 2}};
    std::vector<Logits*> targets{&folded};
    a->fold(ends, targets);
    logits.insert(logits.end(), steps.begin(), steps.end());
    logits.push_back(folded);
    runs.push_back(logits);
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (std::size_t i = 0; i < runs[0].size(); ++i) EXPECT_EQ(runs[0][i], runs[1][i]) << "logits " << i;
}

TEST_F(ActiveAgentTest, TheSeedDecidesTheExplorer) {
  auto a = make_agent(w, 3, 1), b = make_agent(w, 3, 2), c = make_agent(w, 3, 1);
  std::vector<Logits> la, lb, lc;
  for (auto [agent, out] : {std::pair{&a, &la}, std::pair{&b, &lb}, std::pair{&c, &lc}}) {
    const auto nav = first_step(*agent, batch, observations);
    Where where(observations, nav);
    agent->where(where.queries, *out);
  }
  EXPECT_EQ(la[0], lc[0]);
  EXPECT_NE(la[0], lb[0]);
}

TEST_F(ActiveAgentTest, TheReleasedExplorerStartsAsTheFollowersDecoder) {
  ActiveAgent agent(test::small_follower(w, 3), {.kind = ExplorerKind::released, .knowledge = 12}, 1);
  const auto nav = first_step(agent, batch, observations);
  Where where(observations, nav);
  std::vector<Logits> logits;
  agent.where(where.queries, logits);
  for (std::size_t j = 0; j < logits.size(); ++j)
    EXPECT_LE((logits[j] - nav[j]).cwiseAbs().maxCoeff(), 1e-6f) << "slot " << j;
  // A direction explored after where() and one explored without it (a scripted gate) start alike.
  const auto after_where = explore_path(agent, 0, 1, {0});
  auto fresh = ActiveAgent(test::small_follower(w, 3), {.kind = ExplorerKind::released, .knowledge = 12}, 1);
  first_step(fresh, batch, observations);
  const auto without = explore_path(fresh, 0, 1, {0});
  ASSERT_EQ(after_where.size(), without.size());
  for (std::size_t s = 0; s < without.size(); ++s) {
    EXPECT_EQ(after_where[s], without[s]) << "step " << s;
    EXPECT_EQ(without[s][without[s].size() - 1], 0.0f);
  }
  // Its fold changes the explored direction only, and survives save/load.
  auto folded = nav[0];
  const std::vector<DirectionEnd> ends{{0, 1, 2}};
  std::vector<Logits*> targets{&folded};
  agent.fold(ends, targets);
  EXPECT_NE(folded[1], nav[0][1]);
  for (Eigen::Index k = 0; k < folded.size(); ++k) {
    if (k != 1) {
      EXPECT_EQ(folded[k], nav[0][k]) << "logit " << k;
    }
  }
  const auto dir = test::temp_dir("active_released");
  agent.save(dir / "released.pt");
  auto loaded = ActiveAgent::load(dir / "released.pt", test::encoder(w));
  EXPECT_EQ(loaded.explorer_config().kind, ExplorerKind::released);
  first_step(loaded, batch, observations);
  EXPECT_EQ(explore_path(loaded, 0, 1, {0}), without);
}

TEST(ActiveAgentCheckpoint, AFollowerCheckpointIsNotAnActiveOneAndTheReverse) {
  const auto& w = test::policy_world();
  const auto dir = test::temp_dir("active_kinds");
  auto follower = test::small_follower(w);
  follower.save(dir / "follower.pt");
  ActiveAgent(std::move(follower), kExplorer, 1).save(dir / "active.pt");
  EXPECT_EQ(
      test::error_of<Error>([&] { ActiveAgent::load(dir / "follower.pt", {}); }),
      (dir / "follower.pt").string() + ": avln/kind: a follower checkpoint, expected an active checkpoint");
  EXPECT_EQ(
      test::error_of<Error>([&] { Follower::load(dir / "active.pt", {}); }),
      (dir / "active.pt").string() + ": avln/kind: an active checkpoint, expected a follower checkpoint");
  EXPECT_NE(test::error_of<Error>([&] {
              ActiveAgent::from_follower(dir / "active.pt", {}, kExplorer, 1);
            }).find("active.pt: avln/kind"),
            std::string::npos);
}

TEST(ActiveAgentCheckpoint, BadExplorerConfigIsAnError) {
  const auto& w = test::policy_world();
  EXPECT_EQ(test::error_of<Error>([&] { ActiveAgent(test::small_follower(w), {.knowledge = 0}, 1); }),
            "explorer knowledge: must be positive");
  EXPECT_EQ(ExplorerConfig::from_json(kExplorer.to_json(), "x"), kExplorer);
  const ExplorerConfig released{.kind = ExplorerKind::released, .knowledge = 5};
  EXPECT_EQ(ExplorerConfig::from_json(released.to_json(), "x"), released);
  EXPECT_EQ(test::error_of<Error>(
                [] { ExplorerConfig::from_json("{\"kind\": \"mine\", \"knowledge\": 4}", "a.pt"); }),
            "a.pt: explorer config kind: unknown 'mine' (expected paper, released)");
}

}  // namespace
}  // namespace avln::policy
