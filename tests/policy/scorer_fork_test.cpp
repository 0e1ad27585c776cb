// Scorer::reorder: a hypothesis forked from another slot's state and fed the observations of a path
// gives the logits of a fresh run along that path (follower in evaluation mode, to 1e-6; the scripted
// scorers exactly), including forking one slot into several, growing and shrinking the batch, and
// dropping slots.
#include <gtest/gtest.h>

#include <avln/planners/error.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/policy/error.hpp>
#include <map>

#include "policy_fixture.hpp"

namespace avln::policy {
namespace {

// The observations and logits of one navigator run, per slot and step (candidates copied out).
struct Recorded {
  struct Step {
    planners::StepObservation observation;
    std::shared_ptr<std::vector<graph::Candidate>> candidates;
    planners::Logits logits;
  };
  std::map<std::size_t, std::vector<Step>> steps;
};

struct Recorder : planners::NavigatorVisitor {
  Recorded recorded;
  void on_step(int, std::span<const planners::StepObservation> obs, std::span<const planners::Logits> logits,
               std::span<const int>) override {
    for (std::size_t j = 0; j < obs.size(); ++j) {
      auto step = Recorded::Step{obs[j], std::make_shared<std::vector<graph::Candidate>>(*obs[j].candidates),
                                 logits[j]};
      step.observation.candidates = step.candidates.get();
      recorded.steps[obs[j].slot].push_back(std::move(step));
    }
  }
};

Recorded record(planners::Scorer& scorer, const test::PolicyData& d, std::span<const graph::Episode> batch,
                planners::Choice choice, std::uint64_t seed) {
  planners::Navigator nav(d.scans, scorer, {.choice = choice, .max_steps = 6, .seed = seed}, &d.features());
  Recorder r;
  nav.run(batch, &r);
  return r.recorded;
}

// A hypothesis: which recorded run and batch slot it follows.
struct Follow {
  const Recorded* run;
  std::size_t slot;
};

// Feeds step `t` of each hypothesis that is still running to the scorer (slot i = hypotheses[i]) and
// compares with the recorded logits; returns how many were compared.
std::size_t step_and_compare(planners::Scorer& scorer, const std::vector<Follow>& hypotheses, std::size_t t,
                             float tolerance) {
  std::vector<planners::StepObservation> observations;
  std::vector<const planners::Logits*> expected;
  for (std::size_t i = 0; i < hypotheses.size(); ++i) {
    const auto& steps = hypotheses[i].run->steps.at(hypotheses[i].slot);
    if (t >= steps.size()) continue;
    observations.push_back(steps[t].observation);
    observations.back().slot = i;
    expected.push_back(&steps[t].logits);
  }
  std::vector<planners::Logits> logits;
  if (!observations.empty()) scorer.score(observations, logits);
  for (std::size_t j = 0; j < observations.size(); ++j) {
    EXPECT_EQ(logits[j].size(), expected[j]->size());
    for (Eigen::Index k = 0; k < std::min(logits[j].size(), expected[j]->size()); ++k) {
      const float a = logits[j][k], b = (*expected[j])[k];
      if (a != b) {  // -infinity (masked) must match exactly
        EXPECT_LE(std::abs(a - b), tolerance)
            << "slot " << observations[j].slot << " step " << t << " logit " << k;
      }
    }
  }
  return observations.size();
}

// Runs the fork scenario on `scorer`: batch of 3, two recorded runs of it (teacher, sampled). After
// step 0: slots {e1 teacher, e1 sampled, e0 teacher, e1 teacher} (fork into three, grow); after
// step 2: {e1 sampled, e0 teacher} (shrink, drop).
void fork_scenario(planners::Scorer& scorer, float tolerance) {
  const auto& w = test::policy_world();
  const auto batch = test::episodes(w.train, 3, 2);
  const auto teacher = record(scorer, w, batch, planners::Choice::teacher, 0);
  const auto sampled = record(scorer, w, batch, planners::Choice::sample, 5);
  ASSERT_GE(teacher.steps.at(1).size(), 3u);  // e1 moves at least twice

  scorer.begin(batch);
  std::vector<Follow> hypotheses{{&teacher, 0}, {&teacher, 1}, {&teacher, 2}};
  EXPECT_EQ(step_and_compare(scorer, hypotheses, 0, tolerance), 3u);
  const std::vector<std::size_t> fork{1, 1, 0, 1};
  scorer.reorder(fork);
  hypotheses = {{&teacher, 1}, {&sampled, 1}, {&teacher, 0}, {&teacher, 1}};
  std::size_t compared = 0;
  for (std::size_t t = 1; t < 3; ++t) compared += step_and_compare(scorer, hypotheses, t, tolerance);
  const std::vector<std::size_t> drop{1, 2};
  scorer.reorder(drop);
  hypotheses = {{&sampled, 1}, {&teacher, 0}};
  for (std::size_t t = 3; t < 7; ++t) compared += step_and_compare(scorer, hypotheses, t, tolerance);
  scorer.end();
  EXPECT_GE(compared, 4u);
}

TEST(ScorerFork, FollowerForkedHypothesesGiveTheLogitsOfFreshRuns) {
  auto f = test::small_follower(test::policy_world(), 3);
  fork_scenario(f, 1e-6f);
}

TEST(ScorerFork, RandomScorerForkedHypothesesContinueTheirParentsStream) {
  planners::RandomScorer random(9);
  fork_scenario(random, 0.0f);
}

TEST(ScorerFork, TeacherAndUniformScorersReorder) {
  planners::TeacherScorer teacher;
  fork_scenario(teacher, 0.0f);
  planners::UniformScorer uniform;
  fork_scenario(uniform, 0.0f);
}

TEST(ScorerFork, RandomScorerLogitsDoNotDependOnTheBatchPosition) {
  const auto& w = test::policy_world();
  planners::RandomScorer a(4), b(4);
  const auto batch = test::episodes(w.train, 3);
  const std::vector<graph::Episode> alone{batch[2]};
  const auto in_batch = record(a, w, batch, planners::Choice::teacher, 0);
  const auto by_itself = record(b, w, alone, planners::Choice::teacher, 0);
  ASSERT_EQ(in_batch.steps.at(2).size(), by_itself.steps.at(0).size());
  for (std::size_t t = 0; t < by_itself.steps.at(0).size(); ++t)
    EXPECT_EQ(in_batch.steps.at(2)[t].logits, by_itself.steps.at(0)[t].logits);
}

TEST(ScorerFork, AParentBeyondTheSlotsIsAnError) {
  const auto& w = test::policy_world();
  const auto batch = test::episodes(w.train, 2);
  const std::vector<std::size_t> bad{0, 2};
  planners::UniformScorer uniform;
  uniform.begin(batch);
  EXPECT_EQ(test::error_of<planners::Error>([&] { uniform.reorder(bad); }),
            "scorer: parent 2: not one of the 2 current slots");
  auto f = test::small_follower(w);
  f.begin(batch);
  EXPECT_EQ(test::error_of<planners::Error>([&] { f.reorder(bad); }),
            "scorer: parent 2: not one of the 2 current slots");
}

}  // namespace
}  // namespace avln::policy
