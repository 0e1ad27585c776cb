// The exploring navigator on the synthetic world: `never` is the navigator, every mode walks the graph,
// hand-computed teacher exploration under each mover, statistics by hand, the fold hook, bad input.
#include <gtest/gtest.h>

#include <avln/planners/active_navigator.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/exploration_stats.hpp>
#include <cmath>

#include "synthetic_scans.hpp"
#include "test_data.hpp"

namespace avln::planners {
namespace {

const graph::ScanSet& world() { return test::synthetic_scans().scans; }

std::vector<graph::Episode> episodes() {
  auto out = test::synthetic_scans().train.episodes();
  const auto& unseen = test::synthetic_scans().val_unseen.episodes();
  out.insert(out.end(), unseen.begin(), unseen.end());
  return out;
}

std::vector<graph::VertexId> vertices(const graph::Scan& scan, const std::vector<std::string>& ids) {
  std::vector<graph::VertexId> out;
  for (const auto& id : ids) out.push_back(scan.index(id));
  return out;
}

// The viewpoints of a trajectory, turns in place removed.
std::vector<graph::VertexId> trajectory_walk(const graph::Scan& scan, const graph::Trajectory& t) {
  return vertices(scan, graph::without_consecutive_repeats(t, &graph::TrajectoryEntry::viewpoint));
}

// An exploration policy driven by the test: where() prefers `preferred` while it is unexplored (else
// STOP), explore()
// keeps going (logit 1 on candidate 0, 0 elsewhere) or stops, fold() may boost explored directions.
struct ScriptedExplorer : ExplorationPolicy {
  int preferred = -1;
  bool stop_at_once = false;
  float boost = 0;
  int wheres = 0, explores = 0, folds = 0, begins = 0, ends = 0;
  void begin_exploration(std::span<const graph::Episode>) override { ++begins; }
  void end_exploration() override { ++ends; }
  void where(std::span<const DirectionQuery> queries, std::vector<Logits>& logits) override {
    ++wheres;
    for (const auto& q : queries) {
      Logits l = Logits::Zero(q.navigation->stop_action() + 1);
      const int stop = q.navigation->stop_action();
      const bool open = preferred >= 0 && preferred < stop && !(*q.explored)[preferred];
      l[open ? preferred : stop] = 5;
      logits.push_back(l);
    }
  }
  void explore(std::span<const ExplorationQuery> queries, std::vector<Logits>& logits) override {
    ++explores;
    for (const auto& q : queries) {
      Logits l = Logits::Zero(q.observation.stop_action() + 1);
      l[stop_at_once || q.observation.stop_action() == 0 ? q.observation.stop_action() : 0] = 1;
      logits.push_back(l);
    }
  }
  void fold(std::span<const DirectionEnd> ends_, std::span<Logits* const> navigation) override {
    ++folds;
    for (std::size_t j = 0; j < ends_.size(); ++j) (*navigation[j])[ends_[j].direction] += boost;
  }
};

TEST(ActiveNavigator, NeverIsTheNavigator) {
  const auto eps = episodes();
  for (const Choice choice : {Choice::argmax, Choice::sample}) {
    RandomScorer a(3), b(3);
    const Navigator::Options nav{.choice = choice, .max_steps = 10, .seed = 4};
    const auto expected = Navigator(world(), a, nav).run_all(eps, 7);
    ScriptedExplorer explorer;
    const auto got =
        ActiveNavigator(world(), b, explorer, {.navigation = nav, .gate = ExplorationGate::never})
            .run_all(eps, 7);
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].result.instr_id, expected[i].instr_id);
      EXPECT_EQ(got[i].result.trajectory, expected[i].trajectory) << i;
      for (const auto& step : got[i].steps) EXPECT_TRUE(step.directions.empty());
    }
    EXPECT_EQ(explorer.wheres + explorer.explores + explorer.folds, 0);
    EXPECT_EQ(explorer.begins, explorer.ends);
  }
}

TEST(ActiveNavigator, StopFirstMeansNoExplorationAndNoExtraMetre) {
  const auto eps = episodes();
  RandomScorer a(8), b(8);
  const auto expected = Navigator(world(), a, {.choice = Choice::argmax, .max_steps = 12}).run(eps);
  ScriptedExplorer explorer;  // where() prefers STOP
  const auto got =
      ActiveNavigator(world(), b, explorer, {.navigation = {.choice = Choice::argmax, .max_steps = 12}})
          .run(eps);
  EXPECT_GT(explorer.wheres, 0);
  EXPECT_EQ(explorer.explores, 0);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].result.trajectory, expected[i].trajectory);
    EXPECT_EQ(got[i].walk, got[i].navigation_path);
  }
}

// Under every gate and the two movers that never jump, the trajectory walks graph edges, starts at the
// start, ends where the navigation stopped, and visits every viewpoint the plan observed.
TEST(ActiveNavigator, EveryModeWalksTheGraph) {
  const auto eps = episodes();
  for (const ExplorationGate gate :
       {ExplorationGate::learned, ExplorationGate::all, ExplorationGate::entropy, ExplorationGate::teacher}) {
    for (const Mover mover : {Mover::lazy, Mover::go_back}) {
      for (const int s : {1, 3}) {
        RandomScorer scorer(2);
        LookaheadExplorer look(scorer);
        ScriptedExplorer scripted;
        scripted.preferred = 0;
        ExplorationPolicy& explorer = gate == ExplorationGate::learned
                                          ? static_cast<ExplorationPolicy&>(scripted)
                                          : static_cast<ExplorationPolicy&>(look);
        ActiveOptions o{.navigation = {.choice = Choice::sample, .max_steps = 8, .seed = 1},
                        .gate = gate,
                        .max_exploration_steps = s,
                        .thresholds = EntropyThresholds::parse("1.0,0.5...", "--thresholds"),
                        .mover = mover};
        const auto runs = ActiveNavigator(world(), scorer, explorer, o).run_all(eps, 9);
        std::size_t explored = 0;
        for (std::size_t i = 0; i < runs.size(); ++i) {
          const auto& scan = world().scan(eps[i].scan);
          const auto walk = trajectory_walk(scan, runs[i].result.trajectory);
          SCOPED_TRACE(std::string(enum_name(gate)) + " " + std::string(enum_name(mover)) +
                       " S=" + std::to_string(s) + " " + eps[i].instr_id);
          EXPECT_TRUE(is_walk(scan, walk));
          EXPECT_EQ(walk, graph::without_consecutive_repeats(runs[i].walk));
          EXPECT_EQ(walk.front(), scan.index(eps[i].start()));
          EXPECT_EQ(walk.back(), runs[i].navigation_path.back());
          for (const graph::VertexId v : runs[i].plan.observations())
            EXPECT_NE(std::find(walk.begin(), walk.end(), v), walk.end());
          for (const auto& step : runs[i].steps) {
            explored += step.directions.size();
            for (const int length : step.lengths) {
              EXPECT_GE(length, 1);
              EXPECT_LE(length, s);
            }
          }
        }
        EXPECT_GT(explored, 0u);
      }
    }
  }
}

// The look-ahead forks the scorer and drops the forks: the navigation decisions are the scorer's own,
// so the navigation path equals the plain navigator's; gate `all` explores every direction.
TEST(ActiveNavigator, LookaheadLeavesTheNavigationDecisionsAlone) {
  const auto eps = episodes();
  RandomScorer a(6), b(6);
  const Navigator::Options nav{.choice = Choice::sample, .max_steps = 10, .seed = 2};
  const auto expected = Navigator(world(), a, nav).run_all(eps, 5);
  LookaheadExplorer look(b);
  const auto got =
      ActiveNavigator(world(), b, look,
                      {.navigation = nav, .gate = ExplorationGate::all, .max_exploration_steps = 2})
          .run_all(eps, 5);
  for (std::size_t i = 0; i < got.size(); ++i) {
    const auto& scan = world().scan(eps[i].scan);
    EXPECT_EQ(got[i].navigation_path, trajectory_walk(scan, expected[i].trajectory)) << eps[i].instr_id;
    for (const auto& step : got[i].steps) {
      EXPECT_EQ(static_cast<int>(step.directions.size()), step.candidates);
      EXPECT_EQ(step.best_after, step.best_before);
    }
  }
}

// Teacher navigation, teacher exploration with S = 1: at each step before the goal the agent explores
// the next viewpoint of its shortest path. Go-back walks every hop three times; lazy walks it once.
TEST(ActiveNavigator, TeacherExplorationByHand) {
  const auto eps = episodes();
  for (const Mover mover : {Mover::lazy, Mover::go_back, Mover::released}) {
    TeacherScorer teacher;
    ScriptedExplorer explorer;
    ActiveOptions o{.navigation = {.choice = Choice::argmax},
                    .gate = ExplorationGate::teacher,
                    .max_exploration_steps = 1,
                    .mover = mover};
    const auto runs = ActiveNavigator(world(), teacher, explorer, o).run(eps);
    const auto stats = exploration_stats(runs, eps, world());
    std::size_t hops = 0;
    double length = 0;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const auto& scan = world().scan(eps[i].scan);
      const auto& paths = world().paths(eps[i].scan);
      const auto path = vertices(scan, eps[i].path);
      hops += path.size() - 1;
      const double l = graph::geodesic_length(paths, path);
      length += l;
      EXPECT_EQ(runs[i].navigation_path, path);
      ASSERT_EQ(runs[i].steps.size(), path.size());
      for (std::size_t t = 0; t + 1 < path.size(); ++t) {
        EXPECT_EQ(runs[i].steps[t].walks, std::vector<Walk>{{path[t + 1]}});
        EXPECT_EQ(runs[i].plan.steps[t].explorations, std::vector<Walk>{{path[t + 1]}});
      }
      EXPECT_TRUE(runs[i].steps.back().directions.empty());  // at the goal the teacher says STOP
      Walk expected_walk{path.front()};
      for (std::size_t t = 1; t < path.size(); ++t)
        if (mover == Mover::go_back) {
          expected_walk.insert(expected_walk.end(), {path[t], path[t - 1], path[t]});
        } else {
          expected_walk.push_back(path[t]);
        }
      EXPECT_EQ(graph::without_consecutive_repeats(runs[i].walk), expected_walk) << enum_name(mover);
      EXPECT_NEAR(graph::geodesic_length(paths, runs[i].walk), mover == Mover::go_back ? 3 * l : l, 1e-9);
    }
    const double n = static_cast<double>(eps.size());
    EXPECT_EQ(stats.episodes, eps.size());
    EXPECT_EQ(stats.navigation_steps, hops + eps.size());
    EXPECT_EQ(stats.exploring_steps, hops);
    EXPECT_EQ(stats.directions, hops);
    EXPECT_EQ(stats.exploration_viewpoints, hops);
    EXPECT_EQ(stats.length_histogram, std::vector<std::size_t>{hops});
    EXPECT_EQ(stats.changed, 0u);
    EXPECT_EQ(stats.right_before, hops);
    EXPECT_EQ(stats.wrong_before, 0u);
    EXPECT_EQ(stats.broken, 0u);
    EXPECT_EQ(stats.successes, eps.size());
    EXPECT_NEAR(stats.navigation_tl, length / n, 1e-9);
    EXPECT_NEAR(stats.tl, (mover == Mover::go_back ? 3 : 1) * length / n, 1e-9);
    EXPECT_DOUBLE_EQ(stats.directions_per_exploring_step(), 1.0);
    EXPECT_DOUBLE_EQ(stats.steps_per_direction(), 1.0);
  }
}

// The released code drops the exploration of the step where the agent stops.
TEST(ActiveNavigator, StopStepExplorationCountsUnlessDropped) {
  auto eps = episodes();
  eps.resize(10);
  for (auto& e : eps) e.path = {e.path.front(), e.path.front()};  // start == goal: the teacher stops at once
  for (const bool count : {true, false}) {
    TeacherScorer teacher;
    LookaheadExplorer look(teacher);
    ActiveOptions o{.navigation = {.choice = Choice::argmax},
                    .gate = ExplorationGate::all,
                    .max_exploration_steps = 1,
                    .count_stop_step_exploration = count};
    const auto runs = ActiveNavigator(world(), teacher, look, o).run(eps);
    for (std::size_t i = 0; i < runs.size(); ++i) {
      ASSERT_EQ(runs[i].steps.size(), 1u);
      EXPECT_EQ(runs[i].steps[0].directions.size(), static_cast<std::size_t>(runs[i].steps[0].candidates));
      const double tl = graph::geodesic_length(world().paths(eps[i].scan), runs[i].walk);
      if (count && runs[i].steps[0].candidates > 0) {
        EXPECT_GT(tl, 0);
      }
      if (!count) {
        EXPECT_EQ(tl, 0);
      }
    }
  }
}

// fold() rewrites the navigation logits: a large boost on the explored direction makes the agent
// take it; the visitor sees the logits before and after.
struct FoldRecorder : ActiveNavigatorVisitor {
  int folds = 0;
  bool only_explored_changed = true;
  void on_fold(std::span<const DirectionEnd> ends, std::span<const Logits> before,
               std::span<const Logits> after) override {
    for (std::size_t j = 0; j < ends.size(); ++j) {
      ++folds;
      for (int k = 0; k < before[j].size(); ++k)
        if (k != ends[j].direction && before[j][k] != after[j][k]) only_explored_changed = false;
    }
  }
};

TEST(ActiveNavigator, FoldChangesTheNavigationDecision) {
  const auto eps = episodes();
  UniformScorer uniform;
  ScriptedExplorer explorer;
  explorer.preferred = 1;
  explorer.stop_at_once = true;
  explorer.boost = 100;
  FoldRecorder recorder;
  const auto runs =
      ActiveNavigator(world(), uniform, explorer, {.navigation = {.choice = Choice::argmax, .max_steps = 3}})
          .run(eps, &recorder);
  EXPECT_GT(recorder.folds, 0);
  EXPECT_TRUE(recorder.only_explored_changed);
  for (const auto& run : runs)
    for (const auto& step : run.steps) {
      if (step.candidates < 2) continue;
      ASSERT_EQ(step.directions.size(), 1u);  // direction 1 boosted, then STOP preferred
      EXPECT_EQ(step.directions[0], 1);
      EXPECT_EQ(step.lengths[0], 1);
      EXPECT_EQ(step.action, 1);
    }
}

TEST(ActiveNavigator, SamplingIsDeterministicForASeed) {
  const auto eps = episodes();
  auto once = [&] {
    RandomScorer scorer(4);
    LookaheadExplorer look(scorer);
    return ActiveNavigator(world(), scorer, look,
                           {.navigation = {.choice = Choice::sample, .max_steps = 6, .seed = 3},
                            .gate = ExplorationGate::all,
                            .exploration_choice = Choice::sample,
                            .max_exploration_steps = 2,
                            .exploration_seed = 5})
        .run_all(eps, 8);
  };
  const auto a = once(), b = once();
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].walk, b[i].walk);
    EXPECT_EQ(a[i].result.trajectory, b[i].result.trajectory);
  }
}

TEST(EntropyGate, EntropyOfSoftmax) {
  Logits l = Logits::Zero(4);
  EXPECT_NEAR(softmax_entropy(l), std::log(4.0), 1e-12);
  l[3] = kMaskedLogit;
  EXPECT_NEAR(softmax_entropy(l), std::log(3.0), 1e-12);
  l << 50, 0, 0, kMaskedLogit;
  EXPECT_LT(softmax_entropy(l), 1e-15);
}

TEST(EntropyGate, ThresholdsParseAndCoverTheSteps) {
  const auto t = EntropyThresholds::parse("0.456,0.485,3.0...", "--thresholds");
  EXPECT_EQ(t.values, (std::vector<double>{0.456, 0.485, 3.0}));
  EXPECT_TRUE(t.repeat_last);
  EXPECT_EQ(t.at(1), 0.485);
  EXPECT_EQ(t.at(30), 3.0);
  t.require_steps(35, "--thresholds");
  const auto short_list = EntropyThresholds::parse("0.1,0.2", "--thresholds");
  EXPECT_FALSE(short_list.repeat_last);
  const std::string message = test::error_of<Error>([&] { short_list.require_steps(35, "--thresholds"); });
  EXPECT_NE(message.find("--thresholds"), std::string::npos) << message;
  EXPECT_NE(message.find("navigation step 2"), std::string::npos) << message;
  for (const char* bad : {"", "0.1,,0.2", "0.1,x", "nan", "1e999", "0.2...,0.3"})
    EXPECT_NE(
        test::error_of<Error>([&] { EntropyThresholds::parse(bad, "--thresholds"); }).find("--thresholds"),
        std::string::npos)
        << bad;
}

// Returns logits of the wrong size from explore().
struct WrongSizeExplorer : ScriptedExplorer {
  void explore(std::span<const ExplorationQuery> queries, std::vector<Logits>& logits) override {
    for (std::size_t j = 0; j < queries.size(); ++j) logits.push_back(Logits::Zero(1));
  }
};

TEST(ActiveNavigatorErrors, BadOptionsAndBadExplorers) {
  RandomScorer scorer(1);
  ScriptedExplorer explorer;
  for (const int s : {0, -2})
    EXPECT_NE(test::error_of<Error>([&] {
                ActiveNavigator(world(), scorer, explorer, {.max_exploration_steps = s});
              }).find("max exploration steps"),
              std::string::npos);
  EXPECT_NE(test::error_of<Error>([&] {
              ActiveNavigator(world(), scorer, explorer,
                              {.gate = ExplorationGate::entropy,
                               .thresholds = EntropyThresholds::parse("0.5", "--thresholds")});
            }).find("navigation step 1"),
            std::string::npos);
  auto eps = episodes();
  eps.resize(3);
  WrongSizeExplorer wrong;
  wrong.preferred = 0;
  try {
    ActiveNavigator(world(), scorer, wrong, {}).run(eps);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), eps[0].scan);
    EXPECT_EQ(e.item(), "episode " + eps[0].instr_id + " step 0");
    EXPECT_NE(std::string(e.what()).find("explorer explore()"), std::string::npos) << e.what();
  }
  EXPECT_EQ(wrong.begins, 1);
  EXPECT_EQ(wrong.ends, 1);
}

}  // namespace
}  // namespace avln::planners
