#include <avln/planners/error.hpp>
#include <avln/planners/scorer.hpp>

namespace avln::planners {

void TeacherScorer::begin(std::span<const graph::Episode> episodes) {
  for (const auto& episode : episodes)
    if (!episode.has_goal())
      throw Error(episode.instr_id, "goal", "the teacher scorer needs an episode with a goal");
}

void TeacherScorer::score(std::span<const StepObservation> observations, std::vector<Logits>& logits) {
  logits.resize(observations.size());
  for (std::size_t j = 0; j < observations.size(); ++j) {
    const auto& obs = observations[j];
    logits[j] = Logits::Constant(obs.stop_action() + 1, kMaskedLogit);
    logits[j][obs.teacher_action] = 0.0f;
  }
}

void UniformScorer::score(std::span<const StepObservation> observations, std::vector<Logits>& logits) {
  logits.resize(observations.size());
  for (std::size_t j = 0; j < observations.size(); ++j)
    logits[j] = Logits::Zero(observations[j].stop_action() + 1);
}

void RandomScorer::score(std::span<const StepObservation> observations, std::vector<Logits>& logits) {
  logits.resize(observations.size());
  for (std::size_t j = 0; j < observations.size(); ++j) {
    logits[j].resize(observations[j].stop_action() + 1);
    for (auto& x : logits[j]) x = static_cast<float>(uniform01(rng_));
  }
}

}  // namespace avln::planners
