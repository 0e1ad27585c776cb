#include <fmt/format.h>
#include <unistd.h>

#include <avln/detail/json.hpp>
#include <avln/graph/io.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/training_run.hpp>
#include <chrono>
#include <fstream>
#include <sstream>

#include "training_mode_scope.hpp"

namespace avln::policy {
namespace {

namespace fs = std::filesystem;

// run.json last: a kill while an overwrite removes them leaves the old identity beside what remains,
// which a new run refuses without --overwrite (never an old checkpoint under a new run.json).
const char* const kRunFiles[] = {"log.jsonl", "checkpoint.pt", "best.pt", "best.json", "run.json"};

// Prepares the folder: refuses what the options do not allow, removes an overwritten run.
void prepare_dir(const RunOptions& o) {
  if (o.iterations < 0) throw Error(o.dir.string(), "iterations", "must not be negative");
  if (o.validate_every < 1) throw Error(o.dir.string(), "validate_every", "must be positive");
  if (o.report_every < 1) throw Error(o.dir.string(), "report_every", "must be positive");
  if (o.validation_batch < 1) throw Error(o.dir.string(), "validation_batch", "must be positive");
  const auto identity_file = o.dir / "run.json";
  if (fs::exists(identity_file)) {
    const std::string held = graph::read_text_file(identity_file);
    if (o.overwrite) {
      for (const char* name : kRunFiles) fs::remove(o.dir / name);
    } else if (held != o.identity) {
      throw Error(o.dir.string(), "run.json", "the folder holds another run (use --overwrite to replace it)");
    } else if (!o.resume) {
      throw Error(o.dir.string(), "run.json",
                  "the folder holds this run already (use --resume or --overwrite)");
    }
  } else if (o.resume) {
    throw Error(o.dir.string(), "run.json", "no run to resume");
  }
  if (o.resume && !o.overwrite && !fs::exists(o.dir / "checkpoint.pt"))
    throw Error(o.dir.string(), "checkpoint.pt", "the run has no checkpoint to resume from");
  fs::create_directories(o.dir);
  if (!fs::exists(identity_file)) graph::write_text_file_atomic(identity_file, o.identity);
}

// Keeps the complete lines of log.jsonl up to `iteration` (those after it belong to iterations the
// checkpoint does not hold; an unterminated last line is a report cut short), written atomically.
void truncate_log(const fs::path& log, long long iteration) {
  if (!fs::exists(log)) return;
  const std::string text = graph::read_text_file(log);
  std::string kept;
  simdjson::dom::parser parser;
  for (std::size_t b = 0, e; (e = text.find('\n', b)) != std::string::npos; b = e + 1) {
    const std::string line = text.substr(b, e - b);
    simdjson::dom::element doc;
    std::int64_t at = 0;
    if (parser.parse(line).get(doc) || doc["iteration"].get(at))
      throw Error(log.string(),
                  "line " + std::to_string(std::count(text.begin(), text.begin() + b, '\n') + 1),
                  "not a report line");
    if (at <= iteration) kept += line + '\n';
  }
  if (kept != text) graph::write_text_file_atomic(log, kept);
}

// Appends one whole line and flushes it (a crash leaves at most an unterminated last line).
void append_line(const fs::path& file, const std::string& line) {
  std::ofstream out(file, std::ios::binary | std::ios::app);
  out << line << std::flush;
  if (!out) throw Error(file.string(), "", "cannot append to the file");
}

// Rank 0's (or a lone process's) start: the folder prepared, the trainer resumed from checkpoint.pt (the
// log truncated to it, the best so far read back into `summary`) or the log of an overwritten run removed.
void start_run(Trainer& trainer, const RunOptions& o, RunSummary& summary, std::ostream& progress) {
  prepare_dir(o);
  const auto checkpoint = o.dir / "checkpoint.pt";
  const auto best_file = o.dir / "best.json";
  const auto log_file = o.dir / "log.jsonl";
  if (o.resume && !o.overwrite) {
    trainer.load_checkpoint(checkpoint);
    truncate_log(log_file, trainer.iteration());
    if (fs::exists(best_file)) {
      simdjson::dom::parser parser;
      const std::string text = graph::read_text_file(best_file);
      const auto obj = avln::detail::object<Error>(
          avln::detail::parse_json<Error>(parser, text, best_file.string()), best_file.string(), "");
      summary.best_iteration =
          avln::detail::integer<Error>(avln::detail::field<Error>(obj, "iteration", best_file.string(), ""),
                                       best_file.string(), "iteration");
      // Files written before the metric was named hold success_rate.
      const std::string key =
          avln::detail::has_field(obj, "metric")
              ? avln::detail::string<Error>(avln::detail::field<Error>(obj, "metric", best_file.string(), ""),
                                            best_file.string(), "metric")
              : std::string("success_rate");
      summary.best_score = avln::detail::number<Error>(
          avln::detail::field<Error>(obj, key.c_str(), best_file.string(), ""), best_file.string(), key);
    }
    if (o.progress_style != graph::ProgressStyle::quiet)
      progress << "resumed " << o.dir.string() << " at iteration " << trainer.iteration() << "\n";
  } else {
    fs::remove(log_file);
  }
}

// A file of this process's own in the system's temporary folder, removed on destruction.
struct ScratchFile {
  fs::path path = fs::temp_directory_path() / ("avln-rank-state-" + std::to_string(::getpid()) + ".pt");
  ~ScratchFile() {
    std::error_code ignored;
    fs::remove(path, ignored);
  }
};

// The start of a data-parallel run, on every rank: rank 0 (whose folder is ready and whose trainer is
// resumed or fresh) sends "start", the run's identity and its trainer's state; the others check the
// identity and load the state; every rank learns whether all could start. `failure` is rank 0's error
// when its own start failed (sent instead of "start"). Throws policy::Error on the ranks that cannot start
// and on every rank when one could not.
void start_ranks(Trainer& trainer, const ProcessGroup& group, const RunOptions& o,
                 const std::string& failure) {
  const int rank = group.rank();
  const std::string status =
      group.broadcast(failure.empty() ? "start" : "error " + failure, "the start of the run");
  if (rank == 0 && !failure.empty()) return;  // the caller rethrows its error
  if (status != "start")
    throw Error(o.dir.string(), "rank " + std::to_string(rank),
                "rank 0 could not start: " + status.substr(6));
  const std::string identity = group.broadcast(o.identity, "the run's identity");
  std::string state;
  ScratchFile scratch;
  if (rank == 0) {
    trainer.save_checkpoint(scratch.path);
    state = graph::read_text_file(scratch.path);
  }
  state = group.broadcast(state, "rank 0's model and optimizer state");
  std::string why;
  if (rank != 0 && identity != o.identity)
    why = "was started with another run than rank 0's (data, model or options differ)";
  if (rank != 0 && why.empty()) {
    try {
      graph::write_text_file_atomic(scratch.path, state);
      trainer.load_checkpoint(scratch.path);
    } catch (const std::exception& e) {
      why = std::string("cannot take rank 0's state: ") + e.what();
    }
  }
  std::vector<double> failed(static_cast<std::size_t>(group.size()), 0.0);
  failed[static_cast<std::size_t>(rank)] = why.empty() ? 0.0 : 1.0;
  group.sum(failed, "the start check");
  if (!why.empty()) throw Error(o.dir.string(), "rank " + std::to_string(rank), why);
  std::string ranks;
  for (std::size_t r = 0; r < failed.size(); ++r)
    if (failed[r] > 0) ranks += (ranks.empty() ? "" : ", ") + std::to_string(r);
  if (!ranks.empty())
    throw Error(o.dir.string(), "rank " + std::to_string(rank),
                "rank(s) " + ranks + " could not start the run (see their errors)");
}

// A rank other than 0: rank 0's state, then the steps in step with it; no file of the run is touched.
RunSummary follow_rank_0(Trainer& trainer, const ProcessGroup& group, const RunOptions& o) {
  start_ranks(trainer, group, o, "");
  const auto start = std::chrono::steady_clock::now();
  while (trainer.iteration() < o.iterations) trainer.step();
  group.barrier("the end of the run");
  RunSummary summary;
  summary.iterations = trainer.iteration();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace

std::vector<graph::EpisodeResult> run_follower(Follower& follower, const graph::ScanSet& scans,
                                               const planners::ObservationSource& observations,
                                               std::span<const graph::Episode> episodes, std::size_t batch,
                                               int max_steps) {
  const detail::TrainingModeScope evaluation(follower, false);
  planners::Navigator nav(scans, follower, {.choice = planners::Choice::argmax, .max_steps = max_steps},
                          &observations);
  return nav.run_all(episodes, batch);
}

RunSummary run_training(NavigationTrainer& trainer, const std::vector<ValidationSet>& validation,
                        const Validator& validator, const RunOptions& o, std::ostream& progress) {
  const SetValidator metrics = [&](const ValidationSet& set) {
    const auto score = validator(set, trainer.validate(set.episodes, o.validation_batch));
    return std::vector<Metric>{{"success_rate", "SR", score.success_rate}, {"spl", "SPL", score.spl}};
  };
  return run_training(static_cast<Trainer&>(trainer), validation, metrics, o, progress);
}

RunSummary run_training(Trainer& trainer, const std::vector<ValidationSet>& validation,
                        const SetValidator& validator, const RunOptions& o, std::ostream& progress) {
  const ProcessGroup* group = o.group && o.group->size() > 1 ? o.group : nullptr;
  trainer.set_process_group(group);
  if (group && group->rank() != 0) return follow_rank_0(trainer, *group, o);
  const auto checkpoint = o.dir / "checkpoint.pt";
  const auto best_file = o.dir / "best.json";
  RunSummary summary;
  const auto log_file = o.dir / "log.jsonl";
  try {
    start_run(trainer, o, summary, progress);
  } catch (const std::exception& e) {
    if (group) start_ranks(trainer, *group, o, e.what());
    throw;
  }
  if (group) start_ranks(trainer, *group, o, "");
  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  long long reported_at = trainer.iteration();
  IterationLosses sum;
  graph::Progress display(progress, o.progress_style, "iter", static_cast<std::size_t>(o.iterations), 0,
                          static_cast<std::size_t>(trainer.iteration()));
  while (trainer.iteration() < o.iterations) {
    const auto losses = trainer.step();
    sum.imitation += losses.imitation;
    sum.a2c += losses.a2c;
    sum.total += losses.total;
    sum.exploration_imitation += losses.exploration_imitation;
    sum.exploration_a2c += losses.exploration_a2c;
    const long long it = trainer.iteration();
    const bool validate = !validation.empty() && (it % o.validate_every == 0 || it == o.iterations);
    if (!validate && it % o.report_every != 0 && it != o.iterations) continue;

    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const double window = std::chrono::duration<double>(now - last_report).count();
    const auto n = static_cast<double>(it - reported_at);
    const double rate = n / std::max(window, 1e-9);
    avln::detail::JsonWriter line;
    line.raw("{").key("iteration").num(it).raw(", ");
    if (trainer.navigates())
      line.key("imitation").num(sum.imitation / n).raw(", ").key("a2c").num(sum.a2c / n).raw(", ");
    if (trainer.explores()) {
      line.key("exploration_imitation").num(sum.exploration_imitation / n).raw(", ");
      line.key("exploration_a2c").num(sum.exploration_a2c / n).raw(", ");
    }
    line.key("loss").num(sum.total / n).raw(", ");
    line.key("it_per_s").num(rate).raw(", ").key("elapsed_s").num(elapsed);
    std::string text = trainer.navigates()
                           ? fmt::format("il {:.4f}  a2c {:.4f}", sum.imitation / n, sum.a2c / n)
                           : fmt::format("loss {:.4f}", sum.total / n);
    if (trainer.explores())
      text += fmt::format("  exp il {:.4f}  exp a2c {:.4f}", sum.exploration_imitation / n,
                          sum.exploration_a2c / n);
    if (validate) {
      line.raw(", ").key("val").raw("{");
      for (std::size_t v = 0; v < validation.size(); ++v) {
        const auto metrics = validator(validation[v]);
        if (metrics.empty()) throw Error(o.dir.string(), validation[v].name, "the validator gave no metric");
        if (v) line.raw(", ");
        line.key(validation[v].name).raw("{");
        text += "  " + validation[v].name;
        for (std::size_t k = 0; k < metrics.size(); ++k) {
          line.key(metrics[k].key).num(metrics[k].value).raw(k + 1 < metrics.size() ? ", " : "}");
          text += fmt::format(" {} {:.3f}", metrics[k].label, metrics[k].value);
        }
        const auto& first = metrics.front();
        if (v == 0 && first.value > summary.best_score) {
          summary.best_score = first.value;
          summary.best_iteration = it;
          trainer.save_model(o.dir / "best.pt");
          avln::detail::JsonWriter best;
          best.raw("{").key("iteration").num(it).raw(", ").key("metric").str(first.key).raw(", ");
          best.key(first.key).num(first.value).raw("}\n");
          graph::write_text_file_atomic(best_file, best.take());
          text += " (best)";
        }
      }
      line.raw("}");
    }
    line.raw("}\n");
    append_line(log_file, line.take());  // before the checkpoint: a resume truncates what it lacks
    if (validate) trainer.save_checkpoint(checkpoint);
    // Validation results stay on screen; the other reports update the one progress line.
    if (validate && o.progress_style == graph::ProgressStyle::line)
      display.note(display.status(static_cast<std::size_t>(it), text));
    else
      display.update(static_cast<std::size_t>(it), text);
    sum = {};
    reported_at = it;
    last_report = std::chrono::steady_clock::now();
  }
  trainer.save_checkpoint(checkpoint);
  if (group) group->barrier("the end of the run");
  display.finish();
  summary.iterations = trainer.iteration();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace avln::policy
