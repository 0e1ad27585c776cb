// The active agent driven by planners::BeamSearch with exploration at each expansion, on the synthetic
// world: gate `never` is the follower's own search; with the learned gate every state on the exploring
// navigator's greedy route gets the folded logits that navigator computed there (the forked slots carry
// the exploration state too); batches give the results of single episodes; the honest trajectory is a
// walk that the strict evaluator accepts.
#include <gtest/gtest.h>

#include <avln/evaluation/evaluator.hpp>
#include <avln/planners/active_navigator.hpp>
#include <avln/planners/beam_search.hpp>
#include <avln/planners/movers.hpp>
#include <avln/policy/active_agent.hpp>
#include <cmath>

#include "policy_fixture.hpp"

namespace avln::policy {
namespace {

using graph::VertexId;

constexpr planners::BeamOptions kBeam{.candidates = 5, .max_expansions = 40};
constexpr int kExplorationSteps = 2;

ActiveAgent small_agent(const test::PolicyData& w) {
  return ActiveAgent(test::small_follower(w, 5), {.knowledge = 12}, 1);
}

std::vector<planners::BeamResult> active_search(ActiveAgent& agent, const test::PolicyData& w,
                                                std::span<const graph::Episode> batch,
                                                planners::ExplorationGate gate) {
  return planners::BeamSearch(w.scans, agent, agent,
                              {.gate = gate, .max_exploration_steps = kExplorationSteps}, kBeam,
                              &w.features())
      .run(batch);
}

double log_softmax_at(const planners::Logits& logits, int k) {
  double top = -INFINITY, sum = 0;
  for (Eigen::Index i = 0; i < logits.size(); ++i)
    if (std::isfinite(logits[i])) top = std::max(top, double(logits[i]));
  for (Eigen::Index i = 0; i < logits.size(); ++i)
    if (std::isfinite(logits[i])) sum += std::exp(double(logits[i]) - top);
  return double(logits[k]) - top - std::log(sum);
}

// The exploring navigator's folded logits and candidates at each step of each episode.
struct StepRecorder final : planners::ActiveNavigatorVisitor {
  struct Step {
    planners::Logits logits;
    std::vector<VertexId> candidates;
  };
  std::vector<std::vector<Step>> steps;  // per slot
  void on_step(int, std::span<const planners::StepObservation> observations,
               std::span<const planners::Logits> logits, std::span<const int>) override {
    for (std::size_t j = 0; j < observations.size(); ++j) {
      const auto& o = observations[j];
      if (steps.size() <= o.slot) steps.resize(o.slot + 1);
      Step s{logits[j], {}};
      for (const auto& c : *o.candidates) s.candidates.push_back(c.viewpoint);
      steps[o.slot].push_back(std::move(s));
    }
  }
};

TEST(BeamSearchActive, NeverGateIsTheFollowersSearch) {
  const auto& w = test::policy_world();
  const auto batch = test::episodes(w.train, 3, 1);
  auto follower = test::small_follower(w, 5);
  const auto plain = planners::BeamSearch(w.scans, follower, kBeam, &w.features()).run(batch);
  auto agent = small_agent(w);
  const auto never = active_search(agent, w, batch, planners::ExplorationGate::never);
  ASSERT_EQ(never.size(), plain.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(never[i].search_walk, plain[i].search_walk);
    ASSERT_EQ(never[i].candidates.size(), plain[i].candidates.size());
    for (std::size_t c = 0; c < plain[i].candidates.size(); ++c) {
      EXPECT_EQ(never[i].candidates[c].path, plain[i].candidates[c].path);
      EXPECT_NEAR(never[i].candidates[c].score, plain[i].candidates[c].score, 1e-5);
    }
  }
}

TEST(BeamSearchActive, StatesOnTheGreedyRouteScoreAsTheExploringNavigator) {
  const auto& w = test::policy_world();
  const auto batch = test::episodes(w.train, 4, 1);
  auto agent = small_agent(w);
  StepRecorder recorder;
  const auto greedy = planners::ActiveNavigator(w.scans, agent, agent,
                                                {.navigation = {.choice = planners::Choice::argmax},
                                                 .max_exploration_steps = kExplorationSteps},
                                                &w.features())
                          .run(batch, &recorder);
  const auto found = active_search(agent, w, batch, planners::ExplorationGate::learned);
  std::size_t compared = 0;
  int explored = 0;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const auto& route = greedy[i].navigation_path;
    explored += found[i].explored_directions;
    for (const auto& cand : found[i].candidates) {
      // Along the prefix the candidate shares with the greedy route, its action log-probabilities are
      // those of the navigator's folded logits.
      for (std::size_t t = 0; t < cand.path.size() && t < route.size() && cand.path[t] == route[t]; ++t) {
        const auto& step = recorder.steps.at(i).at(t);
        const int action = t + 1 < cand.path.size()
                               ? static_cast<int>(std::find(step.candidates.begin(), step.candidates.end(),
                                                            cand.path[t + 1]) -
                                                  step.candidates.begin())
                               : static_cast<int>(step.candidates.size());
        EXPECT_NEAR(cand.listener_log_probs.at(t), log_softmax_at(step.logits, action), 1e-5)
            << batch[i].instr_id << " step " << t;
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 20u);
  EXPECT_GT(explored, 0);
}

TEST(BeamSearchActive, BatchesGiveSingleEpisodesResultsAndHonestTrajectories) {
  const auto& w = test::policy_world();
  const auto batch = test::episodes(w.train, 4, 1);
  auto agent = small_agent(w);
  const auto all = active_search(agent, w, batch, planners::ExplorationGate::learned);
  const evaluation::Evaluator strict(w.scans, batch, {});
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const auto one = active_search(agent, w, {&batch[i], 1}, planners::ExplorationGate::learned).at(0);
    EXPECT_EQ(one.search_walk, all[i].search_walk);
    EXPECT_EQ(one.explored_directions, all[i].explored_directions);
    ASSERT_EQ(one.candidates.size(), all[i].candidates.size());
    for (std::size_t c = 0; c < one.candidates.size(); ++c) {
      EXPECT_EQ(one.candidates[c].path, all[i].candidates[c].path);
      EXPECT_NEAR(one.candidates[c].score, all[i].candidates[c].score, 1e-4);
    }
    const auto& scan = w.scans.scan(batch[i].scan);
    EXPECT_TRUE(planners::is_walk(scan, all[i].search_walk));
    const auto trajectory = planners::submitted_trajectory(
        all[i], all[i].candidates.empty() ? std::nullopt : std::optional<std::size_t>(0), scan);
    const auto m = strict.score(batch[i].instr_id, trajectory);
    EXPECT_GE(m.tl, graph::geodesic_length(w.scans.paths(batch[i].scan), all[i].search_walk) - 1e-9);
  }
}

}  // namespace
}  // namespace avln::policy
