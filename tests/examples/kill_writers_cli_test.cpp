// Writers killed mid-way: every kind of output (results of `baseline` and `run`, per-item metrics of
// `eval`, routes, spoken routes, the feature cache, checkpoints and the log of `train`, pictures of
// `draw` and `plot`, the HTML report, a synthetic world) is first written in an old version, then
// rewritten with --overwrite into a different new one while SIGKILL lands at deterministic points of
// its writes: while a file's temporary is half written, when it is complete but not yet renamed, and
// just after the rename (tests/support/kill_shim.cpp, an LD_PRELOAD library, counts the commits of the
// reference run and kills the K-th). After each kill every output path holds exactly its old bytes or
// the complete new bytes of the uninterrupted reference run (its commits recorded by the shim), or is
// still absent; never a part.
//
// What may stay behind: the temporary of the file being written when the kill landed
// (`<name>.tmp<digits>`, graph::AtomicFile), which the dead process cannot remove. No later run removes
// it either (a temporary's name cannot tell a dead writer's from a live one's); nothing reads it, and a
// rerun writes the complete outputs beside it. A training run folder is replaced as a unit: --overwrite
// removes the old run's files first (a new run.json beside an old checkpoint would resume the wrong
// run), so its files are absent or the new run's. The report's pictures are written before index.html,
// so a report killed mid-way shows the old page with some new pictures, each picture whole.
//
// log.jsonl is appended, one whole line per write, flushed: a kill leaves complete lines and at most one
// cut-short last line, which a resume drops with the lines after the checkpoint (training_run.hpp).
// The rules: docs/conventions.md 10.3.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/features/feature_tsv.hpp>
#include <avln/graph/io.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "small_follower.hpp"
#include "small_speaker.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

namespace avln::test {
namespace {

namespace fs = std::filesystem;

using Files = std::map<fs::path, std::string>;  // path -> bytes

// The pattern of graph::AtomicFile's temporaries: "<name>.tmp<digits>".
bool is_temporary(const fs::path& file) {
  const auto name = file.filename().string();
  const auto at = name.rfind(".tmp");
  if (at == std::string::npos || at + 4 == name.size()) return false;
  return std::all_of(name.begin() + static_cast<long>(at) + 4, name.end(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

bool is_log(const fs::path& file) { return file.filename() == "log.jsonl"; }

// The bytes of a file as stored (read_text_file would inflate a gzip file).
std::string raw_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every regular file under `dir`.
Files all_files(const fs::path& dir) {
  Files files;
  if (!fs::exists(dir)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file()) files[entry.path()] = raw_bytes(entry.path());
  return files;
}

// The files under `dir` that are neither temporaries nor logs: the outputs.
Files outputs(const fs::path& dir) {
  Files files = all_files(dir);
  std::erase_if(files, [](const auto& f) { return is_temporary(f.first) || is_log(f.first); });
  return files;
}

std::vector<fs::path> temporaries(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& [path, bytes] : all_files(dir))
    if (is_temporary(path)) found.push_back(path);
  return found;
}

// `dir` holding exactly `files` (the old version), nothing else.
void restore(const fs::path& dir, const Files& files) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [path, bytes] : files) write_file(path, bytes);
}

struct Commit {
  fs::path path;
  std::string bytes;
};

// The commits of a run recorded by the shim (AVLN_KILL_RECORD), in order: entry K-1 is commit K.
std::vector<Commit> read_record(const fs::path& record) {
  std::vector<Commit> commits;
  std::istringstream index(fs::exists(record / "index") ? raw_bytes(record / "index") : "");
  for (std::string line; std::getline(index, line);) {
    const auto tab = line.find('\t');
    EXPECT_EQ(std::stoul(line.substr(0, tab)), commits.size() + 1) << line;
    commits.push_back({line.substr(tab + 1), raw_bytes(record / line.substr(0, tab))});
  }
  return commits;
}

CliResult run_shimmed(const std::vector<std::string>& args, const std::string& setting) {
  return run_cli(args, {std::string("LD_PRELOAD=") + AVLN_KILL_SHIM, setting});
}

// The "iteration" of each line of a log (-1 for a line that is not a report).
std::vector<long long> log_iterations(const std::string& text) {
  std::vector<long long> at;
  for (std::size_t b = 0, e; (e = text.find('\n', b)) != std::string::npos; b = e + 1) {
    const auto line = text.substr(b, e - b);
    const auto key = line.find("{\"iteration\": ");
    at.push_back(key == 0 ? std::stoll(line.substr(14)) : -1);
  }
  return at;
}

struct Case {
  std::string name;
  fs::path dir;                       // every output of the command is under it, and nothing else
  std::vector<std::string> old_args;  // writes the old version
  std::vector<std::string> new_args;  // writes a different new version (--overwrite is added)
  // Kill at the first commit of each of these file names; empty: at up to three commits spread over
  // the run (the first, the middle, the last).
  std::vector<std::string> targets;
  bool run_folder = false;  // a training run folder: --overwrite removes the old run's files first
};

// A command whose outputs are files under `dir`, killed at commits spread over its run.
Case files_case(std::string name, fs::path dir, std::vector<std::string> old_args,
                std::vector<std::string> new_args) {
  return {.name = std::move(name),
          .dir = std::move(dir),
          .old_args = std::move(old_args),
          .new_args = std::move(new_args),
          .targets = {},
          .run_folder = false};
}

// The commits to kill at (1-based).
std::vector<std::size_t> kill_points(const Case& c, const std::vector<Commit>& commits) {
  std::vector<std::size_t> at;
  if (c.targets.empty()) {
    for (const std::size_t k : {std::size_t{1}, (commits.size() + 1) / 2, commits.size()})
      if (std::find(at.begin(), at.end(), k) == at.end()) at.push_back(k);
    return at;
  }
  for (const auto& name : c.targets) {
    const auto it = std::find_if(commits.begin(), commits.end(),
                                 [&](const Commit& m) { return m.path.filename() == name; });
    EXPECT_NE(it, commits.end()) << c.name << ": nothing named " << name << " was committed";
    if (it != commits.end()) at.push_back(static_cast<std::size_t>(it - commits.begin()) + 1);
  }
  return at;
}

// The outputs expected after a kill at commit `k`, in `phase`: the old files (none of a run folder)
// with the commits before k (up to k once renamed) applied.
Files expected_after(const Case& c, const Files& old, const std::vector<Commit>& commits, std::size_t k,
                     const std::string& phase) {
  Files expected = c.run_folder ? Files{} : old;
  const std::size_t applied = phase == "renamed" ? k : k - 1;
  for (std::size_t i = 0; i < applied; ++i)
    if (!is_log(commits[i].path)) expected[commits[i].path] = commits[i].bytes;
  return expected;
}

void expect_same_files(const Files& expected, const Files& actual, const std::string& where) {
  for (const auto& [path, bytes] : expected) {
    const auto it = actual.find(path);
    if (it == actual.end()) {
      ADD_FAILURE() << where << ": missing " << path;
    } else if (it->second != bytes) {
      ADD_FAILURE() << where << ": " << path << " holds " << it->second.size()
                    << " bytes, not the expected version (" << bytes.size() << " bytes)";
    }
  }
  for (const auto& [path, bytes] : actual)
    if (!expected.count(path)) ADD_FAILURE() << where << ": unexpected " << path;
}

// What the log holds after a kill at a commit: whole report lines, a prefix of the reference's.
void expect_whole_log_prefix(const fs::path& log, const std::vector<long long>& reference,
                             const std::string& where) {
  if (!fs::exists(log)) return;
  const auto text = raw_bytes(log);
  EXPECT_TRUE(text.empty() || text.back() == '\n') << where << ": a cut-short log line";
  const auto at = log_iterations(text);
  ASSERT_LE(at.size(), reference.size()) << where;
  EXPECT_TRUE(std::equal(at.begin(), at.end(), reference.begin())) << where << ": log lines";
}

void expect_kills_leave_old_or_new(Case c) {
  SCOPED_TRACE(c.name);
  c.new_args.push_back("--overwrite");
  fs::remove_all(c.dir);
  const auto first = run_cli(c.old_args);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const Files snapshot = all_files(c.dir);  // restored before each kill, logs included
  const Files old = outputs(c.dir);
  ASSERT_FALSE(old.empty());

  // The reference: the new version, uninterrupted, every commit recorded.
  const auto record = temp_dir("kill_writers_record_" + c.name);
  const auto reference = run_shimmed(c.new_args, "AVLN_KILL_RECORD=" + record.string());
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  const auto commits = read_record(record);
  ASSERT_FALSE(commits.empty());
  const Files fresh = outputs(c.dir);
  EXPECT_TRUE(temporaries(c.dir).empty());
  // Every output the run wrote is its last commit (an atomic writer); the others are old files that the
  // new version does not write (a folder output, e.g. a world of other houses, is not emptied first).
  Files last;
  for (const auto& m : commits) last[m.path] = m.bytes;
  for (const auto& [path, bytes] : fresh) {
    const auto it = last.find(path);
    if (it != last.end()) {
      EXPECT_TRUE(it->second == bytes) << path << " was written again after its last commit";
    } else {
      EXPECT_TRUE(old.count(path) && old.at(path) == bytes) << path << " was not written atomically";
    }
  }
  EXPECT_TRUE(old != fresh) << "the new version must differ from the old one";
  const auto reference_log = fs::exists(c.dir / "log.jsonl") ? log_iterations(raw_bytes(c.dir / "log.jsonl"))
                                                             : std::vector<long long>{};

  for (const std::size_t k : kill_points(c, commits)) {
    for (const std::string phase : {"write", "rename", "renamed"}) {
      const auto where = c.name + ": killed at commit " + std::to_string(k) + " (" +
                         commits[k - 1].path.filename().string() + ", " + phase + ")";
      restore(c.dir, snapshot);
      const auto killed = run_shimmed(c.new_args, "AVLN_KILL_AT=" + std::to_string(k) + ":" + phase);
      EXPECT_EQ(killed.exit_code, 137) << where << "\n" << killed.err;
      expect_same_files(expected_after(c, old, commits, k, phase), outputs(c.dir), where);
      const auto left = temporaries(c.dir);
      if (phase == "renamed") {
        EXPECT_TRUE(left.empty()) << where << ": " << (left.empty() ? fs::path() : left.front());
      } else {
        ASSERT_EQ(left.size(), 1u) << where;
        const auto& target = commits[k - 1];
        EXPECT_EQ(left.front().parent_path(), target.path.parent_path()) << where;
        EXPECT_EQ(left.front().filename().string().rfind(target.path.filename().string() + ".tmp", 0), 0u)
            << where << ": " << left.front();
        // Half written, or complete (the feature cache writes its header last, at the start).
        const auto part = raw_bytes(left.front());
        if (phase == "write") {
          EXPECT_LT(part.size(), target.bytes.size()) << where;
        } else {
          EXPECT_TRUE(part == target.bytes) << where << ": the temporary is not the complete new file";
        }
      }
      expect_whole_log_prefix(c.dir / "log.jsonl", reference_log, where);
    }
  }

  // A rerun after a kill writes the complete new version; the dead run's temporary stays beside it.
  restore(c.dir, snapshot);
  ASSERT_EQ(run_shimmed(c.new_args, "AVLN_KILL_AT=1:rename").exit_code, 137);
  const auto stale = temporaries(c.dir);
  const auto rerun = run_cli(c.new_args);
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  expect_same_files(fresh, outputs(c.dir), c.name + ": rerun after a kill");
  EXPECT_EQ(temporaries(c.dir), stale);
}

std::string results_of(const std::string& name, const std::string& seed) {
  const auto w = small_world();
  const auto file = temp_dir("kill_writers_input_" + name) / "results.json";
  const auto r = run_cli({"baseline", "--agent", "random", "--seed", seed, "--connectivity",
                          (w / "connectivity").string(), "--episodes",
                          (w / "R2R" / "R2R_val_seen.json").string(), "--out", file.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return file.string();
}

TEST(KillWritersCli, ResultsPerItemRoutesAndAWorldAreOldOrNew) {
  const auto w = small_world();
  const auto connectivity = (w / "connectivity").string();
  const auto val_seen = (w / "R2R" / "R2R_val_seen.json").string();
  const auto dir = temp_dir("kill_writers");
  auto baseline = [&](const char* seed) {
    return std::vector<std::string>{"baseline",
                                    "--agent",
                                    "random",
                                    "--seed",
                                    seed,
                                    "--connectivity",
                                    connectivity,
                                    "--episodes",
                                    val_seen,
                                    "--out",
                                    (dir / "baseline" / "results.json").string()};
  };
  expect_kills_leave_old_or_new(files_case("baseline", dir / "baseline", baseline("1"), baseline("2")));
  auto eval = [&](const std::string& results) {
    return std::vector<std::string>{
        "eval",   "--connectivity", connectivity, "--episodes",
        val_seen, results,          "--per-item", (dir / "eval" / "per_item.json").string()};
  };
  expect_kills_leave_old_or_new(
      files_case("eval", dir / "eval", eval(results_of("a", "1")), eval(results_of("b", "2"))));
  auto routes = [&](const char* seed) {
    return std::vector<std::string>{"routes",         "sample",
                                    "--connectivity", connectivity,
                                    "--count",        "30",
                                    "--seed",         seed,
                                    "--out",          (dir / "routes" / "routes.json").string(),
                                    "--quiet"};
  };
  expect_kills_leave_old_or_new(files_case("routes", dir / "routes", routes("1"), routes("2")));
  // A world of many files (connectivity, R2R splits, BBox, vocabulary): kills spread over them.
  auto synth = [&](const char* seed) {
    return std::vector<std::string>{
        "synth", "--out", (dir / "synth").string(), "--seed", seed, "--houses", "2", "--unseen", "1"};
  };
  expect_kills_leave_old_or_new(files_case("synth", dir / "synth", synth("1"), synth("2")));
}

TEST(KillWritersCli, TheFeatureCacheIsOldOrNew) {
  const auto dir = temp_dir("kill_writers_cache");
  auto tsv = [&](const char* name, float value) {
    std::string text;
    for (int v = 0; v < 40; ++v)
      text += graph::format_feature_row("scanA", fmt::format("v{}", v), std::vector<float>(36 * 8, value));
    return write_file(dir / name, text).string();
  };
  auto cache = [&](const std::string& input) {
    return std::vector<std::string>{
        "observations", "cache", input, (dir / "cache" / "f.avlnfeat").string(), "--dim", "8", "--quiet"};
  };
  expect_kills_leave_old_or_new(
      files_case("cache", dir / "cache", cache(tsv("old.tsv", 0.5f)), cache(tsv("new.tsv", 0.25f))));
}

TEST(KillWritersCli, PicturesAndTheReportAreOldOrNew) {
  const auto w = small_world();
  const auto connectivity = (w / "connectivity").string();
  const auto val_seen = (w / "R2R" / "R2R_val_seen.json").string();
  const auto dir = temp_dir("kill_writers_pictures");
  const auto a = results_of("a", "1");
  const auto b = results_of("b", "2");
  const auto episodes = graph::Dataset::load(val_seen).episodes();
  auto draw = [&](const std::string& id, const char* file) {
    return std::vector<std::string>{"draw",
                                    "--connectivity",
                                    connectivity,
                                    "--episodes",
                                    val_seen,
                                    "--results",
                                    a,
                                    "--instr-id",
                                    id,
                                    "--out",
                                    (dir / "draw" / file).string()};
  };
  expect_kills_leave_old_or_new(files_case("draw_svg", dir / "draw",
                                           draw(episodes.front().instr_id, "plan.svg"),
                                           draw(episodes.back().instr_id, "plan.svg")));
#ifdef AVLN_TEST_HAVE_CAIRO
  expect_kills_leave_old_or_new(files_case("draw_png", dir / "draw",
                                           draw(episodes.front().instr_id, "plan.png"),
                                           draw(episodes.back().instr_id, "plan.png")));
#endif
  const auto log = [&](const char* name, double sr) {
    std::string text;
    for (int it = 10; it <= 40; it += 10)
      text += "{\"iteration\": " + std::to_string(it) +
              ", \"imitation\": 1.0, \"a2c\": 0.0, \"loss\": 1.0, " +
              "\"it_per_s\": 9.0, \"elapsed_s\": 1.0, \"val\": {\"seen\": {\"success_rate\": " +
              std::to_string(sr * it) + ", \"spl\": 0.1}}}\n";
    return write_file(dir / "logs" / name / "log.jsonl", text).string();
  };
  auto plot = [&](const std::string& input, const char* file) {
    return std::vector<std::string>{"plot", input, "--out", (dir / "plot" / file).string()};
  };
  const auto old_log = log("old", 0.01);
  const auto new_log = log("new", 0.02);
  expect_kills_leave_old_or_new(
      files_case("plot_svg", dir / "plot", plot(old_log, "curves.svg"), plot(new_log, "curves.svg")));
#ifdef AVLN_TEST_HAVE_CAIRO
  expect_kills_leave_old_or_new(
      files_case("plot_png", dir / "plot", plot(old_log, "curves.png"), plot(new_log, "curves.png")));
#endif
  auto report = [&](const std::string& results) {
    return std::vector<std::string>{"report", "--connectivity", connectivity, "--episodes",
                                    val_seen, results,          "--out",      (dir / "report").string(),
                                    "--quiet"};
  };
  expect_kills_leave_old_or_new(files_case("report", dir / "report", report(a), report(b)));
}

#ifdef AVLN_TEST_POLICY_COMMANDS
TEST(KillWritersCli, ResultsStatsAndSpokenRoutesOfTheLearnedCommandsAreOldOrNew) {
  const auto w = small_world();
  const auto dir = temp_dir("kill_writers_learned");
  const std::vector<std::string> run{"run",
                                     "--checkpoint",
                                     small_follower_checkpoint().string(),
                                     "--data",
                                     w.string(),
                                     "--episodes",
                                     (w / "R2R" / "R2R_val_unseen.json").string(),
                                     "--out",
                                     (dir / "run" / "results.json").string()};
  auto explored = run;
  explored.insert(explored.end(), {"--explore", "all", "--stats", (dir / "run" / "stats.json").string()});
  expect_kills_leave_old_or_new(files_case("run", dir / "run", run, explored));
  auto speak = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"speak",
                                  "--checkpoint",
                                  (small_speaker_run() / "best.pt").string(),
                                  "--data",
                                  w.string(),
                                  "--routes",
                                  (w / "R2R" / "R2R_val_unseen.json").string(),
                                  "--out",
                                  (dir / "speak" / "spoken.json").string(),
                                  "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  expect_kills_leave_old_or_new(
      files_case("speak", dir / "speak", speak({}), speak({"--sample", "--count", "2", "--seed", "3"})));
}

// 4 iterations, validated (and checkpointed) every 2.
std::vector<std::string> train_args(const fs::path& out, const char* seed) {
  auto args = with_option(with_option(small_follower_args(out, seed), "--iters", "4"), "--val-every", "2");
  args.push_back("--quiet");
  return args;
}

TEST(KillWritersCli, CheckpointsAndTheRunFilesOfTrainingAreAbsentOrWhole) {
  const auto dir = temp_dir("kill_writers_train");
  expect_kills_leave_old_or_new({.name = "train",
                                 .dir = dir / "run",
                                 .old_args = train_args(dir / "run", "1"),
                                 .new_args = train_args(dir / "run", "2"),
                                 .targets = {"checkpoint.pt", "best.pt"},
                                 .run_folder = true});
}

// A kill while a log line is appended leaves whole lines and the start of the last; the resume drops it
// and ends with the reference's lines and checkpoint.
TEST(KillWritersCli, AKillCutsAtMostTheLastLogLineAndTheResumeDropsIt) {
  const auto dir = temp_dir("kill_writers_log");
  ASSERT_EQ(run_cli(train_args(dir / "whole", "2")).exit_code, 0);
  const auto whole = raw_bytes(dir / "whole" / "log.jsonl");
  ASSERT_EQ(log_iterations(whole), (std::vector<long long>{2, 4}));
  const auto killed = run_shimmed(train_args(dir / "killed", "2"), "AVLN_KILL_AT=2:append");
  ASSERT_EQ(killed.exit_code, 137) << killed.err;
  const auto cut = raw_bytes(dir / "killed" / "log.jsonl");
  const auto first_line = cut.find('\n') + 1;
  EXPECT_EQ(log_iterations(cut), (std::vector<long long>{2}));  // whole lines only
  ASSERT_GT(cut.size(), first_line);                            // and the start of the next one
  EXPECT_NE(cut.back(), '\n');
  EXPECT_EQ(cut.substr(first_line).rfind("{\"iteration\": 4, ", 0), 0u) << cut;
  auto resume = train_args(dir / "killed", "2");
  resume.push_back("--resume");
  const auto resumed = run_cli(resume);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto log = raw_bytes(dir / "killed" / "log.jsonl");
  EXPECT_EQ(log.substr(0, first_line), cut.substr(0, first_line));
  EXPECT_EQ(log_iterations(log), (std::vector<long long>{2, 4}));
  EXPECT_EQ(log.back(), '\n');
  EXPECT_EQ(raw_bytes(dir / "killed" / "checkpoint.pt"), raw_bytes(dir / "whole" / "checkpoint.pt"));
}
#endif

}  // namespace
}  // namespace avln::test
