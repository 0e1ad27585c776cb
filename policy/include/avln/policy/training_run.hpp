// A training run in a folder: iterations of a policy::Trainer (the follower's, the active agent's) with
// progress on a stream, one JSON line per report appended to log.jsonl (whole lines, flushed), validation
// every N iterations on each validation set, the latest checkpoint (checkpoint.pt, resumable, written after
// the report line of its iteration) and the best model by success rate (best.pt, Trainer::save_model);
// checkpoints and run.json are written atomically. A folder holding a different run is refused unless
// overwriting. Resuming loads checkpoint.pt and drops the log lines of later iterations (and a cut-short last
// line), so the log then reads as if the run had not been interrupted. Lifetimes and threads: nothing is kept
// after a call returns; one run per folder at a time (two processes training into one folder corrupt each
// other's files). Usage: avln::policy::run_training(trainer, {{"val_seen", episodes}}, validator,
//                                   {.dir = "runs/a", .iterations = 2000, .identity = json}, std::cout);
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/trajectory.hpp>
#include <avln/graph/progress.hpp>
#include <avln/policy/process_group.hpp>
#include <avln/policy/trainer.hpp>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace avln::policy {

struct ValidationSet {
  std::string name;
  std::vector<graph::Episode> episodes;
};

struct ValidationScore {
  double success_rate = 0;
  double spl = 0;
};

// Scores the argmax trajectories of one validation set (e.g. with evaluation::Evaluator).
using Validator =
    std::function<ValidationScore(const ValidationSet&, const std::vector<graph::EpisodeResult>&)>;

// One validation figure: its log key ("success_rate", "bleu"), its screen label ("SR", "BLEU").
struct Metric {
  std::string key, label;
  double value = 0;
};
// The figures of a model on one validation set; the first one picks best.pt (higher is better).
using SetValidator = std::function<std::vector<Metric>(const ValidationSet&)>;

struct RunOptions {
  std::filesystem::path dir;
  long long iterations = 1000;     // total, counting those of a resumed run
  long long validate_every = 100;  // >= 1 (and at the last iteration)
  long long report_every = 10;     // >= 1 (and at every validation and the last iteration)
  std::size_t validation_batch = 64;
  bool resume = false;
  bool overwrite = false;
  std::string identity;  // JSON naming what defines the run (data, model, options), kept as run.json
  // How `progress` shows the reports: log lines, one line rewritten in place (a terminal), or nothing.
  graph::ProgressStyle progress_style = graph::ProgressStyle::log;
  // Data-parallel training (process_group.hpp); null: this process alone. Rank 0 does all of the above;
  // the other ranks touch no file of the folder: they take rank 0's model, optimizer and data order at
  // the start (resumed or not), check that they were started with the same identity, and train their
  // shards in step with rank 0.
  const ProcessGroup* group = nullptr;
};

struct RunSummary {
  long long iterations = 0;
  long long best_iteration = -1;
  double best_score = -1;  // the first metric on the first validation set (SR for navigation)
  double seconds = 0;      // of this invocation
};

// Throws policy::Error naming the folder when it holds another run (or any run, without resume or
// overwrite), when resuming without run.json or without checkpoint.pt, or for validate_every,
// report_every or validation_batch below 1. Best = highest first metric on the first validation set,
// kept in best.json as {"iteration", "metric": its key, <key>: its value}.
RunSummary run_training(Trainer& trainer, const std::vector<ValidationSet>& validation,
                        const SetValidator& validator, const RunOptions& options, std::ostream& progress);
// A navigating model: the metrics are the validator's SR ("success_rate") and SPL ("spl") of the
// trainer's argmax trajectories (in batches of options.validation_batch).
RunSummary run_training(NavigationTrainer& trainer, const std::vector<ValidationSet>& validation,
                        const Validator& validator, const RunOptions& options, std::ostream& progress);

// The argmax trajectories of the follower on `episodes` (evaluation mode; the follower's mode is
// restored afterwards, exceptions included).
std::vector<graph::EpisodeResult> run_follower(Follower& follower, const graph::ScanSet& scans,
                                               const planners::ObservationSource& observations,
                                               std::span<const graph::Episode> episodes, std::size_t batch,
                                               int max_steps = 35);

}  // namespace avln::policy
