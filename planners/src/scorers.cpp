#include <avln/planners/error.hpp>
#include <avln/planners/scorer.hpp>
#include <string>

namespace avln::planners {
namespace {

void check_slots(std::span<const StepObservation> observations, std::size_t slots) {
  for (const auto& obs : observations)
    if (obs.slot >= slots)
      throw Error("scorer", "slot " + std::to_string(obs.slot),
                  "beyond the " + std::to_string(slots) + " slots of the batch");
}

}  // namespace

std::uint64_t keyed_seed(std::uint64_t seed, std::string_view key) {
  std::uint64_t h =
      0xcbf29ce484222325ull;  // FNV-1a 64 of the key, mixed with the seed (splitmix64 finaliser)
  for (const char c : key) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  std::uint64_t z = h + seed * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

void Scorer::check_parents(std::span<const std::size_t> parents, std::size_t slots) {
  for (const auto p : parents)
    if (p >= slots)
      throw Error("scorer", "parent " + std::to_string(p),
                  "not one of the " + std::to_string(slots) + " current slots");
}

void TeacherScorer::begin(std::span<const graph::Episode> episodes) {
  for (const auto& episode : episodes)
    if (!episode.has_goal())
      throw Error("", "instr_id " + episode.instr_id, "the teacher scorer needs an episode with a goal");
  slots_ = episodes.size();
}

void TeacherScorer::score(std::span<const StepObservation> observations, std::vector<Logits>& logits) {
  check_slots(observations, slots_);
  logits.resize(observations.size());
  for (std::size_t j = 0; j < observations.size(); ++j) {
    const auto& obs = observations[j];
    logits[j] = Logits::Constant(obs.stop_action() + 1, kMaskedLogit);
    logits[j][obs.teacher_action] = 0.0f;
  }
}

void TeacherScorer::reorder(std::span<const std::size_t> parents) {
  check_parents(parents, slots_);
  slots_ = parents.size();
}

void UniformScorer::score(std::span<const StepObservation> observations, std::vector<Logits>& logits) {
  check_slots(observations, slots_);
  logits.resize(observations.size());
  for (std::size_t j = 0; j < observations.size(); ++j)
    logits[j] = Logits::Zero(observations[j].stop_action() + 1);
}

void UniformScorer::reorder(std::span<const std::size_t> parents) {
  check_parents(parents, slots_);
  slots_ = parents.size();
}

void RandomScorer::begin(std::span<const graph::Episode> episodes) {
  rngs_.clear();
  for (const auto& episode : episodes) rngs_.emplace_back(keyed_seed(seed_, episode.instr_id));
}

void RandomScorer::score(std::span<const StepObservation> observations, std::vector<Logits>& logits) {
  check_slots(observations, rngs_.size());
  logits.resize(observations.size());
  for (std::size_t j = 0; j < observations.size(); ++j) {
    auto& rng = rngs_[observations[j].slot];
    logits[j].resize(observations[j].stop_action() + 1);
    for (auto& x : logits[j]) x = static_cast<float>(uniform01(rng));
  }
}

void RandomScorer::reorder(std::span<const std::size_t> parents) {
  check_parents(parents, rngs_.size());
  std::vector<std::mt19937_64> next;
  next.reserve(parents.size());
  for (const auto p : parents) next.push_back(rngs_[p]);
  rngs_ = std::move(next);
}

}  // namespace avln::planners
