// The follower jobs behind `avln train follower` and `avln run`, shared with `avln demo`.
// Usage: avln::cli::train_follower(options);  auto summary = avln::cli::run_checkpoint(run_options);
#pragma once

#include <avln/evaluation/evaluator.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "data_parallel_options.hpp"

namespace avln::cli {

struct TrainCliOptions {
  std::string data;
  std::vector<std::string> train, val;
  std::string out;
  std::string init;  // a follower checkpoint to start from (its sizes, vocabulary and observations)
  std::vector<std::string> augment;  // back-translated R2R files, alternated with --train batches
  double augment_ml_weight = 0.6;
  std::string augment_speaker;  // a speaker checkpoint: --augment's instructions written on the fly
  long long iters = 2000;
  int batch = 16;
  std::uint64_t seed = 1;
  bool resume = false, overwrite = false;
  std::string feedback = "teacher";  // mix lost SR at the budgets measured (docs/results.md)
  double ml_weight = 0.2;
  std::string reward = "paper";
  double lr = 3e-4;
  long long val_every = 200;
  int threads = 1;
  bool reproducible_threads = false;  // --reproducible-threads (thread_options.hpp)
  int hidden = 256, embedding = 128;
  std::size_t min_count = 5, object_min_count = 5;
  bool quiet = false;                 // no progress, no summary lines
  std::string view_encoding = "bag";  // policy::ViewEncoding name
  bool graph_features = true;
  double feature_dropout = 0.4, environment_dropout = 0.0;
  int max_steps = 35;
  std::string variant = "auto";  // validation id rules (evaluation::resolve_variant)
  double dropout = 0.5;          // the follower's own dropout (FollowerConfig::dropout)
  DataParallelCliOptions parallel;
};

// The released notebook's entropy-gate thresholds for navigation steps 0-6, then 3.0 (never exceeded).
inline constexpr const char* kReleasedEntropyThresholds = "0.456,0.485,0.493,0.584,0.574,0.418,0.675,3.0...";

struct RunCliOptions {
  std::string checkpoint, data, episodes, out;
  std::size_t batch = 64;
  int threads = 1;
  bool reproducible_threads = false;  // --reproducible-threads (thread_options.hpp)
  int max_steps = 35;
  std::string variant = "auto";  // or "mp" / "envdrop": the evaluation id rules of the summary
  bool overwrite = false;        // replace existing --out / --stats files
  std::string shard;             // "I/N": only that shard of the episodes (shard.hpp); empty: all
  // Exploration (planners::ActiveNavigator); empty: the plain navigator.
  std::string explore;
  int explore_steps = 4;
  std::string mover = "lazy";
  std::string thresholds = kReleasedEntropyThresholds;
  bool drop_stop_step_exploration = false;
  std::string stats;  // STATS.json
  // Beam search (planners::BeamSearch): candidates per episode; 0 when --beam is not given.
  int beam = 0;
  bool beam_given = false;
  std::string candidates_out;  // CANDIDATES.json: every route the search found
  // Speaker rescoring of the beam's routes: alpha * speaker + (1 - alpha) * listener.
  std::string speaker;  // SPEAKER.pt
  double alpha = 0.5;   // EnvDrop's default; read only with --speaker
  bool alpha_given = false;
  std::string alpha_from;  // VAL.json: sweep alpha there (best SR) instead
  std::string alpha_out;   // ALPHA.json: the alpha used, and its validation SR when swept
};

// Trains into o.out, printing progress; throws avln::Error on bad input.
void train_follower(const TrainCliOptions& o);
// Runs a follower or active-agent checkpoint on o.episodes, writes o.out; the summary when every
// episode has a goal.
std::optional<evaluation::Summary> run_checkpoint(const RunCliOptions& o);

}  // namespace avln::cli
