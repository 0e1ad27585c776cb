// Shared pieces of the policy tests: a cheap deterministic observation source, a small follower and
// a few real val_seen episodes.
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/tokenizer.hpp>
#include <avln/graph/panorama.hpp>
#include <avln/planners/observation_source.hpp>
#include <avln/policy/follower.hpp>
#include <set>

#include "test_data.hpp"

namespace avln::test {

// Visual part: `visual` pseudo-random floats per (viewpoint, view) from a hash; then the angle feature.
class HashObservations final : public planners::ObservationSource {
 public:
  explicit HashObservations(int visual, std::set<std::string> missing_scans = {})
      : visual_(visual), missing_(std::move(missing_scans)) {}
  int feature_size() const override { return visual_ + graph::kAngleFeatureSize; }
  bool has(const graph::Scan& scan, graph::VertexId) const override { return !missing_.count(scan.name()); }
  void fill(planners::StepObservation& obs) const override {
    const int f = feature_size();
    const double base = graph::view_heading(obs.view_index);
    obs.panorama.resize(graph::kViewCount, f);
    for (int i = 0; i < graph::kViewCount; ++i) {
      visual_row(obs.scan->viewpoint_id(obs.viewpoint), i, obs.panorama.row(i).data());
      const auto a = graph::angle_feature(graph::view_heading(i) - base, graph::view_elevation(i));
      std::copy(a.begin(), a.end(), obs.panorama.row(i).data() + visual_);
    }
    const auto& cands = *obs.candidates;
    obs.candidate_features = planners::FeatureMatrix::Zero(static_cast<long>(cands.size()) + 1, f);
    for (std::size_t k = 0; k < cands.size(); ++k) {
      obs.candidate_features.row(k).head(visual_) = obs.panorama.row(cands[k].point_id).head(visual_);
      const auto a = graph::angle_feature(cands[k].heading, cands[k].elevation);
      std::copy(a.begin(), a.end(), obs.candidate_features.row(k).data() + visual_);
    }
  }

 private:
  void visual_row(const std::string& viewpoint, int view, float* out) const {
    std::uint64_t h =
        std::hash<std::string>{}(viewpoint) ^ (0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(view + 1));
    for (int d = 0; d < visual_; ++d) {
      h ^= h >> 33;
      h *= 0xff51afd7ed558ccdull;
      h ^= h >> 29;
      out[d] = static_cast<float>(h % 1000) / 1000.0f;
    }
  }
  int visual_;
  std::set<std::string> missing_;
};

inline const graph::Dataset& val_seen_dataset() {
  static const auto data = graph::Dataset::load(data_dir() / "R2R" / "R2R_val_seen.json");
  return data;
}

inline std::vector<graph::Episode> val_seen_episodes(std::size_t n, std::size_t offset = 0) {
  const auto& all = val_seen_dataset().episodes();
  return {all.begin() + static_cast<long>(offset), all.begin() + static_cast<long>(offset + n)};
}

inline const graph::Vocabulary& val_seen_vocabulary() {
  static const auto vocab = graph::Vocabulary::build({&val_seen_dataset()}, 5);
  return vocab;
}

inline policy::InstructionEncoder encoder(const graph::Vocabulary& vocab, std::size_t max_length) {
  return [&vocab, max_length](const std::string& text) {
    const auto ids = vocab.encode(text, max_length);
    return ids ? std::vector<std::int64_t>(ids->begin(), ids->end()) : std::vector<std::int64_t>{};
  };
}

inline policy::FollowerConfig small_config(int feature_size, int hidden = 32) {
  policy::FollowerConfig c;
  c.vocabulary = val_seen_vocabulary().tokens();
  c.feature_size = feature_size;
  c.word_embedding = 16;
  c.hidden = hidden;
  c.action_embedding = 8;
  c.max_instruction_length = 40;
  return c;
}

inline policy::Follower small_follower(int feature_size, std::uint64_t seed = 1, int hidden = 32) {
  auto c = small_config(feature_size, hidden);
  return policy::Follower(
      c, encoder(val_seen_vocabulary(), static_cast<std::size_t>(c.max_instruction_length)), seed);
}

}  // namespace avln::test
