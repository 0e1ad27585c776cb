// On-the-fly back-translation, EnvDrop's recipe (docs/agent.md 7.2): each augmented batch gets one
// environmental-dropout mask over the object-word columns; the speaker writes each episode's
// instruction for the shortest path from its start to its goal, seeing the masked features, and the
// follower trains on those instructions with the same mask (Follower::set_batch_mask).
// Usage: avln::policy::BackTranslation bt{.speaker = &speaker, .observations = speaker_features.get()};
//        avln::policy::FollowerTrainer t(follower, scans, features, train, options,
//                                        {.episodes = routes, .speaker = bt});
//        auto written = avln::policy::back_translate(bt, scans, batch, mask);  // what a batch trains on
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/planners/observation_source.hpp>
#include <avln/policy/follower.hpp>
#include <avln/policy/speaker.hpp>
#include <span>
#include <string>
#include <vector>

namespace avln::policy {

// The speaker of on-the-fly back-translation and the observations it reads (of its own spec; the
// object-word columns must be the follower's). The referenced objects must outlive their users.
struct BackTranslation {
  Speaker* speaker = nullptr;  // null: none (offline augmentation)
  const planners::ObservationSource* observations = nullptr;
  int max_words = 120;  // EnvDrop's cap
};

// The episodes with their instructions replaced by the speaker's: greedy words (<UNK> banned, at
// least one, at most max_words) for the shortest path from each episode's start to its goal, every
// panorama and action row's visual columns multiplied by `mask` (one factor per column), in evaluation
// mode (the speaker's mode is restored). The text is the speaker's words joined by spaces, which the
// follower's encoder reads back into the same ids when the two share a vocabulary.
// Throws policy::Error for an episode without a goal or observations, or a mask of another size.
std::vector<graph::Episode> back_translate(const BackTranslation& translation, const graph::ScanSet& scans,
                                           std::span<const graph::Episode> episodes,
                                           std::span<const float> mask);

// Throws policy::Error naming `source` unless `speaker` can write for a follower of `follower`: the
// same vocabulary (the generated ids are the follower's) and the same object-word columns (the mask is
// shared).
void check_back_translation(const Speaker& speaker, const FollowerConfig& follower,
                            const std::string& source);

}  // namespace avln::policy
