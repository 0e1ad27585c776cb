// Ranking beam-search routes: alpha = 0 is the listener's ranking and alpha = 1 the speaker's (a
// scripted RouteScorer), mixtures in between, rescore()'s checks, and the alpha sweep on hand-made
// numbers.
#include <gtest/gtest.h>

#include <avln/planners/error.hpp>
#include <avln/planners/route_ranking.hpp>
#include <cmath>
#include <map>

#include "test_data.hpp"

namespace avln::planners {
namespace {

using graph::VertexId;

BeamCandidate candidate(std::vector<VertexId> path, std::vector<double> log_probs) {
  BeamCandidate c;
  c.path = std::move(path);
  c.listener_log_probs = std::move(log_probs);
  for (const double lp : c.listener_log_probs) c.score += lp;
  return c;
}

// Speaker means keyed by the route's end viewpoint; records what it was asked.
class ScriptedSpeaker final : public RouteScorer {
 public:
  std::map<VertexId, double> by_end;
  std::vector<std::vector<VertexId>> asked;
  std::string instr_id;
  std::size_t extra = 0;  // scores to add beyond the paths (a broken speaker)

  std::vector<double> mean_token_log_probs(const graph::Episode& episode,
                                           std::span<const std::vector<VertexId>> paths) override {
    instr_id = episode.instr_id;
    std::vector<double> out;
    for (const auto& p : paths) {
      asked.push_back(p);
      out.push_back(by_end.at(p.back()));
    }
    out.resize(out.size() + extra, 0.0);
    return out;
  }
};

graph::Episode episode() {
  graph::Episode e;
  e.instr_id = "3_1";
  e.scan = "s";
  e.path = {"a", "b"};
  return e;
}

// Listener means -0.2, -0.5, -1.0 (best first, as the search finds them); speaker means -3, -1, -2.
BeamResult three_routes() {
  BeamResult r;
  r.instr_id = "3_1";
  r.candidates = {candidate({0, 1}, {-0.1, -0.3}), candidate({0, 2, 3}, {-0.5, -0.5, -0.5}),
                  candidate({0}, {-1.0})};
  return r;
}

TEST(RouteRanking, AlphaZeroIsTheListenersRankingAndAlphaOneTheSpeakers) {
  auto r = three_routes();
  ScriptedSpeaker speaker;
  speaker.by_end = {{1, -3.0}, {3, -1.0}, {0, -2.0}};
  EXPECT_EQ(choose(r, 0.0), 0u);  // no speaker needed at alpha 0
  EXPECT_THROW(choose(r, 0.5), Error);
  rescore(r, speaker, episode());
  EXPECT_EQ(speaker.instr_id, "3_1");
  EXPECT_EQ(speaker.asked, (std::vector<std::vector<VertexId>>{{0, 1}, {0, 2, 3}, {0}}));
  EXPECT_EQ(r.candidates[0].speaker_mean, -3.0);
  EXPECT_EQ(r.candidates[1].speaker_mean, -1.0);
  EXPECT_EQ(choose(r, 0.0), 0u);
  EXPECT_EQ(choose(r, 1.0), 1u);
  // alpha 0.3: -0.2*0.7 - 3*0.3 = -1.04; -0.5*0.7 - 0.3 = -0.65; -1*0.7 - 0.6 = -1.3.
  EXPECT_DOUBLE_EQ(combined_score(r.candidates[0], 0.3), 0.7 * -0.2 + 0.3 * -3.0);
  EXPECT_EQ(choose(r, 0.3), 1u);
  // alpha 0.05: -0.34 against -0.525: the listener still wins.
  EXPECT_EQ(choose(r, 0.05), 0u);
  EXPECT_EQ(choose(BeamResult{}, 0.5), std::nullopt);
  EXPECT_THROW(choose(r, 1.5), Error);
  EXPECT_THROW(choose(r, -0.01), Error);
  EXPECT_THROW(choose(r, std::nan("")), Error);
}

TEST(RouteRanking, ATieGoesToTheCandidateFoundFirst) {
  BeamResult r;
  r.candidates = {candidate({0, 1}, {-0.5, -0.5}), candidate({0}, {-0.5})};
  EXPECT_EQ(choose(r, 0.0), 0u);
}

TEST(RouteRanking, RescoreRejectsAWrongAnswer) {
  auto r = three_routes();
  ScriptedSpeaker speaker;
  speaker.by_end = {{1, -3.0}, {3, -1.0}, {0, std::nan("")}};
  EXPECT_EQ(test::error_of<Error>([&] { rescore(r, speaker, episode()); }),
            "s: episode 3_1: the speaker returned NaN for route 2");
  speaker.by_end[0] = -2.0;
  speaker.extra = 1;
  EXPECT_EQ(test::error_of<Error>([&] { rescore(r, speaker, episode()); }),
            "s: episode 3_1: the speaker returned 4 scores for 3 routes");
}

// Three episodes, score_c(a) = a * speaker_c + (1 - a) * listener_c:
// - episode 0: -0.1 - 1.9 a against -0.3 - 0.7 a: candidate 1 is picked for a > 1/6;
// - episode 1: -0.1 - 1.1 a against -0.4 - 0.6 a: candidate 0 is picked for a <= 0.6 (the first on a tie);
// - episode 2: -0.1 - 1.9 a, -0.6 - 0.4 a, -1.1 + 0.6 a: candidate 0 for a < 1/3, 1 for 1/3 < a < 0.5,
//   2 for a > 0.5.
std::vector<BeamResult> sweep_results() {
  std::vector<BeamResult> out(3);
  out[0].candidates = {candidate({0}, {-0.1}), candidate({0}, {-0.3})};
  out[0].candidates[0].speaker_mean = -2.0;
  out[0].candidates[1].speaker_mean = -1.0;
  out[1].candidates = {candidate({0}, {-0.1}), candidate({0}, {-0.4})};
  out[1].candidates[0].speaker_mean = -1.2;
  out[1].candidates[1].speaker_mean = -1.0;
  out[2].candidates = {candidate({0}, {-0.1}), candidate({0}, {-0.6}), candidate({0}, {-1.1})};
  out[2].candidates[0].speaker_mean = -2.0;
  out[2].candidates[1].speaker_mean = -1.0;
  out[2].candidates[2].speaker_mean = -0.5;
  return out;
}

TEST(RouteRanking, SweepAlphaPicksTheBestSuccessRateAndTheSmallerAlphaOnATie) {
  const auto results = sweep_results();
  // Successes: candidate 1, 0, 1. All three picks succeed for 1/3 < a < 0.5: first grid point 0.34.
  const std::vector<std::vector<bool>> middle{{false, true}, {true, false}, {false, true, false}};
  auto best = sweep_alpha(results, middle);
  EXPECT_DOUBLE_EQ(best.alpha, 0.34);
  EXPECT_DOUBLE_EQ(best.success_rate, 1.0);
  // Episode 2 succeeding with candidate 2 instead: 0.5 < a <= 0.6.
  const std::vector<std::vector<bool>> late{{false, true}, {true, false}, {false, false, true}};
  best = sweep_alpha(results, late);
  EXPECT_DOUBLE_EQ(best.alpha, 0.51);
  EXPECT_DOUBLE_EQ(best.success_rate, 1.0);
  // Episode 2 never succeeding: 2/3 over (1/6, 0.6], the smallest alpha of it is taken.
  const std::vector<std::vector<bool>> never{{false, true}, {true, false}, {false, false, false}};
  best = sweep_alpha(results, never);
  EXPECT_DOUBLE_EQ(best.alpha, 0.17);
  EXPECT_DOUBLE_EQ(best.success_rate, 2.0 / 3.0);
  // Every pick succeeding: alpha 0.
  const std::vector<std::vector<bool>> all{{true, true}, {true, true}, {true, true, true}};
  best = sweep_alpha(results, all);
  EXPECT_DOUBLE_EQ(best.alpha, 0.0);
  EXPECT_DOUBLE_EQ(best.success_rate, 1.0);
}

TEST(RouteRanking, SweepAlphaFromEndDistances) {
  const auto results = sweep_results();
  // Below 3 m (strictly): candidate 1, 0, 1, as in `middle` above.
  const std::vector<std::vector<double>> distances{{5.0, 2.9}, {0.0, 3.0}, {4.0, 1.0, 3.5}};
  const auto best = sweep_alpha(results, distances);
  EXPECT_DOUBLE_EQ(best.alpha, 0.34);
  EXPECT_DOUBLE_EQ(best.success_rate, 1.0);
  const auto wide = sweep_alpha(results, distances, 6.0);
  EXPECT_DOUBLE_EQ(wide.alpha, 0.0);
  EXPECT_DOUBLE_EQ(wide.success_rate, 1.0);
}

TEST(RouteRanking, SweepAlphaChecksItsInput) {
  auto results = sweep_results();
  const std::vector<std::vector<bool>> short_list{{false, true}};
  EXPECT_EQ(test::error_of<Error>([&] { sweep_alpha(results, short_list); }),
            "alpha sweep: 1 success lists for 3 episodes");
  const std::vector<std::vector<bool>> wrong{{false, true}, {true}, {false, true, false}};
  results[1].instr_id = "9_0";
  EXPECT_EQ(test::error_of<Error>([&] { sweep_alpha(results, wrong); }),
            "episode 9_0: 1 success flags for 2 candidates");
  results[2].candidates[1].speaker_mean.reset();
  results[2].instr_id = "9_1";
  const std::vector<std::vector<bool>> right{{false, true}, {true, false}, {false, true, false}};
  EXPECT_EQ(test::error_of<Error>([&] { sweep_alpha(results, right); }),
            "episode 9_1: a candidate has no speaker score (rescore() first)");
  // An episode without candidates counts as a failure.
  std::vector<BeamResult> empty(2);
  empty[0] = sweep_results()[0];
  const std::vector<std::vector<bool>> flags{{false, true}, {}};
  const auto best = sweep_alpha(empty, flags);
  EXPECT_DOUBLE_EQ(best.alpha, 0.17);
  EXPECT_DOUBLE_EQ(best.success_rate, 0.5);
}

}  // namespace
}  // namespace avln::planners
