// Shared pieces of the policy tests, built with the production code: a small synthetic world (written
// to a folder of this process), its object observations from an ObservationSpec, the instruction
// vocabulary and encoder, small followers and speakers, observations that can be broken mid-rollout; and the
// real-data counterparts for the few real tests.
// Usage: const auto& w = avln::test::policy_world();  auto f = avln::test::small_follower(w);
//        avln::planners::Navigator nav(w.scans, f, {}, w.features());
#pragma once

#include <unistd.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/tokenizer.hpp>
#include <avln/policy/follower.hpp>
#include <avln/policy/instruction_encoder.hpp>
#include <avln/policy/observation_spec.hpp>
#include <avln/policy/speaker.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <memory>
#include <string>
#include <vector>

#include "test_data.hpp"

namespace avln::test {

// Observations, vocabulary and episodes of one data folder (synthetic or real).
struct PolicyData {
  std::filesystem::path dir;
  graph::ScanSet scans;
  std::vector<graph::Episode> train, val;  // val: val_seen
  std::shared_ptr<const graph::Vocabulary> vocabulary;
  policy::ObservationSpec spec;
  policy::BuiltObservations observations;
  const planners::ObservationSource& features() const { return *observations.features; }
  ~PolicyData() {
    std::error_code ignored;
    if (dir.string().find("policy-world-") != std::string::npos) std::filesystem::remove_all(dir, ignored);
  }
};

inline std::vector<graph::Episode> load_episodes(const std::filesystem::path& file,
                                                 const graph::ScanSet& scans) {
  const auto dataset = graph::Dataset::load(file);
  std::vector<graph::Episode> out;
  for (const auto& e : dataset.episodes())
    if (scans.contains(e.scan)) out.push_back(e);
  return out;
}

// Three houses (two for training and val_seen), a few dozen training instructions; the object
// vocabulary of the training houses, l1 area fractions (the CLI's encoding).
inline const PolicyData& policy_world() {
  static const PolicyData data = [] {
    graph::SyntheticWorldOptions o;
    o.seed = 11;
    o.houses = 3;
    o.unseen_houses = 1;
    o.train_paths_per_house = 6;
    o.val_seen_paths_per_house = 3;
    o.val_unseen_paths_per_house = 1;
    o.test_paths_per_house = 1;
    o.min_rooms = 5;
    o.max_rooms = 6;
    const auto world = graph::SyntheticWorld::generate(o);
    const auto dir = temp_dir("policy-world-" + std::to_string(::getpid()));
    world.write(dir);
    auto scans = graph::ScanSet::load(dir / "connectivity");
    auto train = load_episodes(dir / "R2R" / "R2R_train.json", scans);
    auto val = load_episodes(dir / "R2R" / "R2R_val_seen.json", scans);
    const auto dataset = graph::Dataset::load(dir / "R2R" / "R2R_train.json");
    auto vocabulary = std::make_shared<const graph::Vocabulary>(graph::Vocabulary::build({&dataset}, 1));
    auto spec = policy::ObservationSpec::from_data(dir / "BBox", scans, world.train_scans(), 1);
    auto observations = policy::build_observations(spec, dir / "BBox", scans);
    return PolicyData{dir,
                      std::move(scans),
                      std::move(train),
                      std::move(val),
                      std::move(vocabulary),
                      std::move(spec),
                      std::move(observations)};
  }();
  return data;
}

// The real data of one val_seen scan: its episodes (train = val = those), the vocabulary of
// val_seen, the object observations of that scan. Call after AVLN_REQUIRE_DATA().
inline const PolicyData& real_policy_data() {
  static const PolicyData data = [] {
    const auto dir = data_dir();
    const auto val_seen = graph::Dataset::load(dir / "R2R" / "R2R_val_seen.json");
    const std::string scan = val_seen.episodes().front().scan;
    auto scans = graph::ScanSet::from_scans({real_scans().scan(scan)}, 1);
    auto episodes = load_episodes(dir / "R2R" / "R2R_val_seen.json", scans);
    auto vocabulary = std::make_shared<const graph::Vocabulary>(graph::Vocabulary::build({&val_seen}, 5));
    auto spec = policy::ObservationSpec::from_data(dir / "BBox", scans, {scan}, 1);
    auto observations = policy::build_observations(spec, dir / "BBox", scans);
    return PolicyData{dir,
                      std::move(scans),
                      episodes,
                      episodes,
                      std::move(vocabulary),
                      std::move(spec),
                      std::move(observations)};
  }();
  return data;
}

inline policy::FollowerConfig small_config(const PolicyData& d, int hidden = 32) {
  policy::FollowerConfig c;
  c.vocabulary = d.vocabulary->tokens();
  c.feature_size = d.features().feature_size();
  c.word_embedding = 16;
  c.hidden = hidden;
  c.action_embedding = 8;
  c.max_instruction_length = 40;
  c.observations = d.spec;
  return c;
}

inline policy::SpeakerConfig small_speaker_config(const PolicyData& d) {
  policy::SpeakerConfig c;
  c.vocabulary = d.vocabulary->tokens();
  c.feature_size = d.features().feature_size();
  c.word_embedding = 16;
  c.hidden = 32;
  c.max_instruction_length = 40;
  c.observations = d.spec;
  return c;
}

inline policy::InstructionEncoder encoder(const PolicyData& d) {
  return policy::vocabulary_encoder(d.vocabulary, 40);
}

inline policy::Follower small_follower(const PolicyData& d, std::uint64_t seed = 1, int hidden = 32) {
  return policy::Follower(small_config(d, hidden), encoder(d), seed);
}

// Features of the wrong width while `broken` is set (the follower rejects them mid-rollout).
class BreakableObservations final : public planners::ObservationSource {
 public:
  explicit BreakableObservations(const planners::ObservationSource& inner) : inner_(inner) {}
  bool broken = false;
  int feature_size() const override { return inner_.feature_size(); }
  bool has(const graph::Scan& scan, graph::VertexId v) const override { return inner_.has(scan, v); }
  void fill(planners::StepObservation& obs) const override {
    inner_.fill(obs);
    if (broken) obs.panorama.conservativeResize(obs.panorama.rows(), obs.panorama.cols() - 1);
  }

 private:
  const planners::ObservationSource& inner_;
};

// The first n episodes from `offset` (wrapping around).
inline std::vector<graph::Episode> episodes(const std::vector<graph::Episode>& all, std::size_t n,
                                            std::size_t offset = 0) {
  std::vector<graph::Episode> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(all[(offset + i) % all.size()]);
  return out;
}

}  // namespace avln::test
