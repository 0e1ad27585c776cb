// The follower driven by planners::BeamSearch: every state the search scores on a forked slot gets the
// logits a fresh Navigator run forced along the same route gives (evaluation mode, to 1e-5), so each
// route's listener log-probabilities and trajectory are the fresh run's.
#include <gtest/gtest.h>

#include <avln/planners/beam_search.hpp>
#include <avln/planners/navigator.hpp>
#include <cmath>
#include <map>

#include "policy_fixture.hpp"

namespace avln::policy {
namespace {

using graph::VertexId;

// Forwards to a scorer and records each observation's logits and candidates by (instr_id, route so
// far). With `force` (one route per begin() slot, for Navigator, which never reorders) the logits it
// returns are 0 for the route's next action and -infinity elsewhere.
class Recording final : public planners::Scorer {
 public:
  struct Seen {
    planners::Logits logits;
    std::vector<VertexId> candidates;
  };
  explicit Recording(planners::Scorer& inner) : inner_(inner) {}
  std::map<std::pair<std::string, std::vector<VertexId>>, Seen> seen;
  std::vector<std::vector<VertexId>> force;

  bool needs_features() const override { return inner_.needs_features(); }
  void begin(std::span<const graph::Episode> episodes) override { inner_.begin(episodes); }
  void score(std::span<const planners::StepObservation> observations,
             std::vector<planners::Logits>& logits) override {
    inner_.score(observations, logits);
    for (std::size_t j = 0; j < observations.size(); ++j) {
      const auto& o = observations[j];
      Seen s{logits[j], {}};
      for (const auto& c : *o.candidates) s.candidates.push_back(c.viewpoint);
      EXPECT_TRUE(seen.emplace(std::pair{o.episode->instr_id, *o.visited}, s).second) << "scored twice";
      if (force.empty()) continue;
      const auto& route = force.at(o.slot);
      const std::size_t step = o.visited->size() - 1;
      int action = o.stop_action();
      for (int k = 0; k < o.stop_action(); ++k)
        if (step + 1 < route.size() && s.candidates[static_cast<std::size_t>(k)] == route[step + 1])
          action = k;
      logits[j] = planners::Logits::Constant(o.stop_action() + 1, planners::kMaskedLogit);
      logits[j][action] = 0;
    }
  }
  void reorder(std::span<const std::size_t> parents) override { inner_.reorder(parents); }
  void end() override { inner_.end(); }

 private:
  planners::Scorer& inner_;
};

double log_softmax_at(const planners::Logits& logits, int k) {
  double top = logits.maxCoeff(), sum = 0;
  for (Eigen::Index i = 0; i < logits.size(); ++i) sum += std::exp(double(logits[i]) - top);
  return double(logits[k]) - top - std::log(sum);
}

TEST(BeamSearchFollower, ForkedSlotsGiveTheLogitsOfAFreshRunAlongEachRoute) {
  const auto& w = test::policy_world();
  auto follower = test::small_follower(w, 5);
  const auto batch = test::episodes(w.train, 4, 1);
  Recording searched(follower);
  const auto results =
      planners::BeamSearch(w.scans, searched, {.candidates = 5, .max_expansions = 40}, &w.features())
          .run(batch);
  ASSERT_EQ(results.size(), batch.size());
  std::size_t compared = 0, longest = 0;
  for (std::size_t c = 0; c < 5; ++c) {
    // Route c of every episode (its last one when it has fewer), walked by a fresh run of the same batch.
    Recording fresh(follower);
    for (const auto& r : results) {
      const auto start = w.scans.scan(r.scan).index(batch[fresh.force.size()].start());
      fresh.force.push_back(r.candidates.empty() ? std::vector<VertexId>{start}
                                                 : r.candidates[std::min(c, r.candidates.size() - 1)].path);
    }
    const auto walked = planners::Navigator(w.scans, fresh, {}, &w.features()).run(batch);
    for (std::size_t i = 0; i < batch.size(); ++i) {
      const auto& route = fresh.force[i];
      longest = std::max(longest, route.size());
      for (std::size_t t = 0; t < route.size(); ++t) {
        const std::pair key{batch[i].instr_id, std::vector<VertexId>(route.begin(), route.begin() + t + 1)};
        const auto& expected = fresh.seen.at(key);
        const auto it = searched.seen.find(key);
        ASSERT_NE(it, searched.seen.end()) << batch[i].instr_id << " step " << t;
        ASSERT_EQ(it->second.candidates, expected.candidates);
        ASSERT_EQ(it->second.logits.size(), expected.logits.size());
        for (Eigen::Index k = 0; k < expected.logits.size(); ++k)
          EXPECT_NEAR(it->second.logits[k], expected.logits[k], 1e-5) << batch[i].instr_id << " step " << t;
        ++compared;
        if (results[i].candidates.empty()) continue;
        // The route's listener log-probability of its action at step t.
        const auto& cand = results[i].candidates[std::min(c, results[i].candidates.size() - 1)];
        int action = static_cast<int>(expected.candidates.size());
        if (t + 1 < route.size())
          action = static_cast<int>(
              std::find(expected.candidates.begin(), expected.candidates.end(), route[t + 1]) -
              expected.candidates.begin());
        EXPECT_NEAR(cand.listener_log_probs.at(t), log_softmax_at(expected.logits, action), 1e-5);
      }
      if (!results[i].candidates.empty()) {
        EXPECT_EQ(results[i].candidates[std::min(c, results[i].candidates.size() - 1)].trajectory,
                  walked[i].trajectory);
      }
    }
  }
  EXPECT_GE(compared, 20u);
  EXPECT_GE(longest, 3u);  // some route moves at least twice
}

}  // namespace
}  // namespace avln::policy
