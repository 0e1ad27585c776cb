// Ranking the routes a beam search found (EnvDrop's `train.py` beam evaluation, docs/agent.md 7.3):
// score = alpha * mean speaker log-probability per token + (1 - alpha) * mean listener log-probability
// per action. alpha = 0 is the listener's own ranking, alpha = 1 the speaker's.
// Usage: avln::planners::rescore(result, speaker, episode);
//        auto pick = avln::planners::choose(result, 0.3);
//        auto best = avln::planners::sweep_alpha(val_results, val_success);  // best.alpha, best.success_rate
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <avln/planners/beam_search.hpp>
#include <avln/planners/route_scorer.hpp>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace avln::planners {

// alpha * speaker_mean + (1 - alpha) * listener_mean(); the speaker term is left out at alpha = 0.
// Throws planners::Error for alpha outside [0, 1], or alpha > 0 on a candidate without a speaker score.
double combined_score(const BeamCandidate& candidate, double alpha);

// The candidate of the highest combined score (the first found on a tie); nullopt without candidates.
std::optional<std::size_t> choose(const BeamResult& result, double alpha);

// Fills every candidate's speaker_mean with `speaker`'s scores of their paths (one call per episode).
// Throws planners::Error naming the episode when the speaker returns another number of scores or a
// NaN.
void rescore(BeamResult& result, RouteScorer& speaker, const graph::Episode& episode);

struct AlphaChoice {
  double alpha = 0;
  double success_rate = 0;  // of the chosen candidates at that alpha (an episode without candidates fails)
};

// The alpha of 0, 0.01, ..., 1 whose choices succeed most often over `results` (the smaller alpha on a
// tie). success[i][c] says whether candidate c of results[i] succeeds. Throws planners::Error when the
// sizes disagree or when a result has no speaker scores (rescore()).
AlphaChoice sweep_alpha(std::span<const BeamResult> results, std::span<const std::vector<bool>> success);
// The same with success = end distance < success_distance (the evaluator's SR rule, metres).
AlphaChoice sweep_alpha(std::span<const BeamResult> results,
                        std::span<const std::vector<double>> end_distances, double success_distance = 3.0);

}  // namespace avln::planners
