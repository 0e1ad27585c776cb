// Beam search (EnvDrop's route collection): a scripted listener on a five-viewpoint scan where every
// pop, route and walk is worked out by hand; the frontier's rules (order, ties, visited states never
// overwritten); the honest submitted trajectory through the strict evaluator; the stopping rules;
// forked slots carrying their parent's history on the synthetic world; and a property over random scans.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <avln/evaluation/evaluator.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/io.hpp>
#include <avln/planners/beam_search.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/movers.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/planners/route_ranking.hpp>
#include <cmath>
#include <map>

#include "beam_frontier.hpp"
#include "beam_two_arms.hpp"
#include "random_scan.hpp"
#include "synthetic_scans.hpp"
#include "test_data.hpp"

namespace avln::planners {
namespace {

using graph::VertexId;
using namespace two_arms_fixture;

// The pops, worked out by hand (route probability in brackets):
//  1 start, expanded at S         6 (B,STOP) [.2496] -> S A B     11 (A,S) [.048], expanded at S
//  2 (S,A) [.6], expanded at A    7 (D,STOP) [.243]  -> S C D     12 (D,C) [.027], expanded at C
//  3 (A,B) [.312], at B           8 (A,STOP) [.24]   -> S A       13 (C,S) [.018], expanded at S
//  4 (S,C) [.3], at C             9 (S,STOP) [.1]    -> S         14 (C,STOP) [.012] -> S C
//  5 (C,D) [.27], at D           10 (B,A) [.0624], expanded at A
// Pops 10-13 reach states that are already visited ((A,STOP), (S,A), (C,D), ...): they stay as found.
TEST(BeamSearch, FindsTheScriptedRoutesInScoreOrder) {
  const auto scans = two_arms();
  auto listener = arms_listener();
  BeamSearch beam(scans, listener, {});
  const std::vector<graph::Episode> episodes{arms_episode()};
  const auto results = beam.run(episodes);
  ASSERT_EQ(results.size(), 1u);
  const auto& r = results[0];
  EXPECT_EQ(r.instr_id, "1_0");
  EXPECT_EQ(r.scan, "arms");
  EXPECT_EQ(r.iterations, 14);
  EXPECT_EQ(r.expansions, 9);
  EXPECT_EQ(listener.calls, 9);
  const std::vector<std::vector<VertexId>> paths{{S, A, B}, {S, C, D}, {S, A}, {S}, {S, C}};
  const std::vector<std::vector<double>> probs{
      {0.6, 0.52, 0.8}, {0.3, 0.9, 0.9}, {0.6, 0.4}, {0.1}, {0.3, 0.04}};
  ASSERT_EQ(r.candidates.size(), paths.size());
  for (std::size_t c = 0; c < paths.size(); ++c) {
    const auto& cand = r.candidates[c];
    EXPECT_EQ(cand.path, paths[c]) << c;
    ASSERT_EQ(cand.listener_log_probs.size(), probs[c].size()) << c;
    double sum = 0;
    for (std::size_t k = 0; k < probs[c].size(); ++k) {
      EXPECT_NEAR(cand.listener_log_probs[k], std::log(probs[c][k]), 1e-6) << c << " " << k;
      sum += std::log(probs[c][k]);
    }
    EXPECT_NEAR(cand.score, sum, 1e-6);
    EXPECT_NEAR(cand.listener_mean(), sum / static_cast<double>(probs[c].size()), 1e-6);
    EXPECT_EQ(cand.end(), paths[c].back());
    EXPECT_FALSE(cand.speaker_mean);
    EXPECT_EQ(graph::without_consecutive_repeats(cand.trajectory, &graph::TrajectoryEntry::viewpoint).size(),
              paths[c].size());
  }
  // Walk: to A, B; back through A and S to C; D; after the four STOPs back to A through C and S; S; C; S.
  EXPECT_EQ(r.search_walk, (std::vector<VertexId>{S, A, B, A, S, C, D, C, S, A, S, C, S}));
}

// Each candidate's trajectory is the one Navigator records when it is forced along that route.
class RouteForcing final : public Scorer {
 public:
  explicit RouteForcing(std::vector<VertexId> route) : route_(std::move(route)) {}
  void begin(std::span<const graph::Episode>) override {}
  void score(std::span<const StepObservation> observations, std::vector<Logits>& logits) override {
    for (const auto& o : observations) {
      Logits l = Logits::Constant(o.stop_action() + 1, kMaskedLogit);
      const std::size_t step = o.visited->size() - 1;
      int action = o.stop_action();
      for (int k = 0; k < o.stop_action(); ++k)
        if (step + 1 < route_.size() && (*o.candidates)[k].viewpoint == route_[step + 1]) action = k;
      l[action] = 0;
      logits.push_back(std::move(l));
    }
  }
  void reorder(std::span<const std::size_t>) override {}

 private:
  std::vector<VertexId> route_;
};

TEST(BeamSearch, CandidateTrajectoriesAreTheNavigatorsAlongTheirRoutes) {
  const auto scans = two_arms();
  auto listener = arms_listener();
  const std::vector<graph::Episode> episodes{arms_episode()};
  const auto r = BeamSearch(scans, listener, {}).run(episodes).at(0);
  for (const auto& cand : r.candidates) {
    RouteForcing forcing(cand.path);
    const auto walked = Navigator(scans, forcing, {}).run(episodes).at(0).trajectory;
    EXPECT_EQ(cand.trajectory, walked);
  }
}

TEST(BeamFrontier, PopsTheBestStateAndTheEarliestCreatedOnATie) {
  detail::BeamFrontier f;
  const auto start = f.reset(S);
  EXPECT_EQ(f.pop(), start);
  EXPECT_EQ(f.pop(), std::nullopt);
  const auto a = f.offer({S, 0}, -1.0, start, -1.0, false).state;
  const auto b = f.offer({S, 1}, -0.5, start, -0.5, false).state;
  const auto c = f.offer({S, 2}, -1.0, start, -1.0, true).state;
  EXPECT_EQ(f.pop(), b);
  EXPECT_EQ(f.pop(), a);  // a and c tie: a was created first
  EXPECT_EQ(f.pop(), c);
  EXPECT_TRUE(f[c].stop);
  EXPECT_EQ(f.pop(), std::nullopt);
}

TEST(BeamFrontier, ImprovesAnUnvisitedStateOnlyWhenStrictlyBetter) {
  detail::BeamFrontier f;
  const auto start = f.reset(S);
  f.pop();
  const auto a = f.offer({S, 0}, -1.0, start, -1.0, false).state;
  const auto b = f.offer({S, 1}, -2.0, start, -2.0, false).state;
  auto same = f.offer({S, 1}, -2.0, a, -1.0, false);
  EXPECT_EQ(same.what, detail::BeamFrontier::Offer::kept);
  EXPECT_EQ(f[b].parent, start);
  auto better = f.offer({S, 1}, -0.5, a, 0.5, false);
  EXPECT_EQ(better.what, detail::BeamFrontier::Offer::improved);
  EXPECT_EQ(better.previous_parent, start);
  EXPECT_EQ(f[b].parent, a);
  EXPECT_EQ(f[b].score, -0.5);
  EXPECT_EQ(f.pop(), b);  // its better score now comes first; the stale entry is skipped later
  EXPECT_EQ(f.pop(), a);
  EXPECT_EQ(f.pop(), std::nullopt);
}

// EnvDrop's code replaces a state whenever an arrival scores better, popped or not (docs/agent.md
// 7.3): a finished route could change its path afterwards. Here a visited state keeps its own.
TEST(BeamFrontier, VisitedStatesAreNeverOverwritten) {
  detail::BeamFrontier f;
  const auto start = f.reset(S);
  f.pop();
  const auto stop = f.offer({S, 2}, -1.0, start, -1.0, true).state;
  EXPECT_EQ(f.pop(), stop);
  const auto other = f.offer({A, 0}, -3.0, start, -3.0, false).state;
  const auto again = f.offer({S, 2}, 5.0, other, 8.0, true);
  EXPECT_EQ(again.what, detail::BeamFrontier::Offer::kept);
  EXPECT_EQ(again.state, stop);
  EXPECT_EQ(f[stop].parent, start);
  EXPECT_EQ(f[stop].score, -1.0);
  EXPECT_EQ(f[stop].log_prob, -1.0);
  EXPECT_EQ(f.pop(), other);
  EXPECT_EQ(f.pop(), std::nullopt);
}

TEST(BeamSearch, SubmittedTrajectoryIsAValidWalkThatTheStrictEvaluatorAccepts) {
  const auto scans = two_arms();
  auto listener = arms_listener();
  const std::vector<graph::Episode> episodes{arms_episode()};
  const auto r = BeamSearch(scans, listener, {}).run(episodes).at(0);
  const auto& scan = scans.scan("arms");
  const auto t = submitted_trajectory(r, 0, scan);
  ASSERT_EQ(t.size(), r.search_walk.size() + r.candidates[0].trajectory.size());
  EXPECT_EQ(t.front().viewpoint, kNames[S]);
  EXPECT_EQ(t.back().viewpoint, kNames[B]);
  std::vector<VertexId> walk;
  for (const auto& e : t) walk.push_back(scan.index(e.viewpoint));
  EXPECT_TRUE(is_walk(scan, graph::without_consecutive_repeats(walk)));
  const evaluation::Evaluator ev(scans, episodes, {.variant = evaluation::Variant::envdrop});
  const auto m = ev.score("1_0", t);
  // The walk's 12 moves of 2 m, then the route S A B (4 m).
  EXPECT_DOUBLE_EQ(m.tl, 12 * 2.0 + 4.0);
  EXPECT_DOUBLE_EQ(m.ne, 0.0);
  EXPECT_TRUE(m.success);
  EXPECT_DOUBLE_EQ(m.spl, 4.0 / 28.0);
  // Another pick: the same walk, then S C D (8 m from the goal B through S).
  const auto other = ev.score("1_0", submitted_trajectory(r, 1, scan));
  EXPECT_DOUBLE_EQ(other.tl, 28.0);
  EXPECT_DOUBLE_EQ(other.ne, 8.0);
  // No candidate: the walk alone, ending at the start.
  const auto none = submitted_trajectory(r, std::nullopt, scan);
  EXPECT_EQ(none.size(), r.search_walk.size());
  EXPECT_DOUBLE_EQ(ev.score("1_0", none).tl, 24.0);
  EXPECT_THROW(submitted_trajectory(r, 5, scan), Error);
}

TEST(BeamSearch, EndsAtTheIterationLimitOrAnEmptyFrontier) {
  const auto scans = two_arms();
  const std::vector<graph::Episode> episodes{arms_episode()};
  auto listener = arms_listener();
  const auto cut = BeamSearch(scans, listener, {.max_expansions = 7}).run(episodes).at(0);
  EXPECT_EQ(cut.iterations, 7);
  ASSERT_EQ(cut.candidates.size(), 2u);  // pops 6 and 7
  EXPECT_EQ(cut.search_walk, (std::vector<VertexId>{S, A, B, A, S, C, D, C, S}));
  // Only STOP allowed at the start: one candidate, then nothing left.
  ScriptedListener stop_only;
  stop_only.probabilities = {{S, {{kStop, 1.0}}}};
  const auto lone = BeamSearch(scans, stop_only, {}).run(episodes).at(0);
  EXPECT_EQ(lone.iterations, 2);
  ASSERT_EQ(lone.candidates.size(), 1u);
  EXPECT_EQ(lone.candidates[0].path, std::vector<VertexId>{S});
  EXPECT_EQ(lone.candidates[0].listener_log_probs, std::vector<double>{0.0});
  EXPECT_EQ(lone.search_walk, std::vector<VertexId>{S});
  // Fewer candidates asked for.
  auto again = arms_listener();
  EXPECT_EQ(BeamSearch(scans, again, {.candidates = 1}).run(episodes).at(0).candidates.size(), 1u);
}

TEST(BeamSearch, AStateAtTheStepLimitOffersOnlyStop) {
  const auto scans = two_arms();
  const std::vector<graph::Episode> episodes{arms_episode()};
  auto listener = arms_listener();
  const auto r = BeamSearch(scans, listener, {.max_steps = 1}).run(episodes).at(0);
  // S expands to A and C, which offer only STOP: routes S A, S, S C.
  ASSERT_EQ(r.candidates.size(), 3u);
  EXPECT_EQ(r.candidates[0].path, (std::vector<VertexId>{S, A}));  // .24
  EXPECT_EQ(r.candidates[1].path, std::vector<VertexId>{S});       // .1
  EXPECT_EQ(r.candidates[2].path, (std::vector<VertexId>{S, C}));  // .012
  EXPECT_EQ(r.expansions, 3);
  for (const auto& c : r.candidates) EXPECT_LE(c.path.size(), 2u);
  auto zero = arms_listener();
  const auto at_start = BeamSearch(scans, zero, {.max_steps = 0}).run(episodes).at(0);
  ASSERT_EQ(at_start.candidates.size(), 1u);
  EXPECT_EQ(at_start.candidates[0].path, std::vector<VertexId>{S});
}

TEST(BeamSearch, BadOptionsAndInputsAreErrors) {
  const auto scans = two_arms();
  UniformScorer uniform;
  EXPECT_EQ(test::error_of<Error>([&] { BeamSearch(scans, uniform, {.candidates = 0}); }),
            "beam options: candidates 0: must be at least 1");
  EXPECT_EQ(test::error_of<Error>([&] { BeamSearch(scans, uniform, {.max_expansions = 0}); }),
            "beam options: max_expansions 0: must be at least 1");
  EXPECT_EQ(test::error_of<Error>([&] { BeamSearch(scans, uniform, {.max_steps = -1}); }),
            "beam options: max_steps -1: must not be negative");
  auto e = arms_episode();
  e.scan = "nowhere";
  const std::vector<graph::Episode> bad{e};
  BeamSearch beam(scans, uniform, {});
  EXPECT_NE(test::error_of<Error>([&] { beam.run(bad); }).find("unknown scan nowhere"), std::string::npos);
  EXPECT_THROW(beam.run_all(bad, 0), Error);
}

// A scorer whose slot state is the list of viewpoints it was scored at: a slot forked from the parent's
// post-step slot has seen exactly the route before the observed viewpoint.
class HistoryScorer final : public Scorer {
 public:
  std::vector<std::vector<VertexId>> history;
  std::vector<std::string> episode_of;
  std::size_t observations = 0;

  void begin(std::span<const graph::Episode> episodes) override {
    history.assign(episodes.size(), {});
    episode_of.clear();
    for (const auto& e : episodes) episode_of.push_back(e.instr_id);
  }
  void score(std::span<const StepObservation> obs, std::vector<Logits>& logits) override {
    for (std::size_t j = 0; j < obs.size(); ++j) {
      const auto& o = obs[j];
      if (j) {
        EXPECT_LT(obs[j - 1].slot, o.slot);
      }
      auto& h = history.at(o.slot);
      EXPECT_EQ(episode_of.at(o.slot), o.episode->instr_id);
      h.push_back(o.viewpoint);
      EXPECT_EQ(h, *o.visited);
      ++observations;
      // Deterministic, route-dependent logits.
      Logits l(o.stop_action() + 1);
      for (int k = 0; k <= o.stop_action(); ++k)
        l[k] =
            static_cast<float>(((h.size() * 7 + static_cast<std::size_t>(k) * 3 + o.viewpoint) % 5)) * 0.5f;
      logits.push_back(std::move(l));
    }
  }
  void reorder(std::span<const std::size_t> parents) override {
    check_parents(parents, history.size());
    std::vector<std::vector<VertexId>> h;
    std::vector<std::string> e;
    for (const auto p : parents) h.push_back(history[p]), e.push_back(episode_of[p]);
    history = std::move(h);
    episode_of = std::move(e);
  }
};

TEST(BeamSearch, ForkedSlotsContinueTheirParentsState) {
  const auto& w = test::synthetic_scans();
  const auto& episodes = w.val_seen.episodes();
  HistoryScorer scorer;
  BeamSearch beam(w.scans, scorer, {.candidates = 5, .max_expansions = 60});
  const auto results = beam.run_all(episodes, 4);
  ASSERT_EQ(results.size(), episodes.size());
  std::size_t expansions = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    EXPECT_EQ(r.instr_id, episodes[i].instr_id);
    expansions += static_cast<std::size_t>(r.expansions);
    const auto& scan = w.scans.scan(r.scan);
    EXPECT_TRUE(is_walk(scan, r.search_walk));
    EXPECT_EQ(scan.viewpoint_id(r.search_walk.front()), episodes[i].start());
    EXPECT_EQ(r.search_walk.front(), r.search_walk.back());
    for (std::size_t c = 1; c < r.candidates.size(); ++c)
      EXPECT_GE(r.candidates[c - 1].score, r.candidates[c].score);  // found best first
  }
  EXPECT_EQ(scorer.observations, expansions);
}

TEST(BeamSearch, BatchesGiveTheResultsOfSingleEpisodes) {
  const auto& w = test::synthetic_scans();
  const auto& episodes = w.val_seen.episodes();
  RandomScorer batched(3), alone(3);
  const auto all = BeamSearch(w.scans, batched, {}).run_all(episodes, 5);
  const auto one = BeamSearch(w.scans, alone, {}).run_all(episodes, 1);
  ASSERT_EQ(all.size(), one.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].search_walk, one[i].search_walk);
    ASSERT_EQ(all[i].candidates.size(), one[i].candidates.size());
    for (std::size_t c = 0; c < all[i].candidates.size(); ++c) {
      EXPECT_EQ(all[i].candidates[c].path, one[i].candidates[c].path);
      EXPECT_EQ(all[i].candidates[c].listener_log_probs, one[i].candidates[c].listener_log_probs);
    }
  }
}

TEST(BeamSearch, CandidatesJsonHoldsEveryRoute) {
  const auto scans = two_arms();
  auto listener = arms_listener();
  const std::vector<graph::Episode> episodes{arms_episode()};
  auto r = BeamSearch(scans, listener, {.candidates = 2}).run(episodes);
  r[0].candidates[1].speaker_mean = -1.5;
  const auto json = beam_candidates_json(r, scans);
  EXPECT_EQ(json.substr(0, 63),
            "[\n{\"instr_id\": \"1_0\", \"scan\": \"arms\", \"search_walk\": [\"vp000\", ");
  EXPECT_NE(
      json.find("{\"path\": [\"vp000\", \"vp001\", \"vp002\"], \"end\": \"vp002\", \"listener_mean\": "),
      std::string::npos)
      << json;
  EXPECT_NE(json.find("\"speaker_mean\": -1.5}]}\n]"), std::string::npos) << json;
  EXPECT_EQ(beam_candidates_json({}, scans), "[]");
}

// The real val_seen episodes under seeded random logits: every submitted trajectory passes the strict
// evaluator, its TL is the search walk plus the chosen route, and no route is longer than the step limit.
TEST(BeamSearch, RealValSeenTrajectoriesPassTheStrictEvaluator) {
  AVLN_REQUIRE_DATA();
  auto episodes = graph::Dataset::load(test::data_dir() / "R2R" / "R2R_val_seen.json").episodes();
  episodes.resize(150);
  const auto& scans = test::real_scans();
  RandomScorer random(5);
  const auto results = BeamSearch(scans, random, {.max_steps = 10}).run_all(episodes, 64);
  const evaluation::Evaluator ev(scans, episodes, {.variant = evaluation::Variant::envdrop});
  double walked = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    ASSERT_EQ(r.candidates.size(), 5u) << r.instr_id;
    const auto pick = choose(r, 0.0);
    const auto m = ev.score(r.instr_id, submitted_trajectory(r, pick, scans.scan(r.scan)));
    const double walk = graph::geodesic_length(scans.paths(r.scan), r.search_walk);
    const double route = graph::geodesic_length(scans.paths(r.scan), r.candidates[*pick].path);
    EXPECT_NEAR(m.tl, walk + route, 1e-9) << r.instr_id;
    for (const auto& c : r.candidates) EXPECT_LE(c.path.size(), 11u);
    walked += walk;
  }
  EXPECT_GT(walked, 0.0);
}

// On random scans with seeded random logits: the search walk is a walk of the scan from the start and
// back, every candidate route is a walk from the start, and the submitted trajectory passes the strict
// evaluator with TL = walk length + route length.
RC_GTEST_PROP(BeamSearchProperties, SearchWalkIsAlwaysAValidWalk, ()) {
  const auto scan =
      *rc::gen::suchThat(test::gen_scan(16), [](const graph::Scan& s) { return s.num_edges() > 0; });
  std::vector<VertexId> starts;
  for (VertexId v = 0; v < scan.size(); ++v)
    if (scan.included(v) && scan.degree(v) > 0) starts.push_back(v);
  RC_PRE(!starts.empty());
  const VertexId start = starts[*rc::gen::inRange<std::size_t>(0, starts.size())];
  const graph::ShortestPaths sp(scan);
  std::vector<VertexId> goals;
  for (VertexId v = 0; v < scan.size(); ++v)
    if (v != start && std::isfinite(sp.distance(start, v))) goals.push_back(v);
  RC_PRE(!goals.empty());
  const VertexId goal = goals[*rc::gen::inRange<std::size_t>(0, goals.size())];
  std::vector<graph::Scan> one{scan};
  const auto scans = graph::ScanSet::from_scans(std::move(one), 1);
  graph::Episode e;
  e.instr_id = "7_0";
  e.path_id = 7;
  e.scan = scan.name();
  e.path = {scan.viewpoint_id(start), scan.viewpoint_id(goal)};
  e.heading = *rc::gen::inRange(0, 628) / 100.0;
  const std::vector<graph::Episode> episodes{e};
  RandomScorer random(*rc::gen::arbitrary<std::uint32_t>());
  const BeamOptions options{.candidates = *rc::gen::inRange(1, 6),
                            .max_expansions = *rc::gen::inRange(1, 80),
                            .max_steps = *rc::gen::inRange(0, 8)};
  const auto r = BeamSearch(scans, random, options).run(episodes).at(0);
  const auto& s = scans.scan(scan.name());
  RC_ASSERT(r.search_walk.front() == start);
  RC_ASSERT(r.search_walk.back() == start);
  RC_ASSERT(is_walk(s, r.search_walk));
  for (std::size_t i = 1; i < r.search_walk.size(); ++i) RC_ASSERT(r.search_walk[i - 1] != r.search_walk[i]);
  RC_ASSERT(r.candidates.size() <= static_cast<std::size_t>(options.candidates));
  RC_ASSERT(r.iterations <= options.max_expansions);
  const evaluation::Evaluator ev(scans, episodes, {.variant = evaluation::Variant::envdrop});
  const double walk_length = graph::geodesic_length(scans.paths(scan.name()), r.search_walk);
  for (std::size_t c = 0; c < r.candidates.size(); ++c) {
    const auto& cand = r.candidates[c];
    RC_ASSERT(cand.path.front() == start);
    RC_ASSERT(is_walk(s, cand.path));
    RC_ASSERT(cand.path.size() <= static_cast<std::size_t>(options.max_steps) + 1);
    RC_ASSERT(cand.listener_log_probs.size() == cand.path.size());
    const auto m = ev.score("7_0", submitted_trajectory(r, c, s));
    const double route = graph::geodesic_length(scans.paths(scan.name()), cand.path);
    RC_ASSERT(std::abs(m.tl - (walk_length + route)) < 1e-9);
  }
}

}  // namespace
}  // namespace avln::planners
