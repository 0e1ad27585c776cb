// Beam search with exploration at each expansion (an active agent's search), on the five-viewpoint scan
// of the beam-search tests with a scripted listener and a scripted explorer: gate `never` is the plain
// search; explored directions enter the search walk (worked out by hand); folded logits rank the
// children; a state at the step limit is not explored; bad options are errors.
#include <gtest/gtest.h>

#include <avln/graph/io.hpp>
#include <avln/planners/beam_search.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/movers.hpp>
#include <cmath>
#include <set>

#include "beam_two_arms.hpp"
#include "test_data.hpp"

namespace avln::planners {
namespace {

using graph::VertexId;
using namespace two_arms_fixture;

// where(): the unexplored candidate leading to `target` when the agent stands at `at` (any viewpoint
// when `at` is kNoVertex), else STOP. explore(): candidate 0 while `continue_walking`, else STOP.
// fold(): adds `boost` to each folded direction's logit.
struct ScriptedExplorer final : ExplorationPolicy {
  VertexId at = graph::kNoVertex;
  VertexId target = graph::kNoVertex;
  bool continue_walking = false;
  float boost = 0;
  bool features = false;
  int begins = 0, ends = 0, wheres = 0, explores = 0;

  bool needs_features() const override { return features; }
  void begin_exploration(std::span<const graph::Episode>) override { ++begins; }
  void end_exploration() override { ++ends; }
  void where(std::span<const DirectionQuery> queries, std::vector<Logits>& logits) override {
    ++wheres;
    for (const auto& q : queries) {
      const auto& nav = *q.navigation;
      Logits l = Logits::Zero(nav.stop_action() + 1);
      int choice = nav.stop_action();
      for (int k = 0; k < nav.stop_action(); ++k)
        if ((at == graph::kNoVertex || nav.viewpoint == at) && (*nav.candidates)[k].viewpoint == target &&
            !(*q.explored)[k])
          choice = k;
      l[choice] = 5;
      logits.push_back(std::move(l));
    }
  }
  void explore(std::span<const ExplorationQuery> queries, std::vector<Logits>& logits) override {
    ++explores;
    for (const auto& q : queries) {
      const int stop = q.observation.stop_action();
      Logits l = Logits::Zero(stop + 1);
      l[continue_walking && stop > 0 ? 0 : stop] = 1;
      logits.push_back(std::move(l));
    }
  }
  void fold(std::span<const DirectionEnd> folded, std::span<Logits* const> navigation) override {
    for (std::size_t j = 0; j < folded.size(); ++j) (*navigation[j])[folded[j].direction] += boost;
  }
};

const std::vector<graph::Episode>& arms_episodes() {
  static const std::vector<graph::Episode> episodes{arms_episode()};
  return episodes;
}

TEST(ActiveBeamSearch, NeverGateIsThePlainSearch) {
  const auto scans = two_arms();
  auto plain_listener = arms_listener();
  const auto plain = BeamSearch(scans, plain_listener, {}).run(arms_episodes()).at(0);
  auto listener = arms_listener();
  ScriptedExplorer explorer;
  const auto never = BeamSearch(scans, listener, explorer, {.gate = ExplorationGate::never}, {}, nullptr)
                         .run(arms_episodes())
                         .at(0);
  EXPECT_EQ(explorer.begins, 1);
  EXPECT_EQ(explorer.ends, 1);
  EXPECT_EQ(explorer.wheres + explorer.explores, 0);
  EXPECT_EQ(never.explored_directions, 0);
  EXPECT_EQ(never.search_walk, plain.search_walk);
  EXPECT_EQ(never.iterations, plain.iterations);
  ASSERT_EQ(never.candidates.size(), plain.candidates.size());
  for (std::size_t c = 0; c < plain.candidates.size(); ++c) {
    EXPECT_EQ(never.candidates[c].path, plain.candidates[c].path);
    EXPECT_EQ(never.candidates[c].listener_log_probs, plain.candidates[c].listener_log_probs);
  }
}

// Two iterations under the `all` gate with S = 1. At S the directions go best first by the listener:
// A (.6), then C (.3): the walk goes S A, back to S, C. The second pop, (S,A), is expanded at A, reached
// from C through S; there B (.52), then S (.08): A B, back to A, S. The search ends there, at the start.
TEST(ActiveBeamSearch, ExploredDirectionsEnterTheSearchWalk) {
  const auto scans = two_arms();
  auto listener = arms_listener();
  ScriptedExplorer explorer;
  BeamSearch beam(scans, listener, explorer, {.gate = ExplorationGate::all, .max_exploration_steps = 1},
                  {.max_expansions = 2}, nullptr);
  const auto r = beam.run(arms_episodes()).at(0);
  EXPECT_EQ(r.search_walk, (std::vector<VertexId>{S, A, S, C, S, A, B, A, S}));
  EXPECT_EQ(r.explored_directions, 4);
  EXPECT_EQ(r.expansions, 2);
}

// Without knowledge (no boost) the whole search finds the plain search's routes with the same scores;
// only the walk grows, and it stays a walk on the graph from the start back to it, with every
// exploration step in it (S = 2: the explorer walks on through candidate 0).
TEST(ActiveBeamSearch, ExplorationWithoutKnowledgeOnlyLengthensTheWalk) {
  const auto scans = two_arms();
  const auto& scan = scans.scan("arms");
  auto plain_listener = arms_listener();
  const auto plain = BeamSearch(scans, plain_listener, {}).run(arms_episodes()).at(0);
  auto listener = arms_listener();
  ScriptedExplorer explorer;
  explorer.continue_walking = true;
  const auto r = BeamSearch(scans, listener, explorer,
                            {.gate = ExplorationGate::all, .max_exploration_steps = 2}, {}, nullptr)
                     .run(arms_episodes())
                     .at(0);
  ASSERT_EQ(r.candidates.size(), plain.candidates.size());
  for (std::size_t c = 0; c < plain.candidates.size(); ++c) {
    EXPECT_EQ(r.candidates[c].path, plain.candidates[c].path);
    for (std::size_t k = 0; k < plain.candidates[c].listener_log_probs.size(); ++k)
      EXPECT_NEAR(r.candidates[c].listener_log_probs[k], plain.candidates[c].listener_log_probs[k], 1e-6);
  }
  EXPECT_TRUE(is_walk(scan, r.search_walk));
  EXPECT_EQ(r.search_walk.front(), S);
  EXPECT_EQ(r.search_walk.back(), S);
  EXPECT_GT(r.search_walk.size(), plain.search_walk.size());
  EXPECT_GT(r.explored_directions, 0);
  EXPECT_GT(explorer.explores, explorer.wheres == 0 ? 0 : 1);
}

// The learned gate explores C at S only, and the fold adds 10 to its logit: the first route goes
// through C with the log-softmax of the folded logits, then D (.9) and STOP (.9). The walk: S C (the
// exploration), C is then expanded where the agent stands, D, and back through C to S.
TEST(ActiveBeamSearch, FoldedLogitsRankTheChildren) {
  const auto scans = two_arms();
  auto listener = arms_listener();
  ScriptedExplorer explorer;
  explorer.at = S;
  explorer.target = C;
  explorer.boost = 10;
  const auto r =
      BeamSearch(scans, listener, explorer, {.max_exploration_steps = 1}, {.candidates = 1}, nullptr)
          .run(arms_episodes())
          .at(0);
  ASSERT_EQ(r.candidates.size(), 1u);
  const auto& route = r.candidates[0];
  EXPECT_EQ(route.path, (std::vector<VertexId>{S, C, D}));
  const double folded = std::log(0.3) + 10;
  const double z = std::log(0.6 + std::exp(folded) + 0.1);
  ASSERT_EQ(route.listener_log_probs.size(), 3u);
  EXPECT_NEAR(route.listener_log_probs[0], folded - z, 1e-5);
  EXPECT_NEAR(route.listener_log_probs[1], std::log(0.9), 1e-6);
  EXPECT_NEAR(route.listener_log_probs[2], std::log(0.9), 1e-6);
  EXPECT_EQ(r.explored_directions, 1);
  EXPECT_EQ(r.search_walk, (std::vector<VertexId>{S, C, D, C, S}));
}

TEST(ActiveBeamSearch, AStateAtTheStepLimitIsNotExplored) {
  const auto scans = two_arms();
  auto listener = arms_listener();
  ScriptedExplorer explorer;
  const BeamExploration all{.gate = ExplorationGate::all, .max_exploration_steps = 1};
  const auto at_start =
      BeamSearch(scans, listener, explorer, all, {.max_steps = 0}, nullptr).run(arms_episodes()).at(0);
  EXPECT_EQ(explorer.explores, 0);
  EXPECT_EQ(at_start.search_walk, std::vector<VertexId>{S});
  auto again = arms_listener();
  const auto one =
      BeamSearch(scans, again, explorer, all, {.max_steps = 1}, nullptr).run(arms_episodes()).at(0);
  EXPECT_EQ(one.explored_directions, 2);  // A and C from S; A and C, at the limit, are not explored
  EXPECT_EQ(one.expansions, 3);
}

TEST(ActiveBeamSearch, BadOptionsAreErrors) {
  const auto scans = two_arms();
  UniformScorer uniform;
  ScriptedExplorer explorer;
  auto make = [&](BeamExploration exploration, BeamOptions options = {}) {
    BeamSearch(scans, uniform, explorer, std::move(exploration), options, nullptr);
  };
  EXPECT_EQ(test::error_of<Error>([&] { make({.max_exploration_steps = 0}); }),
            "beam exploration: max_exploration_steps 0: must be at least 1");
  EXPECT_EQ(test::error_of<Error>([&] { make({.gate = ExplorationGate::teacher}); }),
            "beam exploration: the teacher needs the goal, which beam search does not use");
  EXPECT_EQ(test::error_of<Error>([&] { make({.choice = Choice::teacher}); }),
            "beam exploration: the teacher needs the goal, which beam search does not use");
  EXPECT_NE(test::error_of<Error>([&] {
              make({.gate = ExplorationGate::entropy, .thresholds = {.values = {1.0}}});
            }).find("entropy thresholds: no threshold for navigation step 1"),
            std::string::npos);
  make({.gate = ExplorationGate::entropy, .thresholds = {.values = {1.0}}}, {.max_steps = 1});  // covered
  LookaheadExplorer lookahead(uniform);
  EXPECT_NE(test::error_of<Error>([&] {
              BeamSearch(scans, uniform, lookahead, {}, {}, nullptr);
            }).find("beam exploration: LookaheadExplorer"),
            std::string::npos);
  explorer.features = true;
  EXPECT_EQ(test::error_of<Error>([&] { make({}); }),
            "beam exploration: the explorer needs features but no observation source was given");
}

}  // namespace
}  // namespace avln::planners
